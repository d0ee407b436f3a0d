//! The C types of the FMI 2.0 standard headers (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`).
//!
//! Only what an exporting FMU needs. The layouts follow the headers of FMI 2.0.4 for the default
//! platform "default": `fmi2Real = double`, `fmi2Integer = int`, `fmi2Boolean = int`,
//! `fmi2Char = char`, `fmi2String = const char*`, `fmi2Byte = char`, `fmi2ValueReference = unsigned int`.

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the opaque pointer to one instance.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's pointer, handed back to its callbacks.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: the opaque pointer to a saved FMU state.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type Fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type Fmi2Real = f64;
/// `fmi2Integer`.
pub type Fmi2Integer = c_int;
/// `fmi2Boolean`.
pub type Fmi2Boolean = c_int;
/// `fmi2Char`.
pub type Fmi2Char = c_char;
/// `fmi2String`.
pub type Fmi2String = *const Fmi2Char;
/// `fmi2Byte`.
pub type Fmi2Byte = c_char;

/// `fmi2True`.
pub const FMI2_TRUE: Fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// The version string returned by `fmi2GetVersion` (`fmi2Version`).
pub const FMI2_VERSION: &std::ffi::CStr = c"2.0";
/// The platform string returned by `fmi2GetTypesPlatform` (`fmi2TypesPlatform`).
pub const FMI2_TYPES_PLATFORM: &std::ffi::CStr = c"default";

/// `fmi2Status`, ordered from best to worst as in the standard.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Fmi2Status {
    /// `fmi2OK`
    Ok = 0,
    /// `fmi2Warning`
    Warning = 1,
    /// `fmi2Discard`
    Discard = 2,
    /// `fmi2Error`
    Error = 3,
    /// `fmi2Fatal`
    Fatal = 4,
    /// `fmi2Pending`
    Pending = 5,
}

impl Fmi2Status {
    /// The name used in the standard, e.g. `fmi2Error`.
    pub fn name(self) -> &'static str {
        match self {
            Fmi2Status::Ok => "fmi2OK",
            Fmi2Status::Warning => "fmi2Warning",
            Fmi2Status::Discard => "fmi2Discard",
            Fmi2Status::Error => "fmi2Error",
            Fmi2Status::Fatal => "fmi2Fatal",
            Fmi2Status::Pending => "fmi2Pending",
        }
    }
}

/// `fmi2Type`: the interface an instance is created for. Kept as the raw `c_int` at the ABI so
/// that a value outside the enum is an error, not undefined behaviour.
pub type Fmi2TypeRaw = c_int;
/// `fmi2ModelExchange`.
pub const FMI2_MODEL_EXCHANGE: Fmi2TypeRaw = 0;
/// `fmi2CoSimulation`.
pub const FMI2_CO_SIMULATION: Fmi2TypeRaw = 1;

/// `fmi2StatusKind`, kept raw for the same reason as [`Fmi2TypeRaw`].
pub type Fmi2StatusKindRaw = c_int;
/// `fmi2DoStepStatus`.
pub const FMI2_DO_STEP_STATUS: Fmi2StatusKindRaw = 0;
/// `fmi2PendingStatus`.
pub const FMI2_PENDING_STATUS: Fmi2StatusKindRaw = 1;
/// `fmi2LastSuccessfulTime`.
pub const FMI2_LAST_SUCCESSFUL_TIME: Fmi2StatusKindRaw = 2;
/// `fmi2Terminated`.
pub const FMI2_TERMINATED: Fmi2StatusKindRaw = 3;

/// `fmi2CallbackLogger`: `void (*)(fmi2ComponentEnvironment, fmi2String instanceName,
/// fmi2Status, fmi2String category, fmi2String message, ...)`. The message is a printf format;
/// the layer always passes `"%s"` and the text as the one variadic argument.
pub type Fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        Fmi2ComponentEnvironment,
        Fmi2String,
        Fmi2Status,
        Fmi2String,
        Fmi2String,
        ...
    ),
>;
/// `fmi2CallbackAllocateMemory`.
pub type Fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory`.
pub type Fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// `fmi2StepFinished`.
pub type Fmi2StepFinished = Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct Fmi2CallbackFunctions {
    /// `logger`
    pub logger: Fmi2CallbackLogger,
    /// `allocateMemory` (never used: the FMUs declare `canNotUseMemoryManagementFunctions`)
    pub allocate_memory: Fmi2CallbackAllocateMemory,
    /// `freeMemory` (never used)
    pub free_memory: Fmi2CallbackFreeMemory,
    /// `stepFinished` (never used: no asynchronous doStep)
    pub step_finished: Fmi2StepFinished,
    /// `componentEnvironment`
    pub component_environment: Fmi2ComponentEnvironment,
}

/// `fmi2EventInfo`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Fmi2EventInfo {
    /// `newDiscreteStatesNeeded`
    pub new_discrete_states_needed: Fmi2Boolean,
    /// `terminateSimulation`
    pub terminate_simulation: Fmi2Boolean,
    /// `nominalsOfContinuousStatesChanged`
    pub nominals_of_continuous_states_changed: Fmi2Boolean,
    /// `valuesOfContinuousStatesChanged`
    pub values_of_continuous_states_changed: Fmi2Boolean,
    /// `nextEventTimeDefined`
    pub next_event_time_defined: Fmi2Boolean,
    /// `nextEventTime`
    pub next_event_time: Fmi2Real,
}
