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
    #[inline]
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

/// Where the get functions (and `fmi2GetDirectionalDerivative`) are allowed.
const GET: u16 = m(&[
    S::InitializationMode,
    S::EventMode,
    S::ContinuousTimeMode,
    S::StepComplete,
    S::StepFailed,
    S::StepCanceled,
    S::Terminated,
    S::Error,
]);

/// Where `fmi2SetInteger`, `fmi2SetBoolean` and `fmi2SetString` are allowed.
const SET_DISCRETE: u16 = m(&[
    S::Instantiated,
    S::InitializationMode,
    S::EventMode,
    S::StepComplete,
]);

/// Where the Model Exchange state getters are allowed.
const ME_GET: u16 = m(&[
    S::InitializationMode,
    S::EventMode,
    S::ContinuousTimeMode,
    S::Terminated,
    S::Error,
]);

/// Where the Co-Simulation status functions are allowed.
const STATUS: u16 = m(&[
    S::StepComplete,
    S::StepInProgress,
    S::StepFailed,
    S::Terminated,
    S::Error,
]);

/// The FMI 2.0 function list, written once: every function with its C name, the body in
/// [`crate::api`] that implements it, its C signature and, for the instance functions, the
/// states the standard allows it in (the masks follow the Reference FMUs, with `error` and
/// `fatal` kept apart from `terminated`). It hands the rows to the macro named in brackets,
/// which generates from them: [`Function`] with its names and masks here, the exported
/// shims in [`export_fmi2!`](crate::export_fmi2).
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_functions {
    ([$($callback:tt)+] $($extra:tt)*) => {
        $($callback)+! {
            ($($extra)*)
        free {
            fmi2GetTypesPlatform = get_types_platform() -> *const ::std::ffi::c_char;
            fmi2GetVersion = get_version() -> *const ::std::ffi::c_char;
        }
        instantiate {
            fmi2Instantiate = instantiate(name: Fmi2String, ty: Fmi2TypeRaw, guid: Fmi2String, res: Fmi2String, f: *const Fmi2CallbackFunctions, visible: Fmi2Boolean, on: Fmi2Boolean) -> Fmi2Component;
        }
        common {
            SetDebugLogging: fmi2SetDebugLogging = set_debug_logging(c: Fmi2Component, on: Fmi2Boolean, n: usize, cats: *const Fmi2String) -> Fmi2Status,
                allowed ANY;
            FreeInstance: fmi2FreeInstance = free_instance(c: Fmi2Component) -> (),
                allowed ANY_BUT_IN_PROGRESS | S::Fatal as u16;
            SetupExperiment: fmi2SetupExperiment = setup_experiment(c: Fmi2Component, tol_def: Fmi2Boolean, tol: Fmi2Real, start: Fmi2Real, stop_def: Fmi2Boolean, stop: Fmi2Real) -> Fmi2Status,
                allowed S::Instantiated as u16;
            EnterInitializationMode: fmi2EnterInitializationMode = enter_initialization_mode(c: Fmi2Component) -> Fmi2Status,
                allowed S::Instantiated as u16;
            ExitInitializationMode: fmi2ExitInitializationMode = exit_initialization_mode(c: Fmi2Component) -> Fmi2Status,
                allowed S::InitializationMode as u16;
            Terminate: fmi2Terminate = terminate(c: Fmi2Component) -> Fmi2Status,
                allowed m(&[S::EventMode, S::ContinuousTimeMode, S::StepComplete, S::StepFailed]);
            Reset: fmi2Reset = reset(c: Fmi2Component) -> Fmi2Status,
                allowed ANY_BUT_IN_PROGRESS;
            GetReal: fmi2GetReal = get_real(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, v: *mut Fmi2Real) -> Fmi2Status,
                allowed GET;
            GetInteger: fmi2GetInteger = get_integer(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, v: *mut Fmi2Integer) -> Fmi2Status,
                allowed GET;
            GetBoolean: fmi2GetBoolean = get_boolean(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, v: *mut Fmi2Boolean) -> Fmi2Status,
                allowed GET;
            GetString: fmi2GetString = get_string(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, v: *mut Fmi2String) -> Fmi2Status,
                allowed GET;
            SetReal: fmi2SetReal = set_real(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, v: *const Fmi2Real) -> Fmi2Status,
                allowed m(&[S::Instantiated, S::InitializationMode, S::EventMode, S::ContinuousTimeMode, S::StepComplete]);
            SetInteger: fmi2SetInteger = set_integer(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, v: *const Fmi2Integer) -> Fmi2Status,
                allowed SET_DISCRETE;
            SetBoolean: fmi2SetBoolean = set_boolean(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, v: *const Fmi2Boolean) -> Fmi2Status,
                allowed SET_DISCRETE;
            SetString: fmi2SetString = set_string(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, v: *const Fmi2String) -> Fmi2Status,
                allowed SET_DISCRETE;
            GetFmuState: fmi2GetFMUstate = get_fmu_state(c: Fmi2Component, s: *mut Fmi2FmuState) -> Fmi2Status,
                allowed ANY_BUT_IN_PROGRESS;
            SetFmuState: fmi2SetFMUstate = set_fmu_state(c: Fmi2Component, s: Fmi2FmuState) -> Fmi2Status,
                allowed ANY_BUT_IN_PROGRESS;
            FreeFmuState: fmi2FreeFMUstate = free_fmu_state(c: Fmi2Component, s: *mut Fmi2FmuState) -> Fmi2Status,
                allowed ANY_BUT_IN_PROGRESS;
            SerializedFmuStateSize: fmi2SerializedFMUstateSize = serialized_fmu_state_size(c: Fmi2Component, s: Fmi2FmuState, size: *mut usize) -> Fmi2Status,
                allowed ANY_BUT_IN_PROGRESS;
            SerializeFmuState: fmi2SerializeFMUstate = serialize_fmu_state(c: Fmi2Component, s: Fmi2FmuState, bytes: *mut Fmi2Byte, size: usize) -> Fmi2Status,
                allowed ANY_BUT_IN_PROGRESS;
            DeSerializeFmuState: fmi2DeSerializeFMUstate = deserialize_fmu_state(c: Fmi2Component, bytes: *const Fmi2Byte, size: usize, s: *mut Fmi2FmuState) -> Fmi2Status,
                allowed ANY_BUT_IN_PROGRESS;
            GetDirectionalDerivative: fmi2GetDirectionalDerivative = get_directional_derivative(c: Fmi2Component, vu: *const Fmi2ValueReference, nu: usize, vk: *const Fmi2ValueReference, nk: usize, dk: *const Fmi2Real, du: *mut Fmi2Real) -> Fmi2Status,
                allowed GET;
        }
        model_exchange {
            EnterEventMode: fmi2EnterEventMode = enter_event_mode(c: Fmi2Component) -> Fmi2Status,
                allowed m(&[S::EventMode, S::ContinuousTimeMode]);
            NewDiscreteStates: fmi2NewDiscreteStates = new_discrete_states(c: Fmi2Component, info: *mut Fmi2EventInfo) -> Fmi2Status,
                allowed S::EventMode as u16;
            EnterContinuousTimeMode: fmi2EnterContinuousTimeMode = enter_continuous_time_mode(c: Fmi2Component) -> Fmi2Status,
                allowed S::EventMode as u16;
            CompletedIntegratorStep: fmi2CompletedIntegratorStep = completed_integrator_step(c: Fmi2Component, no_set: Fmi2Boolean, enter: *mut Fmi2Boolean, term: *mut Fmi2Boolean) -> Fmi2Status,
                allowed S::ContinuousTimeMode as u16;
            SetTime: fmi2SetTime = set_time(c: Fmi2Component, t: Fmi2Real) -> Fmi2Status,
                allowed m(&[S::EventMode, S::ContinuousTimeMode]);
            SetContinuousStates: fmi2SetContinuousStates = set_continuous_states(c: Fmi2Component, x: *const Fmi2Real, nx: usize) -> Fmi2Status,
                allowed S::ContinuousTimeMode as u16;
            GetEventIndicators: fmi2GetEventIndicators = get_event_indicators(c: Fmi2Component, z: *mut Fmi2Real, ni: usize) -> Fmi2Status,
                allowed ME_GET;
            GetContinuousStates: fmi2GetContinuousStates = get_continuous_states(c: Fmi2Component, x: *mut Fmi2Real, nx: usize) -> Fmi2Status,
                allowed ME_GET;
            // Initialization Mode too: table of section 3.2.3 and the 2.0.1 erratum.
            GetDerivatives: fmi2GetDerivatives = get_derivatives(c: Fmi2Component, dx: *mut Fmi2Real, nx: usize) -> Fmi2Status,
                allowed ME_GET;
            GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStates = get_nominals_of_continuous_states(c: Fmi2Component, x: *mut Fmi2Real, nx: usize) -> Fmi2Status,
                allowed m(&[S::Instantiated, S::InitializationMode, S::EventMode, S::ContinuousTimeMode, S::Terminated, S::Error]);
        }
        co_simulation {
            SetRealInputDerivatives: fmi2SetRealInputDerivatives = set_real_input_derivatives(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, order: *const Fmi2Integer, v: *const Fmi2Real) -> Fmi2Status,
                allowed m(&[S::Instantiated, S::InitializationMode, S::StepComplete]);
            GetRealOutputDerivatives: fmi2GetRealOutputDerivatives = get_real_output_derivatives(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, order: *const Fmi2Integer, v: *mut Fmi2Real) -> Fmi2Status,
                allowed m(&[S::StepComplete, S::StepFailed, S::StepCanceled, S::Terminated, S::Error]);
            DoStep: fmi2DoStep = do_step(c: Fmi2Component, t: Fmi2Real, h: Fmi2Real, no_set: Fmi2Boolean) -> Fmi2Status,
                allowed S::StepComplete as u16;
            CancelStep: fmi2CancelStep = cancel_step(c: Fmi2Component) -> Fmi2Status,
                allowed S::StepInProgress as u16;
            GetStatus: fmi2GetStatus = get_status(c: Fmi2Component, kind: Fmi2StatusKindRaw, v: *mut Fmi2Status) -> Fmi2Status,
                allowed STATUS;
            GetRealStatus: fmi2GetRealStatus = get_real_status(c: Fmi2Component, kind: Fmi2StatusKindRaw, v: *mut Fmi2Real) -> Fmi2Status,
                allowed STATUS;
            GetIntegerStatus: fmi2GetIntegerStatus = get_integer_status(c: Fmi2Component, kind: Fmi2StatusKindRaw, v: *mut Fmi2Integer) -> Fmi2Status,
                allowed STATUS;
            GetBooleanStatus: fmi2GetBooleanStatus = get_boolean_status(c: Fmi2Component, kind: Fmi2StatusKindRaw, v: *mut Fmi2Boolean) -> Fmi2Status,
                allowed STATUS;
            GetStringStatus: fmi2GetStringStatus = get_string_status(c: Fmi2Component, kind: Fmi2StatusKindRaw, v: *mut Fmi2String) -> Fmi2Status,
                allowed STATUS;
        }
        }
    };
}

/// Generates [`Function`] from the rows of [`fmi2_functions!`](crate::fmi2_functions).
macro_rules! function_items {
    (
        ()
        free { $($free:tt)* }
        instantiate { $($instantiate:tt)* }
        common { $($cv:ident : $cc:ident = $cb:ident ($($ca:tt)*) -> $cr:ty, allowed $cm:expr;)* }
        model_exchange { $($mv:ident : $mc:ident = $mb:ident ($($ma:tt)*) -> $mr:ty, allowed $mm:expr;)* }
        co_simulation { $($sv:ident : $sc:ident = $sb:ident ($($sa:tt)*) -> $sr:ty, allowed $sm:expr;)* }
    ) => {
        /// The instance functions of FMI 2.0 (all but `fmi2GetTypesPlatform`, `fmi2GetVersion`
        /// and `fmi2Instantiate`, which have no instance).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum Function {
            $(#[doc = concat!("`", stringify!($cc), "`")] $cv,)*
            $(#[doc = concat!("`", stringify!($mc), "` (Model Exchange)")] $mv,)*
            $(#[doc = concat!("`", stringify!($sc), "` (Co-Simulation)")] $sv,)*
        }

        impl Function {
            /// Every instance function.
            pub const ALL: &'static [Function] = &[
                $(Function::$cv,)* $(Function::$mv,)* $(Function::$sv,)*
            ];

            /// The exported C name, e.g. `fmi2DoStep`.
            #[inline]
            pub fn c_name(self) -> &'static str {
                match self {
                    $(Function::$cv => stringify!($cc),)*
                    $(Function::$mv => stringify!($mc),)*
                    $(Function::$sv => stringify!($sc),)*
                }
            }

            /// Whether the function belongs to Model Exchange only.
            #[inline]
            pub fn is_model_exchange_only(self) -> bool {
                matches!(self, $(Function::$mv)|*)
            }

            /// Whether the function belongs to Co-Simulation only.
            #[inline]
            pub fn is_co_simulation_only(self) -> bool {
                matches!(self, $(Function::$sv)|*)
            }
        }

        /// The allowed-state mask of each instance function.
        #[inline]
        pub const fn allowed(function: Function) -> u16 {
            match function {
                $(Function::$cv => $cm,)*
                $(Function::$mv => $mm,)*
                $(Function::$sv => $sm,)*
            }
        }
    };
}

fmi2_functions!([function_items]);
