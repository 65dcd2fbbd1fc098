//! cargo fuzz target: random programs of FMI 2.0 calls on BatWing instances (see
//! `../harness.rs` for what each run checks).
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../harness.rs"]
mod harness;

fuzz_target!(|data: &[u8]| {
    harness::run(data);
});
