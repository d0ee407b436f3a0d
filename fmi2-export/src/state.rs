//! The FMI 2.0 state machine (standard sections 3.2.3 and 4.2.4): the states an instance can be
//! in, and for every API function the set of states in which the standard allows the call.
//! The table follows the Reference FMUs' masks, with the standard's `error` and `fatal` states
//! kept apart from `terminated`.

/// A state of an instance. Each is one bit so that a function's allowed set is a mask.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[repr(u16)]
pub enum State {
    /// After `fmi2Instantiate`, before `fmi2EnterInitializationMode`.
    Instantiated = 1 << 0,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode = 1 << 1,
    /// Model Exchange event mode.
    EventMode = 1 << 2,
    /// Model Exchange continuous-time mode.
    ContinuousTimeMode = 1 << 3,
    /// Co-Simulation: ready for the next `fmi2DoStep`.
    StepComplete = 1 << 4,
    /// Co-Simulation: asynchronous step under way (never entered: no asynchronous doStep).
    StepInProgress = 1 << 5,
    /// Co-Simulation: the last `fmi2DoStep` returned `fmi2Discard`.
    StepFailed = 1 << 6,
    /// Co-Simulation: a step was cancelled (never entered).
    StepCanceled = 1 << 7,
    /// After `fmi2Terminate`.
    Terminated = 1 << 8,
    /// After a call returned `fmi2Error`: only diagnostics, reset and free are allowed.
    Error = 1 << 9,
    /// After a call returned `fmi2Fatal` (a caught panic): only free is allowed.
    Fatal = 1 << 10,
}

impl State {
    /// The state's name in the standard.
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::EventMode => "eventMode",
            State::ContinuousTimeMode => "continuousTimeMode",
            State::StepComplete => "stepComplete",
            State::StepInProgress => "stepInProgress",
            State::StepFailed => "stepFailed",
            State::StepCanceled => "stepCanceled",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
        }
    }

    /// Whether the state is in `mask`.
    pub fn is_in(self, mask: u16) -> bool {
        (self as u16) & mask != 0
    }
}

use State as S;

const fn m(states: &[State]) -> u16 {
    let mut mask = 0;
    let mut i = 0;
    while i < states.len() {
        mask |= states[i] as u16;
        i += 1;
    }
    mask
}

/// Every state an instance can be in once it exists.
const ANY: u16 = m(&[
    S::Instantiated,
    S::InitializationMode,
    S::EventMode,
    S::ContinuousTimeMode,
    S::StepComplete,
    S::StepInProgress,
    S::StepFailed,
    S::StepCanceled,
    S::Terminated,
    S::Error,
]);

/// Where `fmi2FreeInstance`, `fmi2Reset` and the FMU-state functions are allowed.
const ANY_BUT_IN_PROGRESS: u16 = ANY & !(S::StepInProgress as u16);

/// The allowed-state mask of each instance function, by its FMI name.
pub const fn allowed(function: Function) -> u16 {
    use Function as F;
    match function {
        F::SetDebugLogging => ANY,
        F::FreeInstance => ANY_BUT_IN_PROGRESS | S::Fatal as u16,
        F::SetupExperiment | F::EnterInitializationMode => S::Instantiated as u16,
        F::ExitInitializationMode => S::InitializationMode as u16,
        F::Terminate => m(&[
            S::EventMode,
            S::ContinuousTimeMode,
            S::StepComplete,
            S::StepFailed,
        ]),
        F::Reset => ANY_BUT_IN_PROGRESS,
        F::GetReal | F::GetInteger | F::GetBoolean | F::GetString => m(&[
            S::InitializationMode,
            S::EventMode,
            S::ContinuousTimeMode,
            S::StepComplete,
            S::StepFailed,
            S::StepCanceled,
            S::Terminated,
            S::Error,
        ]),
        F::SetReal => m(&[
            S::Instantiated,
            S::InitializationMode,
            S::EventMode,
            S::ContinuousTimeMode,
            S::StepComplete,
        ]),
        F::SetInteger | F::SetBoolean | F::SetString => m(&[
            S::Instantiated,
            S::InitializationMode,
            S::EventMode,
            S::StepComplete,
        ]),
        F::GetFmuState
        | F::SetFmuState
        | F::FreeFmuState
        | F::SerializedFmuStateSize
        | F::SerializeFmuState
        | F::DeSerializeFmuState => ANY_BUT_IN_PROGRESS,
        F::GetDirectionalDerivative => m(&[
            S::InitializationMode,
            S::EventMode,
            S::ContinuousTimeMode,
            S::StepComplete,
            S::StepFailed,
            S::StepCanceled,
            S::Terminated,
            S::Error,
        ]),
        // Model Exchange
        F::EnterEventMode => m(&[S::EventMode, S::ContinuousTimeMode]),
        F::NewDiscreteStates | F::EnterContinuousTimeMode => S::EventMode as u16,
        F::CompletedIntegratorStep | F::SetContinuousStates => S::ContinuousTimeMode as u16,
        F::SetTime => m(&[S::EventMode, S::ContinuousTimeMode]),
        F::GetEventIndicators | F::GetContinuousStates => m(&[
            S::InitializationMode,
            S::EventMode,
            S::ContinuousTimeMode,
            S::Terminated,
            S::Error,
        ]),
        // Initialization Mode too: table of section 3.2.3 and the 2.0.1 erratum.
        F::GetDerivatives => m(&[
            S::InitializationMode,
            S::EventMode,
            S::ContinuousTimeMode,
            S::Terminated,
            S::Error,
        ]),
        F::GetNominalsOfContinuousStates => m(&[
            S::Instantiated,
            S::InitializationMode,
            S::EventMode,
            S::ContinuousTimeMode,
            S::Terminated,
            S::Error,
        ]),
        // Co-Simulation
        F::SetRealInputDerivatives => m(&[S::Instantiated, S::InitializationMode, S::StepComplete]),
        F::GetRealOutputDerivatives => m(&[
            S::StepComplete,
            S::StepFailed,
            S::StepCanceled,
            S::Terminated,
            S::Error,
        ]),
        F::DoStep => S::StepComplete as u16,
        F::CancelStep => S::StepInProgress as u16,
        F::GetStatus
        | F::GetRealStatus
        | F::GetIntegerStatus
        | F::GetBooleanStatus
        | F::GetStringStatus => m(&[
            S::StepComplete,
            S::StepInProgress,
            S::StepFailed,
            S::Terminated,
            S::Error,
        ]),
    }
}

/// The instance functions of FMI 2.0 (all but `fmi2GetTypesPlatform`, `fmi2GetVersion` and
/// `fmi2Instantiate`, which have no instance).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetEventIndicators,
    GetContinuousStates,
    GetDerivatives,
    GetNominalsOfContinuousStates,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Function {
    /// Every instance function.
    pub const ALL: &'static [Function] = &[
        Function::SetDebugLogging,
        Function::FreeInstance,
        Function::SetupExperiment,
        Function::EnterInitializationMode,
        Function::ExitInitializationMode,
        Function::Terminate,
        Function::Reset,
        Function::GetReal,
        Function::GetInteger,
        Function::GetBoolean,
        Function::GetString,
        Function::SetReal,
        Function::SetInteger,
        Function::SetBoolean,
        Function::SetString,
        Function::GetFmuState,
        Function::SetFmuState,
        Function::FreeFmuState,
        Function::SerializedFmuStateSize,
        Function::SerializeFmuState,
        Function::DeSerializeFmuState,
        Function::GetDirectionalDerivative,
        Function::EnterEventMode,
        Function::NewDiscreteStates,
        Function::EnterContinuousTimeMode,
        Function::CompletedIntegratorStep,
        Function::SetTime,
        Function::SetContinuousStates,
        Function::GetEventIndicators,
        Function::GetContinuousStates,
        Function::GetDerivatives,
        Function::GetNominalsOfContinuousStates,
        Function::SetRealInputDerivatives,
        Function::GetRealOutputDerivatives,
        Function::DoStep,
        Function::CancelStep,
        Function::GetStatus,
        Function::GetRealStatus,
        Function::GetIntegerStatus,
        Function::GetBooleanStatus,
        Function::GetStringStatus,
    ];

    /// The exported C name, e.g. `fmi2DoStep`.
    pub fn c_name(self) -> &'static str {
        use Function as F;
        match self {
            F::SetDebugLogging => "fmi2SetDebugLogging",
            F::FreeInstance => "fmi2FreeInstance",
            F::SetupExperiment => "fmi2SetupExperiment",
            F::EnterInitializationMode => "fmi2EnterInitializationMode",
            F::ExitInitializationMode => "fmi2ExitInitializationMode",
            F::Terminate => "fmi2Terminate",
            F::Reset => "fmi2Reset",
            F::GetReal => "fmi2GetReal",
            F::GetInteger => "fmi2GetInteger",
            F::GetBoolean => "fmi2GetBoolean",
            F::GetString => "fmi2GetString",
            F::SetReal => "fmi2SetReal",
            F::SetInteger => "fmi2SetInteger",
            F::SetBoolean => "fmi2SetBoolean",
            F::SetString => "fmi2SetString",
            F::GetFmuState => "fmi2GetFMUstate",
            F::SetFmuState => "fmi2SetFMUstate",
            F::FreeFmuState => "fmi2FreeFMUstate",
            F::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            F::SerializeFmuState => "fmi2SerializeFMUstate",
            F::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            F::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            F::EnterEventMode => "fmi2EnterEventMode",
            F::NewDiscreteStates => "fmi2NewDiscreteStates",
            F::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            F::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            F::SetTime => "fmi2SetTime",
            F::SetContinuousStates => "fmi2SetContinuousStates",
            F::GetEventIndicators => "fmi2GetEventIndicators",
            F::GetContinuousStates => "fmi2GetContinuousStates",
            F::GetDerivatives => "fmi2GetDerivatives",
            F::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
            F::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            F::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            F::DoStep => "fmi2DoStep",
            F::CancelStep => "fmi2CancelStep",
            F::GetStatus => "fmi2GetStatus",
            F::GetRealStatus => "fmi2GetRealStatus",
            F::GetIntegerStatus => "fmi2GetIntegerStatus",
            F::GetBooleanStatus => "fmi2GetBooleanStatus",
            F::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// Whether the function belongs to Model Exchange only.
    pub fn is_model_exchange_only(self) -> bool {
        use Function as F;
        matches!(
            self,
            F::EnterEventMode
                | F::NewDiscreteStates
                | F::EnterContinuousTimeMode
                | F::CompletedIntegratorStep
                | F::SetTime
                | F::SetContinuousStates
                | F::GetEventIndicators
                | F::GetContinuousStates
                | F::GetDerivatives
                | F::GetNominalsOfContinuousStates
        )
    }

    /// Whether the function belongs to Co-Simulation only.
    pub fn is_co_simulation_only(self) -> bool {
        use Function as F;
        matches!(
            self,
            F::SetRealInputDerivatives
                | F::GetRealOutputDerivatives
                | F::DoStep
                | F::CancelStep
                | F::GetStatus
                | F::GetRealStatus
                | F::GetIntegerStatus
                | F::GetBooleanStatus
                | F::GetStringStatus
        )
    }
}
