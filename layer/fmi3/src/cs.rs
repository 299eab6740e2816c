//! The FMI 3.0 Co-Simulation state machine (FMI 3.0 §4.3, "Co-Simulation state machine"),
//! written as one table.
//!
//! This FMU is instantiated with `eventModeUsed = false` and `earlyReturnAllowed = false`
//! (it refuses an importer that asks for either): it has no clocks, no event indicators and
//! no structural parameters, and each `fmi3DoStep` completes the whole step. The states it
//! never enters, and why:
//! * `ConfigurationMode` / `ReconfigurationMode`: no structural parameters
//!   (`fmi3EnterConfigurationMode` and `fmi3ExitConfigurationMode` are refused);
//! * `EventMode`: `hasEventMode = false` (`fmi3EnterEventMode`, `fmi3UpdateDiscreteStates`
//!   and the clock functions are refused);
//! * `IntermediateUpdateMode`: `providesIntermediateUpdate = false` (the callback passed
//!   to `fmi3InstantiateCoSimulation` is never called).
//!
//! `Error` and `Fatal` are the standard's reactions to `fmi3Error` and `fmi3Fatal`: after an
//! error the getters (for diagnostics), the FMU-state functions, `fmi3Reset` and
//! `fmi3FreeInstance` remain.

use fmu_core::rules::Phase;
use fmu_core::StateMachine;
use serde::{Deserialize, Serialize};

/// The states of a Co-Simulation instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum CsState {
    Instantiated,
    InitializationMode,
    StepMode,
    Terminated,
    Error,
    Fatal,
}

/// The functions the table has a row for: every `fmi3*` function taking an instance but
/// `fmi3FreeInstance` (legal in every state).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    GetFloat32,
    GetFloat64,
    GetInt8,
    GetUInt8,
    GetInt16,
    GetUInt16,
    GetInt32,
    GetUInt32,
    GetInt64,
    GetUInt64,
    GetBoolean,
    GetString,
    GetBinary,
    GetClock,
    SetFloat32,
    SetFloat64,
    SetInt8,
    SetUInt8,
    SetInt16,
    SetUInt16,
    SetInt32,
    SetUInt32,
    SetInt64,
    SetUInt64,
    SetBoolean,
    SetString,
    SetBinary,
    SetClock,
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    GetIntervalDecimal,
    GetIntervalFraction,
    GetShiftDecimal,
    GetShiftFraction,
    SetIntervalDecimal,
    SetIntervalFraction,
    SetShiftDecimal,
    SetShiftFraction,
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStateDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    GetNumberOfEventIndicators,
    GetNumberOfContinuousStates,
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
    ActivateModelPartition,
}

use CsState::*;

/// Every state but Fatal.
const ANY: &[CsState] = &[
    Instantiated,
    InitializationMode,
    StepMode,
    Terminated,
    Error,
];
/// Getters (also for diagnostics after an error or termination).
const GET: &[CsState] = &[InitializationMode, StepMode, Terminated, Error];
/// Setters; which variables may be set in each is `fmu_core::rules::settable`.
const SET: &[CsState] = &[Instantiated, InitializationMode, StepMode];
/// Legal in no state this FMU enters: the function belongs to event mode, configuration
/// mode, clocks, Model Exchange or Scheduled Execution, or to a capability flag that is
/// false. The front-end refuses it with the reason ([`refusal`]).
const NONE: &[CsState] = &[];

impl StateMachine for CsState {
    type Call = Call;
    const INITIAL: Self = Instantiated;
    const ERROR: Self = Error;
    const FATAL: Self = Fatal;
    const INTERFACE: &'static str = "fmi3-cs";

    /// The standard's table of legal calls, restricted to the states this FMU enters.
    fn allowed(call: Call) -> &'static [CsState] {
        use Call::*;
        match call {
            SetDebugLogging => ANY,
            EnterInitializationMode => &[Instantiated],
            ExitInitializationMode => &[InitializationMode],
            Terminate => &[StepMode],
            Reset => ANY,
            GetFloat32 | GetFloat64 | GetInt8 | GetUInt8 | GetInt16 | GetUInt16 | GetInt32
            | GetUInt32 | GetInt64 | GetUInt64 | GetBoolean | GetString | GetBinary => GET,
            SetFloat32 | SetFloat64 | SetInt8 | SetUInt8 | SetInt16 | SetUInt16 | SetInt32
            | SetUInt32 | SetInt64 | SetUInt64 | SetBoolean | SetString | SetBinary => SET,
            GetFMUState
            | SetFMUState
            | FreeFMUState
            | SerializedFMUStateSize
            | SerializeFMUState
            | DeserializeFMUState => ANY,
            DoStep => &[StepMode],
            EnterEventMode
            | GetClock
            | SetClock
            | GetNumberOfVariableDependencies
            | GetVariableDependencies
            | GetDirectionalDerivative
            | GetAdjointDerivative
            | EnterConfigurationMode
            | ExitConfigurationMode
            | GetIntervalDecimal
            | GetIntervalFraction
            | GetShiftDecimal
            | GetShiftFraction
            | SetIntervalDecimal
            | SetIntervalFraction
            | SetShiftDecimal
            | SetShiftFraction
            | EvaluateDiscreteStates
            | UpdateDiscreteStates
            | EnterContinuousTimeMode
            | CompletedIntegratorStep
            | SetTime
            | SetContinuousStates
            | GetContinuousStateDerivatives
            | GetEventIndicators
            | GetContinuousStates
            | GetNominalsOfContinuousStates
            | GetNumberOfEventIndicators
            | GetNumberOfContinuousStates
            | EnterStepMode
            | GetOutputDerivatives
            | ActivateModelPartition => NONE,
        }
    }

    fn function(call: Call) -> &'static str {
        use Call::*;
        match call {
            SetDebugLogging => "fmi3SetDebugLogging",
            EnterInitializationMode => "fmi3EnterInitializationMode",
            ExitInitializationMode => "fmi3ExitInitializationMode",
            EnterEventMode => "fmi3EnterEventMode",
            Terminate => "fmi3Terminate",
            Reset => "fmi3Reset",
            GetFloat32 => "fmi3GetFloat32",
            GetFloat64 => "fmi3GetFloat64",
            GetInt8 => "fmi3GetInt8",
            GetUInt8 => "fmi3GetUInt8",
            GetInt16 => "fmi3GetInt16",
            GetUInt16 => "fmi3GetUInt16",
            GetInt32 => "fmi3GetInt32",
            GetUInt32 => "fmi3GetUInt32",
            GetInt64 => "fmi3GetInt64",
            GetUInt64 => "fmi3GetUInt64",
            GetBoolean => "fmi3GetBoolean",
            GetString => "fmi3GetString",
            GetBinary => "fmi3GetBinary",
            GetClock => "fmi3GetClock",
            SetFloat32 => "fmi3SetFloat32",
            SetFloat64 => "fmi3SetFloat64",
            SetInt8 => "fmi3SetInt8",
            SetUInt8 => "fmi3SetUInt8",
            SetInt16 => "fmi3SetInt16",
            SetUInt16 => "fmi3SetUInt16",
            SetInt32 => "fmi3SetInt32",
            SetUInt32 => "fmi3SetUInt32",
            SetInt64 => "fmi3SetInt64",
            SetUInt64 => "fmi3SetUInt64",
            SetBoolean => "fmi3SetBoolean",
            SetString => "fmi3SetString",
            SetBinary => "fmi3SetBinary",
            SetClock => "fmi3SetClock",
            GetNumberOfVariableDependencies => "fmi3GetNumberOfVariableDependencies",
            GetVariableDependencies => "fmi3GetVariableDependencies",
            GetFMUState => "fmi3GetFMUState",
            SetFMUState => "fmi3SetFMUState",
            FreeFMUState => "fmi3FreeFMUState",
            SerializedFMUStateSize => "fmi3SerializedFMUStateSize",
            SerializeFMUState => "fmi3SerializeFMUState",
            DeserializeFMUState => "fmi3DeserializeFMUState",
            GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            GetAdjointDerivative => "fmi3GetAdjointDerivative",
            EnterConfigurationMode => "fmi3EnterConfigurationMode",
            ExitConfigurationMode => "fmi3ExitConfigurationMode",
            GetIntervalDecimal => "fmi3GetIntervalDecimal",
            GetIntervalFraction => "fmi3GetIntervalFraction",
            GetShiftDecimal => "fmi3GetShiftDecimal",
            GetShiftFraction => "fmi3GetShiftFraction",
            SetIntervalDecimal => "fmi3SetIntervalDecimal",
            SetIntervalFraction => "fmi3SetIntervalFraction",
            SetShiftDecimal => "fmi3SetShiftDecimal",
            SetShiftFraction => "fmi3SetShiftFraction",
            EvaluateDiscreteStates => "fmi3EvaluateDiscreteStates",
            UpdateDiscreteStates => "fmi3UpdateDiscreteStates",
            EnterContinuousTimeMode => "fmi3EnterContinuousTimeMode",
            CompletedIntegratorStep => "fmi3CompletedIntegratorStep",
            SetTime => "fmi3SetTime",
            SetContinuousStates => "fmi3SetContinuousStates",
            GetContinuousStateDerivatives => "fmi3GetContinuousStateDerivatives",
            GetEventIndicators => "fmi3GetEventIndicators",
            GetContinuousStates => "fmi3GetContinuousStates",
            GetNominalsOfContinuousStates => "fmi3GetNominalsOfContinuousStates",
            GetNumberOfEventIndicators => "fmi3GetNumberOfEventIndicators",
            GetNumberOfContinuousStates => "fmi3GetNumberOfContinuousStates",
            EnterStepMode => "fmi3EnterStepMode",
            GetOutputDerivatives => "fmi3GetOutputDerivatives",
            DoStep => "fmi3DoStep",
            ActivateModelPartition => "fmi3ActivateModelPartition",
        }
    }

    fn name(self) -> &'static str {
        match self {
            Instantiated => "Instantiated",
            InitializationMode => "InitializationMode",
            StepMode => "StepMode",
            Terminated => "Terminated",
            Error => "Error",
            Fatal => "Fatal",
        }
    }

    fn phase(self) -> Phase {
        match self {
            Instantiated => Phase::Instantiated,
            InitializationMode => Phase::Initialization,
            StepMode => Phase::Step,
            Terminated | Error | Fatal => Phase::Closed,
        }
    }

    fn initialized(self) -> Option<bool> {
        match self {
            Instantiated | InitializationMode => Some(false),
            StepMode | Terminated => Some(true),
            Error | Fatal => None,
        }
    }
}

/// Why a function without a state in the table is refused (the message names the
/// function before this text).
pub fn refusal(call: Call) -> &'static str {
    use Call::*;
    match call {
        EnterEventMode | EvaluateDiscreteStates | UpdateDiscreteStates => {
            "hasEventMode is false and the instance was created with eventModeUsed = false"
        }
        GetClock | SetClock | GetIntervalDecimal | GetIntervalFraction | GetShiftDecimal
        | GetShiftFraction | SetIntervalDecimal | SetIntervalFraction | SetShiftDecimal
        | SetShiftFraction => "the FMU declares no clocks",
        GetNumberOfVariableDependencies | GetVariableDependencies => {
            "providesPerElementDependencies is false (the dependencies are in ModelStructure)"
        }
        GetDirectionalDerivative => "providesDirectionalDerivatives is false",
        GetAdjointDerivative => "providesAdjointDerivatives is false",
        EnterConfigurationMode | ExitConfigurationMode => {
            "the FMU declares no structural parameters"
        }
        EnterContinuousTimeMode
        | CompletedIntegratorStep
        | SetTime
        | SetContinuousStates
        | GetContinuousStateDerivatives
        | GetEventIndicators
        | GetContinuousStates
        | GetNominalsOfContinuousStates
        | GetNumberOfEventIndicators
        | GetNumberOfContinuousStates => {
            "it is a Model Exchange function and the FMU provides Co-Simulation only"
        }
        EnterStepMode => "it leaves event mode, which this instance never enters (eventModeUsed = false): it is in step mode after fmi3ExitInitializationMode",
        GetOutputDerivatives => "maxOutputDerivativeOrder is 0",
        ActivateModelPartition => {
            "it is a Scheduled Execution function and the FMU provides Co-Simulation only"
        }
        _ => "the function has no state in which it is legal",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table and the refusals agree: a function is legal somewhere or has a reason.
    #[test]
    fn every_unsupported_call_has_a_reason() {
        use Call::*;
        let sample = [
            EnterEventMode,
            GetClock,
            EnterStepMode,
            SetTime,
            DoStep,
            GetFloat64,
        ];
        for call in sample {
            let none = CsState::allowed(call).is_empty();
            let generic = refusal(call) == "the function has no state in which it is legal";
            assert_eq!(none, !generic, "{call:?}");
        }
    }

    #[test]
    fn step_mode_is_initialized_and_steps() {
        assert_eq!(CsState::StepMode.initialized(), Some(true));
        assert!(CsState::allowed(Call::DoStep).contains(&CsState::StepMode));
        assert!(!CsState::allowed(Call::DoStep).contains(&CsState::InitializationMode));
        assert!(!CsState::allowed(Call::SetFloat64).contains(&CsState::Terminated));
    }
}
