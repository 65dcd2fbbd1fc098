#![doc = include_str!("../README.md")]

pub mod arrays;
pub mod config;
pub mod directional;
pub mod doc;
pub mod error;
#[cfg(feature = "fmi2-exports")]
pub mod export;
pub mod inputs;
pub mod model;
pub mod saved;
pub mod sim;
pub mod variables;
pub mod wingbeat;

pub use error::SimError;
pub use model::{MODEL_IDENTIFIER, STATE_TAG, STATE_VERSION};
pub use sim::Sim;

/// An FMI 2.0 instance of BatWing.
pub type Instance = batwing_fmi::fmi2::Instance<Sim>;

/// A saved FMU state of BatWing.
pub type Snapshot = batwing_fmi::fmi2::Snapshot<Sim>;

/// The GUID of BatWing.fmu (a hash of its model description).
pub fn guid() -> &'static str {
    batwing_fmi::fmi2::xml::guid::<Sim>()
}

/// BatWing.fmu's modelDescription.xml.
pub fn model_description() -> String {
    batwing_fmi::fmi2::xml::model_description::<Sim>()
}

/// BatWing.fmu's documentation/index.html.
pub fn index_html() -> String {
    batwing_fmi::fmi2::doc::index_html::<Sim>()
}

/// BatWing3.fmu's modelDescription.xml (FMI 3.0).
pub fn model_description_3() -> String {
    batwing_fmi::fmi3::xml::model_description::<Sim>()
}

/// BatWing3.fmu's documentation/index.html.
pub fn index_html_3() -> String {
    batwing_fmi::fmi3::doc::index_html::<Sim>()
}

/// Name of the cargo package that builds the cdylib.
pub const PACKAGE: &str = env!("CARGO_PKG_NAME");

/// Name of the cdylib's crate (`libbatwing_fmu.so` on Linux).
pub const LIB_NAME: &str = env!("CARGO_CRATE_NAME");
