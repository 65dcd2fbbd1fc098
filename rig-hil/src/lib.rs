#![doc = include_str!("../README.md")]

pub mod config;
pub mod doc;
pub mod error;
pub mod inputs;
pub mod link;
pub mod model;
pub mod sample;
pub mod sim;
pub mod variables;

pub use error::RigFault;
pub use model::{MODEL_IDENTIFIER, STATE_TAG, STATE_VERSION};
pub use sim::Sim;

/// An FMI 2.0 instance of BatWingRig.
pub type Instance = batwing_fmi::fmi2::Instance<Sim>;

/// BatWingRig.fmu's modelDescription.xml.
pub fn model_description() -> String {
    batwing_fmi::fmi2::xml::model_description::<Sim>()
}

/// BatWingRig.fmu's documentation/index.html.
pub fn index_html() -> String {
    batwing_fmi::fmi2::doc::index_html::<Sim>()
}

/// Name of the cargo package that builds the cdylib (`rig-fmu/`; its test checks it).
pub const PACKAGE: &str = "batwing-rig-fmu";

/// Name of the cdylib's crate (`libbatwing_rig_fmu.so` on Linux).
pub const LIB_NAME: &str = "batwing_rig_fmu";

#[cfg(test)]
mod tests {
    use crate::inputs::Inputs;

    /// The inputs start where BatWing.fmu's do (one source: its default command).
    #[test]
    fn the_inputs_start_at_batwing_fmus_start_values() {
        let c = batwing_fmu::config::default_command();
        let i = Inputs::default();
        assert_eq!(
            [
                i.frequency,
                i.pitch_phase,
                i.pitch_offset,
                i.twist_ratio,
                i.fold_amplitude
            ],
            [
                c.frequency_hz,
                c.pitch_phase,
                c.pitch_offset,
                c.twist_ratio,
                c.fold_amplitude
            ]
        );
    }
}
