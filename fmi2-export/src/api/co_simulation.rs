//! The Co-Simulation functions.

use crate::instance::Failure;
use crate::model::Fmi2Model;
use crate::state::{Function, State};
use crate::types::*;

use super::boundary::*;

/// An `fmi2Discard`: the standard's answer for a status the slave cannot give (section 4.2.3).
fn discard(message: String) -> Failure {
    Failure {
        status: Fmi2Status::Discard,
        message,
    }
}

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
                let end = t + h;
                if !end.is_finite() {
                    return Err(Failure::error(format!(
                        "the step's end t + h = {t:?} + {h:?} is not finite"
                    )));
                }
                if end == t {
                    return Err(Failure::error(format!(
                        "communicationStepSize {h:?} is below the resolution of the time {t:?} \
                         (t + h = t): the time would not advance"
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
