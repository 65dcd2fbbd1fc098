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
    use std::ffi::CString;

    use batwing_fmi::fmi2::common::instantiate;
    use batwing_fmi::fmi2::ffi::{fmi2CallbackFunctions, FMI2_CO_SIMULATION, FMI2_MODEL_EXCHANGE};
    use batwing_fmi::fmi2::xml::guid;

    use crate::inputs::Inputs;
    use crate::Sim;

    /// Co-Simulation only: the description has no `<ModelExchange>`, and fmi2Instantiate
    /// refuses a Model Exchange instance (so that no Model Exchange function reaches the
    /// model); the three String parameters follow the numeric table with their starts.
    #[test]
    fn the_fmu_is_co_simulation_only_with_three_string_parameters() {
        let md = crate::model_description();
        assert!(md.contains("<CoSimulation modelIdentifier=\"BatWingRig\""));
        assert!(!md.contains("<ModelExchange"), "{md}");
        let n = crate::variables::variables().len();
        for (k, (name, start)) in [("rig_id", "rig1"), ("zenoh_config", ""), ("rig_key", "")]
            .into_iter()
            .enumerate()
        {
            let head = format!(
                "<ScalarVariable name=\"{name}\" valueReference=\"{}\"",
                n + k
            );
            assert!(md.contains(&head), "{name}: {md}");
            assert!(md.contains(&format!("<String start=\"{start}\"/>")));
        }
        assert!(crate::index_html().contains("(FMI 2.0, Co-Simulation)"));
        let cb = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let g = CString::new(guid::<Sim>()).unwrap();
        let me =
            unsafe { instantiate::<Sim>(c"me".as_ptr(), FMI2_MODEL_EXCHANGE, g.as_ptr(), &cb, 0) };
        assert!(me.is_null(), "Model Exchange refused");
        let cs =
            unsafe { instantiate::<Sim>(c"cs".as_ptr(), FMI2_CO_SIMULATION, g.as_ptr(), &cb, 0) };
        assert!(!cs.is_null());
        unsafe { batwing_fmi::fmi2::common::free_instance::<Sim>(cs) };
    }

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
