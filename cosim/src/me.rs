//! Model Exchange import (docs/model-exchange.md): an FMU's derivatives integrated by the
//! master between communication points, with FMI 2.0 event handling, behind the same
//! `do_step(t, h)` as a Co-Simulation FMU.
//!
//! One communication step `t -> t + h` (the inputs were set at `t`):
//! 1. the event indicators at `t` with the new inputs: one that changed its domain (`z > 0` or
//!    `z <= 0`) since the last reference is an event at `t`;
//! 2. integrate towards the nearer of `t + h` and the next time event, by `rk4` or `euler`
//!    (fixed steps of at most `h_max`) or diffsol's `tsit45` (error control, dense output,
//!    root finding), stopping at the first state event (an indicator changing its domain,
//!    located to 1e-12 s or diffsol's root tolerance) or step event
//!    (`fmi2CompletedIntegratorStep` asking for Event Mode);
//! 3. at an event: Event Mode, `fmi2NewDiscreteStates` until no new iteration is needed (at
//!    most [`MAX_EVENT_ITERATIONS`]), Continuous-Time Mode, the states read back (the solver
//!    restarts from them) and the indicators as the new reference; `terminateSimulation` ends
//!    the run cleanly;
//! 4. repeat until `t + h` (at most [`MAX_EVENTS_PER_STEP`] events), and leave the FMU at
//!    `t + h` with its states, so that its outputs are read there.

use std::cell::RefCell;

use diffsol::{NalgebraMat, OdeBuilder, OdeSolverMethod, OdeSolverStopReason};
use fmi::EventFlags;
use fmi::fmi2::instance::{InstanceME, ModelExchange};

use crate::error::{Error, Result};
use crate::system::Solver;

/// The most `fmi2NewDiscreteStates` iterations at one event instant.
pub const MAX_EVENT_ITERATIONS: usize = 100;
/// The most events (state, time and step events) in one communication step.
pub const MAX_EVENTS_PER_STEP: usize = 10_000;
/// The most fixed steps (rk4, euler) in one communication step.
pub const MAX_FIXED_STEPS: u64 = 10_000_000;
/// The most adaptive steps in one communication step.
pub const MAX_ADAPTIVE_STEPS: usize = 1_000_000;
/// How closely a state event is located by the fixed-step solvers (s).
pub const ROOT_TOLERANCE: f64 = 1e-12;
/// The adaptive solver's smallest step (s): a step that must be smaller fails the run.
pub const MIN_STEP: f64 = 1e-14;

/// How an FMU is integrated: the solver and its settings, resolved from the system's keys.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// The method.
    pub solver: Solver,
    /// Relative tolerance (adaptive).
    pub rtol: f64,
    /// Absolute tolerance (adaptive).
    pub atol: f64,
    /// Largest step: the fixed step's bound; for the adaptive solver a bound of its steps.
    pub h_max: Option<f64>,
}

/// What a stretch of integration ended with.
enum Stop {
    /// The target time, no event.
    Reached,
    /// A state or step event at this time (the states are there).
    Event(f64),
    /// `fmi2CompletedIntegratorStep` asked to terminate.
    Terminate,
}

/// The FMU side: FMI calls with checked results, errors naming the FMU, the call and the time.
pub(crate) struct MeFmu {
    pub(crate) instance: InstanceME,
    pub(crate) fmu: String,
    pub(crate) instance_name: String,
    nx: usize,
    nz: usize,
    needs_completed_step: bool,
}

impl MeFmu {
    fn call_error(&self, call: &'static str, e: fmi::fmi2::Fmi2Error, time: f64) -> Error {
        crate::error::call_error(&self.fmu, &self.instance_name, call, &e, time)
    }

    fn solver_error(&self, call: &'static str, time: f64, message: String) -> Error {
        Error::Solver {
            fmu: self.fmu.clone(),
            call,
            time,
            message,
        }
    }

    /// Sets the time and the states.
    fn set_point(&mut self, t: f64, x: &[f64]) -> Result<()> {
        self.instance
            .set_time(t)
            .map_err(|e| self.call_error("fmi2SetTime", e, t))?;
        if self.nx > 0 {
            self.instance
                .set_continuous_states(x)
                .map_err(|e| self.call_error("fmi2SetContinuousStates", e, t))?;
        }
        Ok(())
    }

    /// The derivatives at `(t, x)`; one that is not finite is an error naming it.
    fn derivatives(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<()> {
        self.set_point(t, x)?;
        if self.nx == 0 {
            return Ok(());
        }
        self.instance
            .get_derivatives(dx)
            .map_err(|e| self.call_error("fmi2GetDerivatives", e, t))?;
        if let Some((i, v)) = dx.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(self.solver_error(
                "fmi2GetDerivatives",
                t,
                format!("derivative {i} of the continuous states is {v}, not a finite number"),
            ));
        }
        Ok(())
    }

    /// The event indicators at the FMU's current time and states.
    fn indicators(&mut self, t: f64, z: &mut [f64]) -> Result<()> {
        if self.nz == 0 {
            return Ok(());
        }
        match self.instance.get_event_indicators(z) {
            Ok(true) => {}
            Ok(false) => {
                return Err(self.call_error(
                    "fmi2GetEventIndicators",
                    fmi::fmi2::Fmi2Error::Discard,
                    t,
                ));
            }
            Err(e) => return Err(self.call_error("fmi2GetEventIndicators", e, t)),
        }
        if let Some((i, v)) = z.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(self.solver_error(
                "fmi2GetEventIndicators",
                t,
                format!("event indicator {i} is {v}, not a finite number"),
            ));
        }
        Ok(())
    }

    fn states(&mut self, t: f64, x: &mut [f64]) -> Result<()> {
        if self.nx == 0 {
            return Ok(());
        }
        self.instance
            .get_continuous_states(x)
            .map_err(|e| self.call_error("fmi2GetContinuousStates", e, t))?;
        if let Some((i, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(self.solver_error(
                "fmi2GetContinuousStates",
                t,
                format!("continuous state {i} is {v}, not a finite number"),
            ));
        }
        Ok(())
    }

    /// `fmi2CompletedIntegratorStep` at the FMU's current point: (enter Event Mode, terminate).
    fn completed_step(&mut self, t: f64) -> Result<(bool, bool)> {
        if !self.needs_completed_step {
            return Ok((false, false));
        }
        let (mut enter, mut terminate) = (false, false);
        self.instance
            .completed_integrator_step(true, &mut enter, &mut terminate)
            .map_err(|e| self.call_error("fmi2CompletedIntegratorStep", e, t))?;
        Ok((enter, terminate))
    }
}

/// Whether any indicator is in another domain (`z > 0` against `z <= 0`) than its reference.
fn crossed(reference: &[f64], z: &[f64]) -> bool {
    reference
        .iter()
        .zip(z)
        .any(|(a, b)| (*a > 0.0) != (*b > 0.0))
}

/// A Model Exchange instance and its integrator.
pub struct MeSlave {
    pub(crate) fmu: MeFmu,
    settings: Settings,
    /// The states at the FMU's last accepted point.
    x: Vec<f64>,
    /// The event indicators' reference values (after the last event or accepted step).
    z: Vec<f64>,
    /// Scratch.
    z_new: Vec<f64>,
    x_prev: Vec<f64>,
    k: [Vec<f64>; 4],
    stage: Vec<f64>,
    next_time_event: Option<f64>,
    /// The adaptive solver's last step (its first step after a restart).
    last_h: f64,
    /// Events handled since initialization (state, time and step events).
    pub events: u64,
}

impl MeSlave {
    pub(crate) fn new(
        instance: InstanceME,
        fmu: String,
        instance_name: String,
        (nx, nz, needs_completed_step): (usize, usize, bool),
        settings: Settings,
    ) -> Self {
        MeSlave {
            fmu: MeFmu {
                instance,
                fmu,
                instance_name,
                nx,
                nz,
                needs_completed_step,
            },
            settings,
            x: vec![0.0; nx],
            z: vec![0.0; nz],
            z_new: vec![0.0; nz],
            x_prev: vec![0.0; nx],
            k: std::array::from_fn(|_| vec![0.0; nx]),
            stage: vec![0.0; nx],
            next_time_event: None,
            last_h: 0.0,
            events: 0,
        }
    }

    /// Back to the instantiated state (after `fmi2Reset`).
    pub(crate) fn clear(&mut self) {
        self.next_time_event = None;
        self.last_h = 0.0;
        self.events = 0;
    }

    /// The event iteration at `t` in Event Mode, then Continuous-Time Mode with the states and
    /// indicators read back: `Ok(true)` when the FMU asks to terminate.
    fn event_iteration(&mut self, t: f64) -> Result<bool> {
        let mut flags = EventFlags::default();
        let mut iterations = 0;
        loop {
            if iterations == MAX_EVENT_ITERATIONS {
                return Err(self.fmu.solver_error(
                    "fmi2NewDiscreteStates",
                    t,
                    format!(
                        "the event iteration did not settle: newDiscreteStatesNeeded after \
                         {MAX_EVENT_ITERATIONS} iterations"
                    ),
                ));
            }
            iterations += 1;
            flags.reset();
            self.fmu
                .instance
                .new_discrete_states(&mut flags)
                .map_err(|e| self.fmu.call_error("fmi2NewDiscreteStates", e, t))?;
            if flags.terminate_simulation {
                return Ok(true);
            }
            if !flags.discrete_states_need_update {
                break;
            }
        }
        self.next_time_event = match flags.next_event_time {
            Some(te) if !(te.is_finite() && te >= t) => {
                return Err(self.fmu.solver_error(
                    "fmi2NewDiscreteStates",
                    t,
                    format!("the next time event {te} is not a finite time at or after t"),
                ));
            }
            other => other,
        };
        self.fmu
            .instance
            .enter_continuous_time_mode()
            .map_err(|e| self.fmu.call_error("fmi2EnterContinuousTimeMode", e, t))?;
        self.fmu.states(t, &mut self.x)?;
        self.fmu.indicators(t, &mut self.z)?;
        self.last_h = 0.0;
        Ok(false)
    }

    /// After `fmi2ExitInitializationMode` (the FMU is in Event Mode): the initial event
    /// iteration. `Ok(true)` when the FMU asks to terminate at once.
    pub(crate) fn initialized(&mut self, t0: f64) -> Result<bool> {
        self.event_iteration(t0)
    }

    /// An event at `t` (the FMU's time and states are set there).
    fn event(&mut self, t: f64) -> Result<bool> {
        self.events += 1;
        self.fmu
            .instance
            .enter_event_mode()
            .map_err(|e| self.fmu.call_error("fmi2EnterEventMode", e, t))?;
        self.event_iteration(t)
    }

    /// Integrates from `t` by `h` to the next communication point `t_end` (`t + h` up to
    /// rounding): `Ok(true)` when the FMU asked to terminate.
    pub(crate) fn do_step(&mut self, t: f64, h: f64, t_end: f64) -> Result<bool> {
        // Inputs were set at t: an indicator they moved to another domain is an event at t.
        if self.fmu.nz > 0 {
            let x = std::mem::take(&mut self.x);
            let r = self.fmu.set_point(t, &x);
            self.x = x;
            r?;
            self.fmu.indicators(t, &mut self.z_new)?;
            if crossed(&self.z, &self.z_new) && self.event(t)? {
                return Ok(true);
            }
        }
        let mut tc = t;
        let mut events = 0;
        // The time below which two instants are one (rounding of t + h).
        let eps = 1e-13 * t_end.abs().max(1.0);
        loop {
            let (target, time_event) = match self.next_time_event {
                Some(te) if te <= t_end => (te.max(tc), true),
                _ => (t_end, false),
            };
            let stop = if target - tc <= eps {
                Stop::Reached
            } else {
                // The whole step when nothing cuts it, so that rk4 steps by exactly h / n as a
                // Co-Simulation FMU does.
                let span = if tc == t && target == t_end {
                    h
                } else {
                    target - tc
                };
                match self.settings.solver {
                    Solver::Rk4 | Solver::Euler => self.fixed(tc, span, target)?,
                    Solver::Tsit45 => self.adaptive(tc, target)?,
                }
            };
            let at = match stop {
                Stop::Terminate => return Ok(true),
                Stop::Reached if !time_event => break,
                Stop::Reached => {
                    let x = std::mem::take(&mut self.x);
                    let r = self.fmu.set_point(target, &x);
                    self.x = x;
                    r?;
                    target
                }
                Stop::Event(at) => at,
            };
            events += 1;
            if events > MAX_EVENTS_PER_STEP {
                return Err(self.fmu.solver_error(
                    "fmi2NewDiscreteStates",
                    at,
                    format!(
                        "more than {MAX_EVENTS_PER_STEP} events in the communication step from \
                         t = {t} (an accumulation of events?)"
                    ),
                ));
            }
            if self.event(at)? {
                return Ok(true);
            }
            tc = at;
        }
        // Leave the FMU at t_end with its states: the outputs are read there.
        let x = std::mem::take(&mut self.x);
        let r = self.fmu.set_point(t_end, &x);
        self.x = x;
        r?;
        Ok(false)
    }

    /// One fixed step of `dt` from `(t0, x_prev)` into `x`.
    // Indexed loops: the element-wise arithmetic is written out in the plant's order.
    #[allow(clippy::needless_range_loop)]
    fn fixed_step(&mut self, t0: f64, dt: f64) -> Result<()> {
        let n = self.x.len();
        let [k1, k2, k3, k4] = &mut self.k;
        self.fmu.derivatives(t0, &self.x_prev, k1)?;
        if self.settings.solver == Solver::Euler {
            for i in 0..n {
                self.x[i] = self.x_prev[i] + k1[i] * dt;
            }
            return Ok(());
        }
        // Classical RK4 in the operation order of the plant's Co-Simulation step
        // (docs/model-exchange.md 3), so that both give the same numbers.
        let half = 0.5 * dt;
        let sixth = dt / 6.0;
        let x = &self.x_prev;
        for i in 0..n {
            self.stage[i] = x[i] + k1[i] * half;
        }
        self.fmu.derivatives(t0 + half, &self.stage, k2)?;
        for i in 0..n {
            self.stage[i] = x[i] + k2[i] * half;
        }
        self.fmu.derivatives(t0 + half, &self.stage, k3)?;
        for i in 0..n {
            self.stage[i] = x[i] + k3[i] * dt;
        }
        self.fmu.derivatives(t0 + dt, &self.stage, k4)?;
        for i in 0..n {
            self.x[i] = x[i] + (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * sixth;
        }
        Ok(())
    }

    /// rk4 or euler over `span` from `ta` (ending at `tb`): `ceil(span / h_max)` equal steps,
    /// each checked for state and step events.
    fn fixed(&mut self, ta: f64, span: f64, tb: f64) -> Result<Stop> {
        let h_max = self.settings.h_max.unwrap_or(span);
        let steps = (span / h_max - 1e-12).ceil().max(1.0);
        if steps > MAX_FIXED_STEPS as f64 {
            return Err(self.fmu.solver_error(
                "fmi2GetDerivatives",
                ta,
                format!(
                    "{steps} fixed steps of h_max = {h_max} s in one communication step: more \
                     than the {MAX_FIXED_STEPS} allowed"
                ),
            ));
        }
        let n = steps as u64;
        let dt = span / n as f64;
        for j in 0..n {
            let t0 = ta + j as f64 * dt;
            let t1 = if j + 1 == n { tb } else { t0 + dt };
            self.x_prev.copy_from_slice(&self.x);
            self.fixed_step(t0, dt)?;
            if self.fmu.nz == 0 && !self.fmu.needs_completed_step {
                continue;
            }
            let x = std::mem::take(&mut self.x);
            let r = self.fmu.set_point(t1, &x);
            self.x = x;
            r?;
            if self.fmu.nz > 0 {
                self.fmu.indicators(t1, &mut self.z_new)?;
                if crossed(&self.z, &self.z_new) {
                    let at = self.locate(t0, t1)?;
                    return Ok(Stop::Event(at));
                }
            }
            let (enter, terminate) = self.fmu.completed_step(t1)?;
            if terminate {
                return Ok(Stop::Terminate);
            }
            self.z.copy_from_slice(&self.z_new);
            if enter {
                return Ok(Stop::Event(t1));
            }
        }
        Ok(Stop::Reached)
    }

    /// The first time in `(t0, t1]` at which an indicator is in another domain than its
    /// reference, on the solver's own steps from `(t0, x_prev)`, to [`ROOT_TOLERANCE`]
    /// (bisection); leaves `x` and the FMU there.
    fn locate(&mut self, t0: f64, t1: f64) -> Result<f64> {
        let (mut lo, mut hi) = (t0, t1);
        while hi - lo > ROOT_TOLERANCE {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            self.fixed_step(t0, mid - t0)?;
            let x = std::mem::take(&mut self.x);
            let r = self.fmu.set_point(mid, &x);
            self.x = x;
            r?;
            self.fmu.indicators(mid, &mut self.z_new)?;
            if crossed(&self.z, &self.z_new) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        self.fixed_step(t0, hi - t0)?;
        let x = std::mem::take(&mut self.x);
        let r = self.fmu.set_point(hi, &x);
        self.x = x;
        r?;
        Ok(hi)
    }

    /// diffsol's tsit45 from `ta` to `tb` (no further than `h_max` per stretch), stopping at
    /// the first state or step event; errors of the FMU come first, then diffsol's.
    fn adaptive(&mut self, ta: f64, tb: f64) -> Result<Stop> {
        let Settings {
            rtol, atol, h_max, ..
        } = self.settings;
        let nx = self.fmu.nx;
        let nz = self.fmu.nz;
        let x0 = self.x.clone();
        let failure: RefCell<Option<Error>> = RefCell::new(None);
        let fmu = RefCell::new(&mut self.fmu);
        let fail = |e: Error| {
            let mut slot = failure.borrow_mut();
            if slot.is_none() {
                *slot = Some(e);
            }
        };
        let rhs = |x: &[f64], _p: &[f64], t: f64, y: &mut [f64]| {
            if failure.borrow().is_some() {
                y.fill(f64::NAN);
                return;
            }
            if let Err(e) = fmu.borrow_mut().derivatives(t, x, y) {
                fail(e);
                y.fill(f64::NAN);
            }
        };
        let init = |_p: &[f64], _t: f64, y: &mut [f64]| y.copy_from_slice(&x0);
        let root = |x: &[f64], _p: &[f64], t: f64, y: &mut [f64]| {
            if failure.borrow().is_some() {
                y.fill(f64::NAN);
                return;
            }
            if nz == 0 {
                y.fill(1.0);
                return;
            }
            let r = {
                let mut f = fmu.borrow_mut();
                f.set_point(t, x).and_then(|()| f.indicators(t, y))
            };
            if let Err(e) = r {
                fail(e);
                y.fill(f64::NAN);
            }
        };
        let builder = OdeBuilder::<NalgebraMat<f64>>::new()
            .t0(ta)
            .rtol(rtol)
            .atol(vec![atol; nx])
            .rhs(rhs)
            .init(init, nx);
        let built = if self.last_h > 0.0 {
            builder.h0(self.last_h).root(root, nz.max(1)).build()
        } else {
            builder.root(root, nz.max(1)).build()
        };
        let solver_failed = |message: String, t: f64, failure: &RefCell<Option<Error>>| {
            failure
                .borrow_mut()
                .take()
                .unwrap_or_else(|| Error::Solver {
                    fmu: fmu.borrow().fmu.clone(),
                    call: "fmi2GetDerivatives",
                    time: t,
                    message,
                })
        };
        let mut problem =
            built.map_err(|e| solver_failed(format!("tsit45 set-up failed: {e}"), ta, &failure))?;
        problem.ode_options.min_timestep = MIN_STEP;
        problem.ode_options.max_number_timesteps = MAX_ADAPTIVE_STEPS;
        let mut s = problem
            .tsit45()
            .map_err(|e| solver_failed(format!("tsit45 start failed: {e}"), ta, &failure))?;
        let chunk = |from: f64| h_max.map_or(tb, |hm| (from + hm).min(tb));
        let mut stop_at = chunk(ta);
        s.set_stop_time(stop_at)
            .map_err(|e| solver_failed(format!("tsit45 stop time: {e}"), ta, &failure))?;
        let mut steps = 0;
        loop {
            let t_before = s.state().t;
            let r = s.step();
            if let Some(e) = failure.borrow_mut().take() {
                return Err(e);
            }
            steps += 1;
            if steps > MAX_ADAPTIVE_STEPS {
                return Err(solver_failed(
                    format!("more than {MAX_ADAPTIVE_STEPS} steps in one communication step"),
                    t_before,
                    &failure,
                ));
            }
            let reason = r.map_err(|e| {
                solver_failed(
                    format!(
                        "tsit45 failed (the step size fell under the minimum {MIN_STEP} s, or \
                         the error test failed too often): {e}"
                    ),
                    t_before,
                    &failure,
                )
            })?;
            self.last_h = s.state().h.abs();
            if let OdeSolverStopReason::RootFound(tr, _) = reason
                && nz > 0
            {
                let y = s
                    .interpolate(tr)
                    .map_err(|e| solver_failed(format!("tsit45: {e}"), tr, &failure))?;
                self.x.copy_from_slice(y.batch_as_slice(0));
                fmu.borrow_mut().set_point(tr, &self.x)?;
                return Ok(Stop::Event(tr));
            }
            // An accepted step (or a stop time reached): the FMU at its end.
            let t = s.state().t;
            self.x.copy_from_slice(s.state().y.batch_as_slice(0));
            if nz > 0 || fmu.borrow().needs_completed_step {
                let mut f = fmu.borrow_mut();
                f.set_point(t, &self.x)?;
                f.indicators(t, &mut self.z)?;
                let (enter, terminate) = f.completed_step(t)?;
                if terminate {
                    return Ok(Stop::Terminate);
                }
                if enter {
                    return Ok(Stop::Event(t));
                }
            }
            if reason == OdeSolverStopReason::TstopReached {
                if stop_at >= tb {
                    return Ok(Stop::Reached);
                }
                stop_at = chunk(stop_at);
                s.set_stop_time(stop_at).map_err(|e| {
                    solver_failed(format!("tsit45 stop time: {e}"), stop_at, &failure)
                })?;
            }
        }
    }
}
