//! The bodies of every FMI 2.0 function, generic over the model. The exported `extern "C"`
//! shims of [`export_fmi2!`](crate::export_fmi2) call these and nothing else.
//!
//! Every function here:
//! 1. rejects a null or foreign instance pointer with `fmi2Error`;
//! 2. runs its body inside `catch_unwind`: a panic is logged, poisons the instance (only
//!    `fmi2Reset`, `fmi2FreeInstance` and `fmi2SetDebugLogging` work afterwards) and returns
//!    `fmi2Error`, so no panic ever crosses the C ABI;
//! 3. checks the state machine ([`crate::state::allowed`]) and the interface of the instance;
//! 4. checks null pointers and counts before it reads or writes any array;
//! 5. logs the reason of every non-OK status through the instance's logger, and moves the
//!    instance to the `error` state on `fmi2Error` (the standard's rule).

use std::ffi::{CStr, c_char};
use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::fmu_state::{self, LayerSnapshot, SavedState};
use crate::instance::{CallResult, Failure, Instance, Interface, instance_tag, state_tag};
use crate::logger::{Category, Logger};
use crate::model::Fmi2Model;
use crate::state::{Function, State, allowed};
use crate::types::*;
use crate::vars::TypeKind;
use crate::xml;

/// Relative tolerance for matching `currentCommunicationPoint` with the instance's time.
const TIME_TOLERANCE: f64 = 1e-9;

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

/// The instance behind `c`, if `c` is a live instance of model `M`.
///
/// # Safety
/// `c` must be null or a pointer returned by `fmi2Instantiate` of this library that has not
/// been freed. A pointer to some other live object is detected by its tag with high
/// probability, but the standard makes it the importer's duty not to pass one.
unsafe fn instance_mut<'a, M: Fmi2Model>(c: Fmi2Component) -> Option<&'a mut Instance<M>> {
    if c.is_null() || !(c as usize).is_multiple_of(std::mem::align_of::<Instance<M>>()) {
        return None;
    }
    // SAFETY: per this function's contract `c` points to a live allocation of ours; `Instance`
    // is `repr(C)` with the `u64` tag first, so reading it needs no reference to the whole.
    let tag = unsafe { std::ptr::read(c as *const u64) };
    if tag != instance_tag(M::INFO.model_identifier) {
        return None;
    }
    // SAFETY: the tag says `c` came from `Box::into_raw(Box<Instance<M>>)` in
    // `instantiate::<M>` and is not freed (freeing clears the tag); the importer calls one
    // instance from one thread at a time (FMI 2.0 section 2.1.4), so this is the only reference.
    Some(unsafe { &mut *(c as *mut Instance<M>) })
}

/// The boundary every instance function goes through (see the module docs).
///
/// # Safety
/// As [`instance_mut`].
unsafe fn call<M: Fmi2Model>(
    c: Fmi2Component,
    function: Function,
    args: impl FnOnce() -> String,
    body: impl FnOnce(&mut Instance<M>) -> CallResult<Fmi2Status>,
) -> Fmi2Status {
    // SAFETY: forwarded contract of this function.
    let Some(inst) = (unsafe { instance_mut::<M>(c) }) else {
        return Fmi2Status::Error;
    };
    let name = function.c_name();
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        if inst.logger.is_enabled(Category::Calls) {
            inst.logger.log(
                Fmi2Status::Ok,
                Category::Calls,
                &format!("{name}({})", args()),
            );
        }
        if inst.poisoned
            && !matches!(
                function,
                Function::Reset
                    | Function::FreeInstance
                    | Function::SetDebugLogging
                    | Function::SetFmuState
                    | Function::DeSerializeFmuState
                    | Function::FreeFmuState
            )
        {
            return Err(Failure::error(format!(
                "{name}: the instance was poisoned by an internal error; only fmi2Reset, \
                 fmi2SetFMUstate and fmi2FreeInstance are possible"
            )));
        }
        if !inst.state.is_in(allowed(function)) {
            return Err(Failure::error(format!(
                "{name} is not allowed in state {} (FMI 2.0 state machine)",
                inst.state.name()
            )));
        }
        if function.is_model_exchange_only() && inst.interface != Interface::ModelExchange {
            return Err(Failure::error(format!(
                "{name} is a Model Exchange function, this instance is Co-Simulation"
            )));
        }
        if function.is_co_simulation_only() && inst.interface != Interface::CoSimulation {
            return Err(Failure::error(format!(
                "{name} is a Co-Simulation function, this instance is Model Exchange"
            )));
        }
        body(inst)
    }));
    match outcome {
        Ok(Ok(status)) => status,
        Ok(Err(failure)) => {
            let message = if failure.message.starts_with(name) {
                failure.message
            } else {
                format!("{name}: {}", failure.message)
            };
            inst.logger.status(failure.status, &message);
            if failure.status >= Fmi2Status::Error {
                inst.state = State::Error;
            }
            failure.status
        }
        Err(payload) => {
            inst.poisoned = true;
            inst.state = State::Error;
            let message = format!(
                "{name}: internal error (panic): {}",
                panic_message(&*payload)
            );
            // The logger itself cannot panic on a valid message; guard it anyway.
            let _ = catch_unwind(AssertUnwindSafe(|| {
                inst.logger.status(Fmi2Status::Error, &message)
            }));
            Fmi2Status::Error
        }
    }
}

/// Reads a C string argument; `None` if null or not UTF-8.
///
/// # Safety
/// `s` is null or a valid NUL-terminated string.
unsafe fn c_str<'a>(s: *const c_char) -> Option<&'a str> {
    if s.is_null() {
        return None;
    }
    // SAFETY: non-null and NUL-terminated per contract.
    unsafe { CStr::from_ptr(s) }.to_str().ok()
}

/// A slice from a C array, checked for null when `n > 0`.
///
/// # Safety
/// `ptr` is null or points to `n` readable elements.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(Failure::error(format!(
            "argument {what} is NULL but its count is {n}"
        )));
    }
    // SAFETY: non-null and, per contract, valid for `n` reads.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// A mutable slice from a C array, checked for null when `n > 0`.
///
/// # Safety
/// `ptr` is null or points to `n` writable elements not aliased by any other argument.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> CallResult<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(Failure::error(format!(
            "argument {what} is NULL but its count is {n}"
        )));
    }
    // SAFETY: non-null and, per contract, valid for `n` writes.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// A writable single output argument.
///
/// # Safety
/// `ptr` is null or valid for one write.
unsafe fn out<'a, T>(ptr: *mut T, what: &str) -> CallResult<&'a mut T> {
    if ptr.is_null() {
        return Err(Failure::error(format!("argument {what} is NULL")));
    }
    // SAFETY: non-null and valid for writes per contract.
    Ok(unsafe { &mut *ptr })
}

fn list<T: std::fmt::Debug>(items: &[T]) -> String {
    let mut s = String::from("[");
    for (i, x) in items.iter().enumerate() {
        if i > 0 {
            s.push_str(", ");
        }
        let _ = write!(s, "{x:?}");
    }
    s.push(']');
    s
}

// ----------------------------------------------------------------------------------------------
// Functions without an instance
// ----------------------------------------------------------------------------------------------

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> *const c_char {
    FMI2_TYPES_PLATFORM.as_ptr()
}

/// `fmi2GetVersion`.
pub fn get_version() -> *const c_char {
    FMI2_VERSION.as_ptr()
}

/// `fmi2Instantiate`. Returns null, after logging why through `functions->logger` where there
/// is one, if the type is not offered, the GUID is not this FMU's, or an argument is invalid.
/// `fmuResourceLocation` may be null: these FMUs need no resources.
///
/// # Safety
/// Pointer arguments are null or valid as the standard describes.
pub unsafe fn instantiate<M: Fmi2Model>(
    instance_name: Fmi2String,
    fmu_type: Fmi2TypeRaw,
    fmu_guid: Fmi2String,
    _fmu_resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null, and per contract a valid fmi2CallbackFunctions.
        let functions = unsafe { *functions };
        // SAFETY: null or a valid C string per contract.
        let name = unsafe { c_str(instance_name) };
        let logger = Logger::new(
            functions.logger,
            functions.component_environment,
            name.unwrap_or("?"),
            logging_on != FMI2_FALSE,
        );
        let fail = |message: String| {
            logger.status(Fmi2Status::Error, &format!("fmi2Instantiate: {message}"));
            std::ptr::null_mut()
        };
        let Some(_) = name else {
            return fail("instanceName is NULL or not UTF-8".into());
        };
        let interface = match fmu_type {
            FMI2_MODEL_EXCHANGE if M::INFO.model_exchange => Interface::ModelExchange,
            FMI2_CO_SIMULATION if M::INFO.co_simulation => Interface::CoSimulation,
            FMI2_MODEL_EXCHANGE => return fail("this FMU does not offer Model Exchange".into()),
            FMI2_CO_SIMULATION => return fail("this FMU does not offer Co-Simulation".into()),
            other => {
                return fail(format!(
                    "fmuType {other} is neither fmi2ModelExchange nor fmi2CoSimulation"
                ));
            }
        };
        let guid = xml::guid::<M>();
        // SAFETY: null or a valid C string per contract.
        match unsafe { c_str(fmu_guid) } {
            Some(g) if g == guid => {}
            Some(g) => {
                return fail(format!(
                    "GUID {g} does not match this FMU's GUID {guid}: the modelDescription.xml \
                     and the binary are from different versions"
                ));
            }
            None => return fail("fmuGUID is NULL or not UTF-8".into()),
        }
        let inst = Instance::<M>::new(interface, logger, guid);
        inst.log_event(&format!(
            "instantiated {} for {:?}",
            M::INFO.model_identifier,
            interface
        ));
        Box::into_raw(Box::new(inst)) as Fmi2Component
    }));
    outcome.unwrap_or_else(|payload| {
        // Report the panic through the importer's logger if there is one.
        let _ = catch_unwind(AssertUnwindSafe(|| {
            if functions.is_null() {
                return;
            }
            // SAFETY: non-null, and per contract a valid fmi2CallbackFunctions.
            let functions = unsafe { *functions };
            // SAFETY: null or a valid C string per contract.
            let name = unsafe { c_str(instance_name) }.unwrap_or("?");
            let logger = Logger::new(
                functions.logger,
                functions.component_environment,
                name,
                false,
            );
            logger.status(
                Fmi2Status::Error,
                &format!(
                    "fmi2Instantiate: internal error (panic): {}",
                    panic_message(&*payload)
                ),
            );
        }));
        std::ptr::null_mut()
    })
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` is null or a live instance of this library; it is invalid afterwards.
pub unsafe fn free_instance<M: Fmi2Model>(c: Fmi2Component) {
    // SAFETY: forwarded contract.
    let status = unsafe {
        call::<M>(c, Function::FreeInstance, String::new, |_| {
            Ok(Fmi2Status::Ok)
        })
    };
    if status != Fmi2Status::Ok {
        // Freeing is allowed in every state; a failure here means `c` is not an instance of
        // ours (or it is being freed mid-step), so it must not be freed.
        return;
    }
    let _ = catch_unwind(|| {
        // SAFETY: `call` confirmed `c` is a live `Instance<M>` created by `Box::into_raw`;
        // ownership returns to the Box here and the importer must not use `c` again.
        let mut inst = unsafe { Box::from_raw(c as *mut Instance<M>) };
        // A stale copy of the pointer no longer passes the tag check.
        inst.tag = 0;
        for state in std::mem::take(&mut inst.live_states) {
            // SAFETY: every address in `live_states` is a SavedState<M> from Box::into_raw
            // that this instance handed out and that was not freed (freeing removes it).
            let mut saved = unsafe { Box::from_raw(state as *mut SavedState<M>) };
            saved.tag = 0;
        }
    });
}

// ----------------------------------------------------------------------------------------------
// Common functions
// ----------------------------------------------------------------------------------------------

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn set_debug_logging<M: Fmi2Model>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::SetDebugLogging,
            || format!("loggingOn={logging_on}, nCategories={n_categories}"),
            |inst| {
                let on = logging_on != FMI2_FALSE;
                // SAFETY: `categories` has `n_categories` entries per contract.
                let cats = slice(categories, n_categories, "categories")?;
                if cats.is_empty() {
                    inst.logger.set_all(on);
                    if on {
                        inst.logger.set_category("logAll", true);
                    }
                    return Ok(Fmi2Status::Ok);
                }
                // Validate all names first so that a bad list changes nothing.
                let mut names = Vec::with_capacity(cats.len());
                for (i, &cat) in cats.iter().enumerate() {
                    // SAFETY: each entry is null or a valid C string per contract.
                    let name = c_str(cat).ok_or_else(|| {
                        Failure::error(format!("categories[{i}] is NULL or not UTF-8"))
                    })?;
                    let known = name == Category::ALL_NAME
                        || Category::ALL.iter().any(|(c, _)| c.name() == name);
                    if !known {
                        return Err(Failure::error(format!(
                            "unknown log category \"{name}\" (declared: logAll, {})",
                            Category::ALL
                                .iter()
                                .map(|(c, _)| c.name())
                                .collect::<Vec<_>>()
                                .join(", ")
                        )));
                    }
                    names.push(name);
                }
                for name in names {
                    inst.logger.set_category(name, on);
                }
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn setup_experiment<M: Fmi2Model>(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::SetupExperiment,
            || {
                format!(
                    "toleranceDefined={tolerance_defined}, tolerance={tolerance}, \
                     startTime={start_time}, stopTimeDefined={stop_time_defined}, stopTime={stop_time}"
                )
            },
            |inst| {
                if !start_time.is_finite() {
                    return Err(Failure::error(format!(
                        "startTime {start_time} is not finite"
                    )));
                }
                // A Co-Simulation FMU may ignore the tolerance: a bad one is only a warning.
                let tolerance_ok =
                    tolerance_defined == FMI2_FALSE || (tolerance.is_finite() && tolerance > 0.0);
                let stop = if stop_time_defined != FMI2_FALSE {
                    if !(stop_time.is_finite() && stop_time >= start_time) {
                        return Err(Failure::error(format!(
                            "stopTime {stop_time} is not a finite time at or after startTime {start_time}"
                        )));
                    }
                    Some(stop_time)
                } else {
                    None
                };
                inst.start_time = start_time;
                inst.time = start_time;
                inst.stop_time = stop;
                if !tolerance_ok {
                    inst.logger.status(
                        Fmi2Status::Warning,
                        &format!(
                            "fmi2SetupExperiment: tolerance {tolerance} is not positive; ignored"
                        ),
                    );
                    return Ok(Fmi2Status::Warning);
                }
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn enter_initialization_mode<M: Fmi2Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::EnterInitializationMode, String::new, |inst| {
            inst.model.enter_initialization(inst.start_time)?;
            inst.time = inst.start_time;
            inst.state = State::InitializationMode;
            inst.log_event("entered initialization mode");
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2ExitInitializationMode`: the model checks its parameters here; a bad one is an
/// `fmi2Error` naming it.
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn exit_initialization_mode<M: Fmi2Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::ExitInitializationMode, String::new, |inst| {
            inst.model.exit_initialization()?;
            inst.state = match inst.interface {
                Interface::ModelExchange => State::EventMode,
                Interface::CoSimulation => State::StepComplete,
            };
            inst.log_event(&format!("initialized, now in state {}", inst.state.name()));
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2Terminate`.
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn terminate<M: Fmi2Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::Terminate, String::new, |inst| {
            inst.state = State::Terminated;
            inst.log_event("terminated");
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2Reset`.
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn reset<M: Fmi2Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::Reset, String::new, |inst| {
            inst.reset();
            inst.log_event("reset to the instantiated state");
            Ok(Fmi2Status::Ok)
        })
    }
}

macro_rules! getter {
    ($(#[$doc:meta])* $fn_name:ident, $function:ident, $c_ty:ty, $kind:ident, |$inst:ident, $vr:ident| $get:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `vr` and `value` are null or hold `nvr` elements.
        pub unsafe fn $fn_name<M: Fmi2Model>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *mut $c_ty,
        ) -> Fmi2Status {
            // SAFETY: forwarded contract.
            unsafe {
                call::<M>(
                    c,
                    Function::$function,
                    || format!("nvr={nvr}, vr={}", list(slice(vr, nvr, "vr").unwrap_or(&[]))),
                    |$inst| {
                        let vrs = slice(vr, nvr, "vr")?;
                        let values = slice_mut(value, nvr, "value")?;
                        for (&$vr, v) in vrs.iter().zip(values.iter_mut()) {
                            let spec = $inst.variable($vr, TypeKind::$kind)?;
                            *v = ($get).map_err(|e| {
                                Failure::from(e).with_context(spec.name)
                            })?;
                        }
                        Ok(Fmi2Status::Ok)
                    },
                )
            }
        }
    };
}

impl Failure {
    fn with_context(mut self, variable: &str) -> Self {
        self.message = format!("variable \"{variable}\": {}", self.message);
        self
    }
}

getter!(
    /// `fmi2GetReal`: every value returned is finite, else `fmi2Error` naming the variable.
    get_real, GetReal, Fmi2Real, Real, |inst, vr| {
        inst.model.get_real(vr).and_then(|x| {
            if x.is_finite() {
                Ok(x)
            } else {
                Err(crate::ModelError::error(format!("value {x:?} is not finite")))
            }
        })
    }
);
getter!(
    /// `fmi2GetInteger`.
    get_integer, GetInteger, Fmi2Integer, Integer, |inst, vr| inst.model.get_integer(vr)
);
getter!(
    /// `fmi2GetBoolean`.
    get_boolean, GetBoolean, Fmi2Boolean, Boolean, |inst, vr| {
        inst.model.get_boolean(vr).map(|b| if b { FMI2_TRUE } else { FMI2_FALSE })
    }
);

/// `fmi2GetString`: these models have no String variables, so any value reference is an error.
///
/// # Safety
/// `vr` and `value` are null or hold `nvr` elements.
pub unsafe fn get_string<M: Fmi2Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::GetString,
            || format!("nvr={nvr}"),
            |inst| {
                let vrs = slice(vr, nvr, "vr")?;
                let _ = slice_mut(value, nvr, "value")?;
                for &r in vrs {
                    inst.variable(r, TypeKind::String)?;
                }
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

macro_rules! setter {
    ($(#[$doc:meta])* $fn_name:ident, $function:ident, $c_ty:ty, $kind:ident, |$inst:ident, $vr:ident, $v:ident| $set:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `vr` and `value` are null or hold `nvr` elements.
        pub unsafe fn $fn_name<M: Fmi2Model>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *const $c_ty,
        ) -> Fmi2Status {
            // SAFETY: forwarded contract.
            unsafe {
                call::<M>(
                    c,
                    Function::$function,
                    || {
                        format!(
                            "nvr={nvr}, vr={}, value={}",
                            list(slice(vr, nvr, "vr").unwrap_or(&[])),
                            list(slice(value, nvr, "value").unwrap_or(&[]))
                        )
                    },
                    |$inst| {
                        let vrs = slice(vr, nvr, "vr")?;
                        let values = slice(value, nvr, "value")?;
                        for (&$vr, &$v) in vrs.iter().zip(values.iter()) {
                            let spec = $inst.variable($vr, TypeKind::$kind)?;
                            $inst.check_settable(spec)?;
                            ($set).map_err(|e| Failure::from(e).with_context(spec.name))?;
                        }
                        Ok(Fmi2Status::Ok)
                    },
                )
            }
        }
    };
}

setter!(
    /// `fmi2SetReal`: NaN and infinite values are rejected with `fmi2Error` naming the variable.
    set_real, SetReal, Fmi2Real, Real, |inst, vr, v| {
        if v.is_finite() {
            inst.model.set_real(vr, v)
        } else {
            Err(crate::ModelError::error(format!("value {v:?} is not finite")))
        }
    }
);
setter!(
    /// `fmi2SetInteger`.
    set_integer, SetInteger, Fmi2Integer, Integer, |inst, vr, v| inst.model.set_integer(vr, v)
);
setter!(
    /// `fmi2SetBoolean`.
    set_boolean, SetBoolean, Fmi2Boolean, Boolean, |inst, vr, v| {
        inst.model.set_boolean(vr, v != FMI2_FALSE)
    }
);

/// `fmi2SetString`: these models have no String variables.
///
/// # Safety
/// `vr` and `value` are null or hold `nvr` elements.
pub unsafe fn set_string<M: Fmi2Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::SetString,
            || format!("nvr={nvr}"),
            |inst| {
                let vrs = slice(vr, nvr, "vr")?;
                let _ = slice(value, nvr, "value")?;
                for &r in vrs {
                    inst.variable(r, TypeKind::String)?;
                }
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

// ----------------------------------------------------------------------------------------------
// FMU state
// ----------------------------------------------------------------------------------------------

fn snapshot<M: Fmi2Model>(inst: &Instance<M>) -> LayerSnapshot {
    LayerSnapshot {
        state: inst.state,
        time: inst.time,
        start_time: inst.start_time,
        stop_time: inst.stop_time,
        terminate_requested: inst.terminate_requested,
        model_exchange: inst.interface == Interface::ModelExchange,
    }
}

fn restore<M: Fmi2Model>(inst: &mut Instance<M>, model: M, layer: &LayerSnapshot) -> CallResult {
    let is_me = inst.interface == Interface::ModelExchange;
    if layer.model_exchange != is_me {
        return Err(Failure::error(
            "the FMU state was saved by an instance of the other interface (Model Exchange vs \
             Co-Simulation)",
        ));
    }
    let allowed_states: &[State] = if is_me {
        &[
            State::Instantiated,
            State::InitializationMode,
            State::EventMode,
            State::ContinuousTimeMode,
            State::Terminated,
        ]
    } else {
        &[
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
            State::StepFailed,
            State::Terminated,
        ]
    };
    if !allowed_states.contains(&layer.state) {
        return Err(Failure::error(format!(
            "the FMU state holds state-machine state {}, which this interface cannot restore",
            layer.state.name()
        )));
    }
    inst.model = model;
    inst.model.set_interface(inst.interface);
    inst.state = layer.state;
    inst.time = layer.time;
    inst.start_time = layer.start_time;
    inst.stop_time = layer.stop_time;
    inst.terminate_requested = layer.terminate_requested;
    inst.poisoned = false;
    Ok(())
}

/// The saved state behind `state`, if it is one of this model type.
///
/// # Safety
/// `state` is null or a pointer made by this library's `fmi2GetFMUstate` /
/// `fmi2DeSerializeFMUstate` and not yet freed.
unsafe fn saved_state<'a, M: Fmi2Model>(
    inst: &Instance<M>,
    state: Fmi2FmuState,
) -> CallResult<&'a mut SavedState<M>> {
    if state.is_null() {
        return Err(Failure::error("FMUstate is NULL"));
    }
    if !inst.live_states.contains(&(state as usize)) {
        return Err(Failure::error(
            "FMUstate is not a live FMU state of this instance (freed, or from another instance)",
        ));
    }
    // SAFETY: the address is in `live_states`: a SavedState<M> from Box::into_raw that this
    // instance handed out and has not freed.
    let saved = unsafe { &mut *(state as *mut SavedState<M>) };
    if saved.tag != state_tag(M::INFO.model_identifier) {
        return Err(Failure::error("FMUstate is not an FMU state of this FMU"));
    }
    Ok(saved)
}

/// `fmi2GetFMUstate`: a null `*FMUstate` gets a new state, a non-null one is overwritten.
///
/// # Safety
/// `fmu_state` is null or valid for read and write; `*fmu_state` is null or a live state.
pub unsafe fn get_fmu_state<M: Fmi2Model>(
    c: Fmi2Component,
    fmu_state: *mut Fmi2FmuState,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::GetFmuState, String::new, |inst| {
            let slot = out(fmu_state, "FMUstate")?;
            let layer = snapshot(inst);
            if slot.is_null() {
                let saved = SavedState {
                    tag: state_tag(M::INFO.model_identifier),
                    model: inst.model.clone(),
                    layer,
                    serialized: None,
                };
                *slot = Box::into_raw(Box::new(saved)) as Fmi2FmuState;
                inst.live_states.push(*slot as usize);
            } else {
                let saved = saved_state::<M>(inst, *slot)?;
                saved.model.clone_from(&inst.model);
                saved.layer = layer;
                saved.serialized = None;
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// `fmu_state` is null or a live state.
pub unsafe fn set_fmu_state<M: Fmi2Model>(c: Fmi2Component, fmu_state: Fmi2FmuState) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::SetFmuState, String::new, |inst| {
            let saved = saved_state::<M>(inst, fmu_state)?;
            let (model, layer) = (saved.model.clone(), saved.layer.clone());
            restore(inst, model, &layer)?;
            inst.log_event(&format!("FMU state restored at t = {:?}", inst.time));
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to null; a null `*FMUstate` is a no-op.
///
/// # Safety
/// `fmu_state` is null or valid for read and write; `*fmu_state` is null or a live state.
pub unsafe fn free_fmu_state<M: Fmi2Model>(
    c: Fmi2Component,
    fmu_state: *mut Fmi2FmuState,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::FreeFmuState, String::new, |inst| {
            // "If a null pointer is provided, the call is ignored" (section 2.1.8).
            if fmu_state.is_null() {
                return Ok(Fmi2Status::Ok);
            }
            let slot = out(fmu_state, "FMUstate")?;
            if slot.is_null() {
                return Ok(Fmi2Status::Ok);
            }
            saved_state::<M>(inst, *slot)?;
            inst.live_states.retain(|&a| a != *slot as usize);
            // SAFETY: `saved_state` confirmed the pointer is a live SavedState<M> of this
            // instance from Box::into_raw; ownership goes back to a Box and the slot is cleared.
            let mut saved = Box::from_raw(*slot as *mut SavedState<M>);
            saved.tag = 0;
            drop(saved);
            *slot = std::ptr::null_mut();
            Ok(Fmi2Status::Ok)
        })
    }
}

fn serialized<'a, M: Fmi2Model>(
    inst: &Instance<M>,
    saved: &'a mut SavedState<M>,
) -> CallResult<&'a [u8]> {
    if saved.serialized.is_none() {
        let bytes =
            fmu_state::serialize(&saved.model, &saved.layer, inst.guid).map_err(Failure::error)?;
        saved.serialized = Some(bytes);
    }
    Ok(saved.serialized.as_deref().unwrap_or(&[]))
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `fmu_state` is null or a live state; `size` is null or writable.
pub unsafe fn serialized_fmu_state_size<M: Fmi2Model>(
    c: Fmi2Component,
    fmu_state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::SerializedFmuStateSize, String::new, |inst| {
            let size = out(size, "size")?;
            let saved = saved_state::<M>(inst, fmu_state)?;
            *size = serialized(inst, saved)?.len();
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2SerializeFMUstate`: `size` must be at least `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `fmu_state` is null or a live state; `bytes` is null or holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Fmi2Model>(
    c: Fmi2Component,
    fmu_state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::SerializeFmuState,
            || format!("size={size}"),
            |inst| {
                let saved = saved_state::<M>(inst, fmu_state)?;
                let data = serialized(inst, saved)?;
                if size < data.len() {
                    return Err(Failure::error(format!(
                        "buffer of {size} bytes is too small for the serialized state of {} bytes",
                        data.len()
                    )));
                }
                if bytes.is_null() {
                    return Err(Failure::error("argument serializedState is NULL"));
                }
                let buffer = slice_mut(bytes as *mut u8, data.len(), "serializedState")?;
                buffer.copy_from_slice(data);
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// `fmi2DeSerializeFMUstate`: checks the buffer completely (see [`crate::fmu_state`]).
///
/// # Safety
/// `bytes` is null or holds `size` readable bytes; `fmu_state` is null or valid for read and
/// write, `*fmu_state` null or a live state.
pub unsafe fn deserialize_fmu_state<M: Fmi2Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    fmu_state: *mut Fmi2FmuState,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::DeSerializeFmuState,
            || format!("size={size}"),
            |inst| {
                let slot = out(fmu_state, "FMUstate")?;
                if bytes.is_null() {
                    return Err(Failure::error("argument serializedState is NULL"));
                }
                let data = slice(bytes as *const u8, size, "serializedState")?;
                let (model, layer) =
                    fmu_state::deserialize::<M>(data, inst.guid).map_err(Failure::error)?;
                if layer.model_exchange != (inst.interface == Interface::ModelExchange) {
                    return Err(Failure::error(
                        "the serialized state belongs to the other interface (Model Exchange vs Co-Simulation)",
                    ));
                }
                if slot.is_null() {
                    let saved = SavedState {
                        tag: state_tag(M::INFO.model_identifier),
                        model,
                        layer,
                        serialized: Some(data.to_vec()),
                    };
                    *slot = Box::into_raw(Box::new(saved)) as Fmi2FmuState;
                    inst.live_states.push(*slot as usize);
                } else {
                    let saved = saved_state::<M>(inst, *slot)?;
                    saved.model = model;
                    saved.layer = layer;
                    saved.serialized = Some(data.to_vec());
                }
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn get_directional_derivative<M: Fmi2Model>(
    c: Fmi2Component,
    _v_unknown_ref: *const Fmi2ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const Fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const Fmi2Real,
    _dv_unknown: *mut Fmi2Real,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::GetDirectionalDerivative, String::new, |_| {
            Err(Failure::error(
                "directional derivatives are not provided (providesDirectionalDerivative=\"false\")",
            ))
        })
    }
}

// ----------------------------------------------------------------------------------------------
// Model Exchange
// ----------------------------------------------------------------------------------------------

/// `fmi2EnterEventMode`.
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn enter_event_mode<M: Fmi2Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::EnterEventMode, String::new, |inst| {
            inst.state = State::EventMode;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2NewDiscreteStates`: these models have no discrete states or events.
///
/// # Safety
/// `event_info` is null or writable.
pub unsafe fn new_discrete_states<M: Fmi2Model>(
    c: Fmi2Component,
    event_info: *mut Fmi2EventInfo,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::NewDiscreteStates, String::new, |_| {
            let info = out(event_info, "fmi2EventInfo")?;
            *info = Fmi2EventInfo::default();
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2EnterContinuousTimeMode`.
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn enter_continuous_time_mode<M: Fmi2Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::EnterContinuousTimeMode, String::new, |inst| {
            inst.state = State::ContinuousTimeMode;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2CompletedIntegratorStep`: never asks for an event or termination.
///
/// # Safety
/// The two output pointers are null or writable.
pub unsafe fn completed_integrator_step<M: Fmi2Model>(
    c: Fmi2Component,
    _no_set_prior: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate_simulation: *mut Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::CompletedIntegratorStep, String::new, |_| {
            *out(enter_event_mode, "enterEventMode")? = FMI2_FALSE;
            *out(terminate_simulation, "terminateSimulation")? = FMI2_FALSE;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2SetTime`.
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn set_time<M: Fmi2Model>(c: Fmi2Component, time: Fmi2Real) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::SetTime,
            || format!("time={time:?}"),
            |inst| {
                if !time.is_finite() {
                    return Err(Failure::error(format!("time {time:?} is not finite")));
                }
                inst.time = time;
                inst.model.set_time(time);
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// An `fmi2Discard`: the standard's answer for a status the slave cannot give (section 4.2.3).
fn discard(message: String) -> Failure {
    Failure {
        status: Fmi2Status::Discard,
        message,
    }
}

fn check_count<M: Fmi2Model>(inst: &Instance<M>, n: usize, what: &str) -> CallResult {
    if n != inst.n_states() {
        return Err(Failure::error(format!(
            "{what} is {n}, this model has {} continuous states",
            inst.n_states()
        )));
    }
    Ok(())
}

fn check_finite(values: &[f64], what: &str) -> CallResult {
    if let Some((i, x)) = values.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(Failure::error(format!("{what}[{i}] = {x} is not finite")));
    }
    Ok(())
}

/// `fmi2SetContinuousStates`.
///
/// # Safety
/// `x` is null or holds `nx` elements.
pub unsafe fn set_continuous_states<M: Fmi2Model>(
    c: Fmi2Component,
    x: *const Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::SetContinuousStates,
            || format!("nx={nx}"),
            |inst| {
                check_count(inst, nx, "nx")?;
                let x = slice(x, nx, "x")?;
                check_finite(x, "x")?;
                inst.model.set_continuous_states(x)?;
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// `fmi2GetContinuousStates`.
///
/// # Safety
/// `x` is null or holds `nx` writable elements.
pub unsafe fn get_continuous_states<M: Fmi2Model>(
    c: Fmi2Component,
    x: *mut Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::GetContinuousStates,
            || format!("nx={nx}"),
            |inst| {
                check_count(inst, nx, "nx")?;
                let x = slice_mut(x, nx, "x")?;
                inst.model.continuous_states(x)?;
                check_finite(x, "x")?;
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// `fmi2GetDerivatives`.
///
/// # Safety
/// `dx` is null or holds `nx` writable elements.
pub unsafe fn get_derivatives<M: Fmi2Model>(
    c: Fmi2Component,
    dx: *mut Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::GetDerivatives,
            || format!("nx={nx}"),
            |inst| {
                check_count(inst, nx, "nx")?;
                let dx = slice_mut(dx, nx, "derivatives")?;
                inst.model.derivatives(dx)?;
                check_finite(dx, "derivatives")?;
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// `fmi2GetEventIndicators`: these models have none, so `ni` must be 0.
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn get_event_indicators<M: Fmi2Model>(
    c: Fmi2Component,
    _indicators: *mut Fmi2Real,
    ni: usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::GetEventIndicators,
            || format!("ni={ni}"),
            |_| {
                if ni != 0 {
                    return Err(Failure::error(format!(
                        "ni is {ni}, this model has 0 event indicators"
                    )));
                }
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// `fmi2GetNominalsOfContinuousStates`.
///
/// # Safety
/// `x_nominal` is null or holds `nx` writable elements.
pub unsafe fn get_nominals_of_continuous_states<M: Fmi2Model>(
    c: Fmi2Component,
    x_nominal: *mut Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::GetNominalsOfContinuousStates,
            || format!("nx={nx}"),
            |inst| {
                check_count(inst, nx, "nx")?;
                let x = slice_mut(x_nominal, nx, "x_nominal")?;
                inst.model.nominals(x);
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

// ----------------------------------------------------------------------------------------------
// Co-Simulation
// ----------------------------------------------------------------------------------------------

/// `fmi2SetRealInputDerivatives`: not supported (`canInterpolateInputs="false"`).
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn set_real_input_derivatives<M: Fmi2Model>(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    nvr: usize,
    _order: *const Fmi2Integer,
    _value: *const Fmi2Real,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::SetRealInputDerivatives,
            || format!("nvr={nvr}"),
            |_| {
                Err(Failure::error(
                    "input derivatives are not supported (canInterpolateInputs=\"false\")",
                ))
            },
        )
    }
}

/// `fmi2GetRealOutputDerivatives`: not supported (`maxOutputDerivativeOrder="0"`).
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn get_real_output_derivatives<M: Fmi2Model>(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    nvr: usize,
    _order: *const Fmi2Integer,
    _value: *mut Fmi2Real,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::GetRealOutputDerivatives,
            || format!("nvr={nvr}"),
            |_| {
                Err(Failure::error(
                    "output derivatives are not supported (maxOutputDerivativeOrder=\"0\")",
                ))
            },
        )
    }
}

/// `fmi2DoStep`: synchronous. Checks that `currentCommunicationPoint` is the instance's time
/// (relative tolerance 1e-9), that the step is positive and finite and does not pass the stop
/// time. A model `Discard` moves the instance to `stepFailed` (it asks to terminate).
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn do_step<M: Fmi2Model>(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_prior: Fmi2Boolean,
) -> Fmi2Status {
    let t = current_communication_point;
    let h = communication_step_size;
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::DoStep,
            || format!("t={t:?}, h={h:?}"),
            |inst| {
                if !t.is_finite() {
                    return Err(Failure::error(format!(
                        "currentCommunicationPoint {t:?} is not finite"
                    )));
                }
                if !(h.is_finite() && h > 0.0) {
                    return Err(Failure::error(format!(
                        "communicationStepSize {h:?} must be finite and positive"
                    )));
                }
                let tol = TIME_TOLERANCE * inst.time.abs().max(1.0);
                if (t - inst.time).abs() > tol {
                    return Err(Failure::error(format!(
                        "currentCommunicationPoint {t:?} is not the current time {:?} of the instance",
                        inst.time
                    )));
                }
                if let Some(stop) = inst.stop_time
                    && t + h > stop + TIME_TOLERANCE * stop.abs().max(1.0)
                {
                    return Err(Failure::error(format!(
                        "step to {:?} passes the stop time {stop:?} of fmi2SetupExperiment",
                        t + h
                    )));
                }
                match inst.model.do_step(t, h) {
                    Ok(()) => {
                        inst.time = t + h;
                        Ok(Fmi2Status::Ok)
                    }
                    Err(crate::ModelError::Discard(message)) => {
                        inst.state = State::StepFailed;
                        inst.terminate_requested = true;
                        Err(Failure {
                            status: Fmi2Status::Discard,
                            message: format!("step at t = {t:?} discarded: {message}"),
                        })
                    }
                    Err(e) => Err(Failure::from(e)),
                }
            },
        )
    }
}

/// `fmi2CancelStep`: never allowed, as no step runs asynchronously.
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn cancel_step<M: Fmi2Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { call::<M>(c, Function::CancelStep, String::new, |_| Ok(Fmi2Status::Ok)) }
}

/// `fmi2GetStatus`: `fmi2DoStepStatus` is only defined after a pending step, which never happens.
///
/// # Safety
/// `value` is null or writable.
pub unsafe fn get_status<M: Fmi2Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKindRaw,
    value: *mut Fmi2Status,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::GetStatus,
            || format!("kind={kind}"),
            |_| {
                let _ = out(value, "value")?;
                Err(discard(format!(
                    "status kind {kind} is not available from fmi2GetStatus: no step is ever pending"
                )))
            },
        )
    }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is the time reached by the last good step.
///
/// # Safety
/// `value` is null or writable.
pub unsafe fn get_real_status<M: Fmi2Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKindRaw,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::GetRealStatus,
            || format!("kind={kind}"),
            |inst| {
                let value = out(value, "value")?;
                if kind != FMI2_LAST_SUCCESSFUL_TIME {
                    return Err(discard(format!(
                        "status kind {kind} is not a Real status (only fmi2LastSuccessfulTime)"
                    )));
                }
                *value = inst.time;
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// `fmi2GetIntegerStatus`: no Integer status kinds exist in FMI 2.0.
///
/// # Safety
/// `value` is null or writable.
pub unsafe fn get_integer_status<M: Fmi2Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKindRaw,
    value: *mut Fmi2Integer,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::GetIntegerStatus,
            || format!("kind={kind}"),
            |_| {
                let _ = out(value, "value")?;
                Err(discard(format!(
                    "status kind {kind} is not an Integer status"
                )))
            },
        )
    }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` tells whether the slave wants to stop.
///
/// # Safety
/// `value` is null or writable.
pub unsafe fn get_boolean_status<M: Fmi2Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKindRaw,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::GetBooleanStatus,
            || format!("kind={kind}"),
            |inst| {
                let value = out(value, "value")?;
                if kind != FMI2_TERMINATED {
                    return Err(discard(format!(
                        "status kind {kind} is not a Boolean status (only fmi2Terminated)"
                    )));
                }
                *value = if inst.terminate_requested {
                    FMI2_TRUE
                } else {
                    FMI2_FALSE
                };
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// `fmi2GetStringStatus`: `fmi2PendingStatus` is only defined for a pending step.
///
/// # Safety
/// `value` is null or writable.
pub unsafe fn get_string_status<M: Fmi2Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKindRaw,
    value: *mut Fmi2String,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::GetStringStatus,
            || format!("kind={kind}"),
            |_| {
                let _ = out(value, "value")?;
                Err(discard(format!(
                    "status kind {kind} is not available: no step is ever pending"
                )))
            },
        )
    }
}
