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

/// `fmi2NewDiscreteStates`: one event iteration of the model at the instance's time
/// ([`Fmi2Model::new_discrete_states`]); a next event time that is not finite or lies before
/// the current time is an error of the model, never passed on.
///
/// # Safety
/// `event_info` is null or writable.
pub unsafe fn new_discrete_states<M: Fmi2Model>(
    c: Fmi2Component,
    event_info: *mut Fmi2EventInfo,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::NewDiscreteStates, String::new, |inst| {
            let info = out(event_info, "fmi2EventInfo")?;
            *info = Fmi2EventInfo::default();
            let time = inst.time;
            let update = inst.model.new_discrete_states(time)?;
            if let Some(next) = update.next_event_time
                && !(next.is_finite() && next >= time)
            {
                return Err(Failure::error(format!(
                    "the model's next event time {next:?} is not a finite time at or after \
                     the current time {time:?}"
                )));
            }
            let b = |x: bool| if x { FMI2_TRUE } else { FMI2_FALSE };
            info.new_discrete_states_needed = b(update.new_discrete_states_needed);
            info.terminate_simulation = b(update.terminate_simulation);
            info.nominals_of_continuous_states_changed =
                b(update.nominals_of_continuous_states_changed);
            info.values_of_continuous_states_changed =
                b(update.values_of_continuous_states_changed);
            info.next_event_time_defined = b(update.next_event_time.is_some());
            info.next_event_time = update.next_event_time.unwrap_or(0.0);
            if update.terminate_simulation {
                inst.log_event(&format!("the model asks to terminate at t = {time:?}"));
            }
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

/// `fmi2CompletedIntegratorStep`: the model says whether it needs Event Mode (a step event)
/// or asks to terminate ([`Fmi2Model::completed_integrator_step`]).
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
        call::<M>(c, Function::CompletedIntegratorStep, String::new, |inst| {
            let enter = out(enter_event_mode, "enterEventMode")?;
            *enter = FMI2_FALSE;
            let terminate = out(terminate_simulation, "terminateSimulation")?;
            *terminate = FMI2_FALSE;
            let (e, t) = inst.model.completed_integrator_step(inst.time)?;
            *enter = if e { FMI2_TRUE } else { FMI2_FALSE };
            *terminate = if t { FMI2_TRUE } else { FMI2_FALSE };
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

/// `fmi2GetEventIndicators`: `ni` must be the model's
/// [`Fmi2Model::NUMBER_OF_EVENT_INDICATORS`] (0 for a model without state events); a value
/// that is not finite is an error, never passed on.
///
/// # Safety
/// `indicators` is null or holds `ni` writable elements.
pub unsafe fn get_event_indicators<M: Fmi2Model>(
    c: Fmi2Component,
    indicators: *mut Fmi2Real,
    ni: usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::GetEventIndicators,
            || format!("ni={ni}"),
            |inst| {
                let n = M::NUMBER_OF_EVENT_INDICATORS;
                if ni != n {
                    return Err(Failure::error(format!(
                        "ni is {ni}, this model has {n} event indicators"
                    )));
                }
                if n == 0 {
                    return Ok(Fmi2Status::Ok);
                }
                let z = slice_mut(indicators, ni, "eventIndicators")?;
                inst.model.event_indicators(z)?;
                check_finite(z, "eventIndicators")?;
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
