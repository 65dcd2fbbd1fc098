//! The FMI 3.0 adapter, beside the FMI 2.0 one and sharing its instance, state machine,
//! saved states, panic catching and variable table: the C types, the FMI 3.0 call table,
//! the model's arrays ([`Fmi3Model`]), the generic bodies of the C functions and
//! [`crate::export_fmi3!`] that exports them, the ModelStructure, the modelDescription.xml
//! and documentation writers.
//!
//! Bottom-up: `ffi`, `calls`, `guard`, `model`, `values`, `structure`, `xml`, then the
//! functions by group (`common`, `fmu_states`, `derivatives`, `model_exchange`,
//! `co_simulation`), `doc` and `export`.

pub mod calls;
pub mod co_simulation;
pub mod common;
pub mod derivatives;
pub mod doc;
pub mod export;
pub mod ffi;
pub mod fmu_states;
pub mod guard;
pub mod model;
pub mod model_exchange;
pub mod structure;
pub mod values;
pub mod xml;

pub use export::EXPORTED;
pub use model::{ArrayVar, Fmi3Model};

/// The FMI 3.0 platform tuple of this build (`x86_64-linux` on Linux x86-64): the folder
/// under `binaries/`.
pub fn binaries_folder() -> &'static str {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("windows", "x86_64") => "x86_64-windows",
        ("macos", "aarch64") => "aarch64-darwin",
        ("macos", _) => "x86_64-darwin",
        ("linux", "aarch64") => "aarch64-linux",
        _ => "x86_64-linux",
    }
}

/// Path of the shared library inside an FMI 3.0 FMU for `model_identifier`
/// (`binaries/x86_64-linux/BatWing3.so`).
pub fn fmu_library_path(model_identifier: &str) -> String {
    format!(
        "binaries/{}/{model_identifier}{}",
        binaries_folder(),
        std::env::consts::DLL_SUFFIX
    )
}
