//! The FMI 3.0 call sequence as one table: for every function that takes an instance, the
//! interface types and the instance states it may be called in (FMI 3.0.2, §3.2, §4.2 and
//! the state machines of §3.2.1 and §4.2.1), for an FMU without event mode in
//! Co-Simulation, without clocks and without Configuration Mode. The states are the FMI 2.0
//! adapter's [`Mode`]: `StepComplete` is FMI 3.0's Step Mode. The prologue (`guard`) checks
//! the table before the function runs.

use crate::fmi2::calls::{Kinds, Modes};
use crate::fmi2::Mode;

/// The functions of FMI 3.0 that take an `fmi3Instance`, grouped as the table treats them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Func {
    /// fmi3SetDebugLogging.
    SetDebugLogging,
    /// fmi3EnterInitializationMode.
    EnterInitializationMode,
    /// fmi3ExitInitializationMode.
    ExitInitializationMode,
    /// fmi3EnterEventMode.
    EnterEventMode,
    /// fmi3Terminate.
    Terminate,
    /// fmi3Reset.
    Reset,
    /// fmi3Get{Float64, Int32, UInt64, Boolean, …} and fmi3GetNumberOf… queries.
    GetValues,
    /// fmi3Set{Float64, Int32, UInt64, Boolean, …}.
    SetValues,
    /// fmi3GetNumberOfVariableDependencies, fmi3GetVariableDependencies.
    Dependencies,
    /// fmi3GetFMUState and the other FMU-state functions.
    FmuState,
    /// fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative.
    Derivatives,
    /// fmi3EnterConfigurationMode, fmi3ExitConfigurationMode, the clock, interval and shift
    /// functions, fmi3ActivateModelPartition: not provided; each answers fmi3Error saying so.
    NotProvided,
    /// fmi3EvaluateDiscreteStates.
    EvaluateDiscreteStates,
    /// fmi3UpdateDiscreteStates.
    UpdateDiscreteStates,
    /// fmi3EnterContinuousTimeMode.
    EnterContinuousTimeMode,
    /// fmi3CompletedIntegratorStep.
    CompletedIntegratorStep,
    /// fmi3SetTime.
    SetTime,
    /// fmi3SetContinuousStates.
    SetContinuousStates,
    /// fmi3GetContinuousStateDerivatives, fmi3GetEventIndicators, fmi3GetContinuousStates.
    GetStatesAndDerivatives,
    /// fmi3GetNominalsOfContinuousStates.
    GetNominalsOfContinuousStates,
    /// fmi3GetNumberOfContinuousStates, fmi3GetNumberOfEventIndicators.
    GetNumbers,
    /// fmi3EnterStepMode (Co-Simulation without event mode never is in Event Mode).
    EnterStepMode,
    /// fmi3GetOutputDerivatives.
    GetOutputDerivatives,
    /// fmi3DoStep.
    DoStep,
}

use Mode::{
    ContinuousTimeMode as Cont, EventMode as Event, InitializationMode as Init,
    Instantiated as Inst, StepComplete as Step, StepFailed as Failed, Terminated as Term,
};

/// Every state but Fatal.
const ANY: Modes = Modes::of(&[Inst, Init, Step, Failed, Event, Cont, Term]);

impl Func {
    /// The interface types and states the function may be called in. After a caught panic
    /// (the Fatal state) only fmi3Reset and fmi3FreeInstance are accepted.
    pub const fn allowed(self) -> (Kinds, Modes) {
        use Func::*;
        match self {
            SetDebugLogging | FmuState | Dependencies | NotProvided => (Kinds::Both, ANY),
            Reset => (
                Kinds::Both,
                Modes::of(&[Inst, Init, Step, Failed, Event, Cont, Term, Mode::Fatal]),
            ),
            EnterInitializationMode => (Kinds::Both, Modes::of(&[Inst])),
            ExitInitializationMode => (Kinds::Both, Modes::of(&[Init])),
            Terminate => (Kinds::Both, Modes::of(&[Step, Failed, Event, Cont])),
            GetValues | Derivatives => (
                Kinds::Both,
                Modes::of(&[Init, Step, Failed, Event, Cont, Term]),
            ),
            SetValues => (Kinds::Both, Modes::of(&[Inst, Init, Step, Event, Cont])),
            EnterEventMode => (Kinds::ModelExchange, Modes::of(&[Event, Cont])),
            EvaluateDiscreteStates => (Kinds::ModelExchange, Modes::of(&[Event, Cont])),
            UpdateDiscreteStates | EnterContinuousTimeMode => {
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
            GetNumbers => (Kinds::ModelExchange, ANY),
            EnterStepMode => (Kinds::CoSimulation, Modes::of(&[Event])),
            GetOutputDerivatives => (Kinds::CoSimulation, Modes::of(&[Step, Failed, Term])),
            DoStep => (Kinds::CoSimulation, Modes::of(&[Step])),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Kind;

    #[test]
    fn fatal_admits_only_reset() {
        for f in [
            Func::DoStep,
            Func::GetValues,
            Func::FmuState,
            Func::Derivatives,
        ] {
            assert!(!f.allowed().1.contains(Mode::Fatal), "{f:?}");
        }
        assert!(Func::Reset.allowed().1.contains(Mode::Fatal));
    }

    #[test]
    fn interface_types_are_kept_apart() {
        assert!(!Func::DoStep.allowed().0.contains(Kind::ModelExchange));
        assert!(!Func::SetTime.allowed().0.contains(Kind::CoSimulation));
    }
}
