//! The FMI 2.0 call sequence as one table: for every function that takes an instance, the
//! interface types and the instance states it may be called in (FMI 2.0.4, §3.2.3 and
//! §4.2.4; the pattern of the Reference FMUs' `fmi2Functions.c`). The prologue every C
//! function shares (`guard`) checks the table in one place, before the function runs.

use super::mode::Mode;
use crate::model::Kind;

/// The functions of FMI 2.0 that take an `fmi2Component`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Func {
    /// fmi2SetDebugLogging.
    SetDebugLogging,
    /// fmi2SetupExperiment.
    SetupExperiment,
    /// fmi2EnterInitializationMode.
    EnterInitializationMode,
    /// fmi2ExitInitializationMode.
    ExitInitializationMode,
    /// fmi2Terminate.
    Terminate,
    /// fmi2Reset.
    Reset,
    /// fmi2GetReal, fmi2GetInteger, fmi2GetBoolean, fmi2GetString.
    GetValues,
    /// fmi2SetReal, fmi2SetInteger, fmi2SetBoolean, fmi2SetString.
    SetValues,
    /// fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate, fmi2SerializedFMUstateSize,
    /// fmi2SerializeFMUstate, fmi2DeSerializeFMUstate.
    FmuState,
    /// fmi2GetDirectionalDerivative.
    GetDirectionalDerivative,
    /// fmi2EnterEventMode.
    EnterEventMode,
    /// fmi2NewDiscreteStates.
    NewDiscreteStates,
    /// fmi2EnterContinuousTimeMode.
    EnterContinuousTimeMode,
    /// fmi2CompletedIntegratorStep.
    CompletedIntegratorStep,
    /// fmi2SetTime.
    SetTime,
    /// fmi2SetContinuousStates.
    SetContinuousStates,
    /// fmi2GetDerivatives, fmi2GetEventIndicators, fmi2GetContinuousStates.
    GetStatesAndDerivatives,
    /// fmi2GetNominalsOfContinuousStates.
    GetNominalsOfContinuousStates,
    /// fmi2SetRealInputDerivatives.
    SetRealInputDerivatives,
    /// fmi2GetRealOutputDerivatives.
    GetRealOutputDerivatives,
    /// fmi2DoStep.
    DoStep,
    /// fmi2CancelStep.
    CancelStep,
    /// fmi2GetStatus and its typed variants.
    GetStatus,
}

/// A set of instance states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Modes(u16);

impl Modes {
    /// The set of `modes`.
    pub const fn of(modes: &[Mode]) -> Self {
        let mut bits = 0;
        let mut k = 0;
        while k < modes.len() {
            bits |= 1 << modes[k] as u16;
            k += 1;
        }
        Modes(bits)
    }

    /// True when `mode` is in the set.
    pub fn contains(self, mode: Mode) -> bool {
        self.0 & (1 << mode as u16) != 0
    }
}

/// Which interface types a function belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kinds {
    /// Model Exchange and Co-Simulation.
    Both,
    /// Model Exchange only.
    ModelExchange,
    /// Co-Simulation only.
    CoSimulation,
}

impl Kinds {
    /// True when an instance of `kind` may call a function of these kinds.
    pub fn contains(self, kind: Kind) -> bool {
        matches!(
            (self, kind),
            (Kinds::Both, _)
                | (Kinds::ModelExchange, Kind::ModelExchange)
                | (Kinds::CoSimulation, Kind::CoSimulation)
        )
    }
}

use Mode::{
    ContinuousTimeMode as Cont, EventMode as Event, InitializationMode as Init,
    Instantiated as Inst, StepComplete as Step, StepFailed as Failed, Terminated as Term,
};

/// Every state but Fatal.
const ANY: Modes = Modes::of(&[Inst, Init, Step, Failed, Event, Cont, Term]);

impl Func {
    /// The interface types and states the function may be called in. After a caught panic
    /// (the Fatal state) only fmi2Reset and fmi2FreeInstance are accepted.
    pub const fn allowed(self) -> (Kinds, Modes) {
        use Func::*;
        match self {
            SetDebugLogging | FmuState => (Kinds::Both, ANY),
            Reset => (
                Kinds::Both,
                Modes::of(&[Inst, Init, Step, Failed, Event, Cont, Term, Mode::Fatal]),
            ),
            SetupExperiment | EnterInitializationMode => (Kinds::Both, Modes::of(&[Inst])),
            ExitInitializationMode => (Kinds::Both, Modes::of(&[Init])),
            Terminate => (Kinds::Both, Modes::of(&[Step, Failed, Event, Cont])),
            GetValues => (
                Kinds::Both,
                Modes::of(&[Init, Step, Failed, Event, Cont, Term]),
            ),
            SetValues => (Kinds::Both, Modes::of(&[Inst, Init, Step, Event, Cont])),
            GetDirectionalDerivative => (
                Kinds::Both,
                Modes::of(&[Init, Step, Failed, Event, Cont, Term]),
            ),
            EnterEventMode => (Kinds::ModelExchange, Modes::of(&[Event, Cont])),
            NewDiscreteStates | EnterContinuousTimeMode => {
                (Kinds::ModelExchange, Modes::of(&[Event]))
            }
            CompletedIntegratorStep | SetContinuousStates => {
                (Kinds::ModelExchange, Modes::of(&[Cont]))
            }
            SetTime => (Kinds::ModelExchange, Modes::of(&[Event, Cont])),
            GetStatesAndDerivatives => {
                (Kinds::ModelExchange, Modes::of(&[Init, Event, Cont, Term]))
            }
            GetNominalsOfContinuousStates => {
                (Kinds::ModelExchange, Modes::of(&[Inst, Event, Cont, Term]))
            }
            SetRealInputDerivatives => (Kinds::CoSimulation, Modes::of(&[Inst, Init, Step])),
            GetRealOutputDerivatives => (Kinds::CoSimulation, Modes::of(&[Step, Failed, Term])),
            DoStep => (Kinds::CoSimulation, Modes::of(&[Step])),
            CancelStep => (Kinds::CoSimulation, Modes::of(&[Step])),
            GetStatus => (Kinds::CoSimulation, Modes::of(&[Step, Failed, Term])),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fatal_admits_only_reset() {
        for f in [
            Func::DoStep,
            Func::GetValues,
            Func::FmuState,
            Func::SetDebugLogging,
        ] {
            assert!(!f.allowed().1.contains(Mode::Fatal), "{f:?}");
        }
        assert!(Func::Reset.allowed().1.contains(Mode::Fatal));
    }

    #[test]
    fn model_exchange_calls_are_refused_on_co_simulation() {
        assert!(!Func::SetTime.allowed().0.contains(Kind::CoSimulation));
        assert!(!Func::DoStep.allowed().0.contains(Kind::ModelExchange));
        assert!(Func::GetValues.allowed().0.contains(Kind::ModelExchange));
    }
}
