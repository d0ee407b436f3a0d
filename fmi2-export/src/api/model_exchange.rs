//! The Model Exchange functions.

use crate::instance::{CallResult, Failure, Instance};
use crate::model::Fmi2Model;
use crate::state::{Function, State};
use crate::types::*;

use super::boundary::*;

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
