//! # batwing-fmu
//!
//! BatWing as an FMI 2.0 FMU for Co-Simulation and Model Exchange (model identifier
//! `BatWing`). The FMU is `batwing-model`, not a second implementation: this crate is the
//! framework layer around it.
//!
//! - [`ffi`]: the FMI 2.0 C types; [`export`]: the 44 `extern "C"` functions;
//! - [`instance`]: the state machine, logger, get/set and FMU states;
//! - [`sim`]: the simulation an instance runs (CS step, ME derivatives, outputs, wingbeat
//!   averages);
//! - [`variables`]: the one table of variables that drives get/set, [`xml`] (the
//!   modelDescription.xml writer) and [`doc`] (documentation/index.html, the README table);
//! - [`package`]: the packer of BatWing.fmu; [`cli`]: `batwing fmu …`.
//!
//! SI units inside; degrees only as display units.

pub mod calls;
pub mod cli;
pub mod doc;
pub mod error;
pub mod export;
pub mod ffi;
pub mod instance;
pub mod package;
pub mod sim;
pub mod variables;
pub mod xml;

pub use error::FmuError;
