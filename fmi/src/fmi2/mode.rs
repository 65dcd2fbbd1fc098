//! The states of an FMI 2.0 instance (FMI 2.0.4, §3.2.3 and §4.2.4), plus Fatal.

use serde::{Deserialize, Serialize};

/// The FMI 2.0 state of an instance. A saved FMU state records it by its position here.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// Co-Simulation: ready for fmi2DoStep.
    StepComplete,
    /// Co-Simulation: the last fmi2DoStep returned fmi2Discard.
    StepFailed,
    /// Model Exchange: event mode.
    EventMode,
    /// Model Exchange: continuous-time mode.
    ContinuousTimeMode,
    /// After fmi2Terminate.
    Terminated,
    /// After a caught panic: only fmi2FreeInstance (and fmi2Reset) are accepted.
    Fatal,
}

impl Mode {
    /// The state's name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "Instantiated",
            Mode::InitializationMode => "InitializationMode",
            Mode::StepComplete => "StepComplete",
            Mode::StepFailed => "StepFailed",
            Mode::EventMode => "EventMode",
            Mode::ContinuousTimeMode => "ContinuousTimeMode",
            Mode::Terminated => "Terminated",
            Mode::Fatal => "Fatal",
        }
    }
}
