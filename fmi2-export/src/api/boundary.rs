//! The boundary every instance function goes through ([`call`]: instance check, panic
//! containment, state machine, logging) and the checked conversions of C arguments.

use std::ffi::{CStr, c_char};
use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::instance::{CallResult, Failure, Instance, Interface, instance_tag};
use crate::logger::Category;
use crate::model::Fmi2Model;
use crate::state::{Function, State, allowed};
use crate::types::*;

/// Relative tolerance for matching `currentCommunicationPoint` with the instance's time.
pub(super) const TIME_TOLERANCE: f64 = 1e-9;

pub(super) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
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
#[inline]
pub(super) unsafe fn instance_mut<'a, M: Fmi2Model>(
    c: Fmi2Component,
) -> Option<&'a mut Instance<M>> {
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

/// The boundary every instance function goes through (see the module docs). Inlined into each
/// function, so that the checks of that function's state mask and interface fold to constants.
///
/// # Safety
/// As [`instance_mut`].
#[inline(always)]
pub(super) unsafe fn call<M: Fmi2Model>(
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
            log_call(inst, name, args());
        }
        let poisoned = inst.poisoned
            && !matches!(
                function,
                Function::Reset
                    | Function::FreeInstance
                    | Function::SetDebugLogging
                    | Function::SetFmuState
                    | Function::DeSerializeFmuState
                    | Function::FreeFmuState
            );
        let wrong_interface = (function.is_model_exchange_only()
            && inst.interface != Interface::ModelExchange)
            || (function.is_co_simulation_only() && inst.interface != Interface::CoSimulation);
        if poisoned || wrong_interface || !inst.state.is_in(allowed(function)) {
            return Err(refusal(inst, function, name, poisoned));
        }
        body(inst)
    }));
    match outcome {
        Ok(Ok(status)) => status,
        Ok(Err(failure)) => failed(inst, name, failure),
        Err(payload) => panicked(inst, name, payload),
    }
}

/// Logs a call with its arguments (category `logCalls`).
#[cold]
#[inline(never)]
fn log_call<M: Fmi2Model>(inst: &Instance<M>, name: &str, args: String) {
    inst.logger
        .log(Fmi2Status::Ok, Category::Calls, &format!("{name}({args})"));
}

/// Why [`call`] refuses `function` before its body runs: the instance is poisoned, the
/// function is not allowed in the current state, or it belongs to the other interface (in
/// this order of precedence).
#[cold]
#[inline(never)]
fn refusal<M: Fmi2Model>(
    inst: &Instance<M>,
    function: Function,
    name: &str,
    poisoned: bool,
) -> Failure {
    if poisoned {
        return Failure::error(format!(
            "{name}: the instance was poisoned by an internal error; only fmi2Reset, \
             fmi2SetFMUstate and fmi2FreeInstance are possible"
        ));
    }
    if !inst.state.is_in(allowed(function)) {
        return Failure::error(format!(
            "{name} is not allowed in state {} (FMI 2.0 state machine)",
            inst.state.name()
        ));
    }
    if function.is_model_exchange_only() {
        Failure::error(format!(
            "{name} is a Model Exchange function, this instance is Co-Simulation"
        ))
    } else {
        Failure::error(format!(
            "{name} is a Co-Simulation function, this instance is Model Exchange"
        ))
    }
}

/// A call that failed: logs why, and an error puts the instance in the error state. Out of
/// line, so that the success path of [`call`] stays short.
#[cold]
#[inline(never)]
fn failed<M: Fmi2Model>(inst: &mut Instance<M>, name: &str, failure: Failure) -> Fmi2Status {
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

/// A call whose body panicked: the instance is poisoned (only reset and free work) and the
/// panic's message logged.
#[cold]
#[inline(never)]
fn panicked<M: Fmi2Model>(
    inst: &mut Instance<M>,
    name: &str,
    payload: Box<dyn std::any::Any + Send>,
) -> Fmi2Status {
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

/// Reads a C string argument; `None` if null or not UTF-8.
///
/// # Safety
/// `s` is null or a valid NUL-terminated string.
pub(super) unsafe fn c_str<'a>(s: *const c_char) -> Option<&'a str> {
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
#[inline]
pub(super) unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(null_array(what, n));
    }
    // SAFETY: non-null and, per contract, valid for `n` reads.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// A mutable slice from a C array, checked for null when `n > 0`.
///
/// # Safety
/// `ptr` is null or points to `n` writable elements not aliased by any other argument.
#[inline]
pub(super) unsafe fn slice_mut<'a, T>(
    ptr: *mut T,
    n: usize,
    what: &str,
) -> CallResult<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(null_array(what, n));
    }
    // SAFETY: non-null and, per contract, valid for `n` writes.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// The failure of a NULL array argument `what` with a count of `n` (out of line: the checks
/// above stay two instructions).
#[cold]
#[inline(never)]
fn null_array(what: &str, n: usize) -> Failure {
    Failure::error(format!("argument {what} is NULL but its count is {n}"))
}

/// A writable single output argument.
///
/// # Safety
/// `ptr` is null or valid for one write.
pub(super) unsafe fn out<'a, T>(ptr: *mut T, what: &str) -> CallResult<&'a mut T> {
    if ptr.is_null() {
        return Err(Failure::error(format!("argument {what} is NULL")));
    }
    // SAFETY: non-null and valid for writes per contract.
    Ok(unsafe { &mut *ptr })
}

pub(super) fn list<T: std::fmt::Debug>(items: &[T]) -> String {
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
