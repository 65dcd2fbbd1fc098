//! The model of BatWingAutopilot.fmu for the `batwing-fmi` framework (`impl Model for
//! Sim`): its settings, the running autopilot, its saved state, its variable table and its
//! documentation. The cdylib `batwing-autopilot-fmu` exports it; it lives here so that the
//! packer and the SSP writer read its variable table without linking a second set of FMI
//! exports.

pub mod config;
pub mod doc;
pub mod model;
pub mod saved;
pub mod sim;
pub mod variables;

pub use model::{MODEL_IDENTIFIER, STATE_TAG, STATE_VERSION};
pub use sim::Sim;

/// An FMI 2.0 instance of the autopilot.
pub type Instance = batwing_fmi::fmi2::Instance<Sim>;

/// BatWingAutopilot.fmu's modelDescription.xml.
pub fn model_description() -> String {
    batwing_fmi::fmi2::xml::model_description::<Sim>()
}

/// BatWingAutopilot.fmu's documentation/index.html.
pub fn index_html() -> String {
    batwing_fmi::fmi2::doc::index_html::<Sim>()
}

/// Name of the cargo package that builds the cdylib (`autopilot-fmu/`; its test checks it).
pub const PACKAGE: &str = "batwing-autopilot-fmu";

/// Name of the cdylib's crate (`libbatwing_autopilot_fmu.so` on Linux).
pub const LIB_NAME: &str = "batwing_autopilot_fmu";
