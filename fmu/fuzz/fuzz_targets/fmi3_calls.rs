//! cargo fuzz target: random programs of FMI 3.0 calls on BatWing3.fmu instances (see
//! `../harness3.rs` for what each run checks).
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../harness3.rs"]
mod harness3;

fuzz_target!(|data: &[u8]| {
    harness3::run(data);
});
