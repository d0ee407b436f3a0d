//! The events model (docs/model-exchange.md 5).
//!
//! - Ball: states `x = [h, v]`, `der(h) = v`, `der(v) = -g`, from rest at `h0`. Event indicator
//!   `z = h`: when the importer finds `h <= 0` with `v < 0`, Event Mode sets `v = -e v` and
//!   `h = 0` plus the smallest positive double (so that `z > 0` again and the bounce is not found
//!   twice) and says `valuesOfContinuousStatesChanged`. A bounce that leaves the ball slower
//!   than `v_min` makes it rest (`h = v = 0`, `der(v) = 0`, `z = 1`: no more events), so the
//!   run has no Zeno point. The bounce times are analytic ([`analytic_bounces`]).
//! - Stair: a time event at every `start + k stair_period` (k = 1, 2, ...), each adding 1.
//! - Apex: a completed integrator step in which `v` turned from positive to not positive asks
//!   for Event Mode (a step event); Event Mode counts it in `apexes`.
//! - `max_bounces > 0`: the bounce of that number asks to terminate the simulation.
//! - Faults for the importer's error tests: `singular_at > 0` adds `1 / (singular_at - t)^2` to
//!   `der(v)`; `endless_events = 1` asks for another event iteration every time.

use fmi2_export::{EventUpdate, Fmi2Model, ModelError, ModelInfo, ModelResult, VarSpec};
use serde::{Deserialize, Serialize};

use crate::vars::Vr;

/// The events FMU's model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Events {
    pub(crate) h0: f64,
    pub(crate) e: f64,
    pub(crate) g: f64,
    pub(crate) v_min: f64,
    pub(crate) stair_period: f64,
    pub(crate) max_bounces: i32,
    pub(crate) singular_at: f64,
    pub(crate) endless_events: i32,
    /// `[h, v]`.
    pub(crate) x: [f64; 2],
    pub(crate) resting: bool,
    pub(crate) bounces: i32,
    pub(crate) bounce_time: f64,
    pub(crate) bounce_speed: f64,
    pub(crate) stair: i64,
    pub(crate) stair_time: f64,
    pub(crate) apexes: i32,
    start_time: f64,
    time: f64,
    /// `v` at the end of the last completed integrator step.
    v_last_step: f64,
    /// A step event was asked for and not yet handled.
    apex_pending: bool,
}

fn err(message: impl Into<String>) -> ModelError {
    ModelError::error(message)
}

impl Events {
    pub(crate) fn acceleration(&self) -> f64 {
        let a = if self.resting { 0.0 } else { -self.g };
        if self.singular_at > 0.0 {
            // Infinite at singular_at itself: the layer refuses to hand that out (fmi2Error).
            a + 1.0 / (self.singular_at - self.time).powi(2)
        } else {
            a
        }
    }

    fn next_stair_time(&self) -> f64 {
        self.start_time + (self.stair + 1) as f64 * self.stair_period
    }
}

/// The analytic bounces of the ball from rest at `h0`: `(time, upward speed after it)` of each
/// bounce until the one that makes it rest (speed 0), from `t0`.
pub fn analytic_bounces(t0: f64, h0: f64, e: f64, g: f64, v_min: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut v = (2.0 * g * h0).sqrt();
    let mut t = t0 + v / g;
    loop {
        let after = e * v;
        if after < v_min {
            out.push((t, 0.0));
            return out;
        }
        out.push((t, after));
        t += 2.0 * after / g;
        v = after;
    }
}

impl Fmi2Model for Events {
    const INFO: ModelInfo = ModelInfo {
        model_name: "events",
        model_identifier: "events",
        description: "Test-only Model Exchange FMU: a bouncing ball (state events), a stair \
                      (time events), apex step events and an optional terminate request",
        author: "it2flc-delta project (test support)",
        version: env!("CARGO_PKG_VERSION"),
        co_simulation: false,
        model_exchange: true,
        number_of_continuous_states: 2,
        can_handle_variable_communication_step_size: true,
        default_experiment: (0.0, 4.0, 0.001),
    };
    const VARIABLES: &'static [VarSpec] = Vr::VARIABLES;
    const NUMBER_OF_EVENT_INDICATORS: usize = 1;
    const NEEDS_COMPLETED_INTEGRATOR_STEP: bool = true;

    fn instantiate() -> Self {
        Events {
            h0: 1.0,
            e: 0.7,
            g: 9.81,
            v_min: 0.1,
            stair_period: 0.5,
            max_bounces: 0,
            singular_at: -1.0,
            endless_events: 0,
            x: [1.0, 0.0],
            resting: false,
            bounces: 0,
            bounce_time: -1.0,
            bounce_speed: 0.0,
            stair: 0,
            stair_time: -1.0,
            apexes: 0,
            start_time: 0.0,
            time: 0.0,
            v_last_step: 0.0,
            apex_pending: false,
        }
    }

    fmi2_export::variable_hooks!(Vr);

    fn enter_initialization(&mut self, start_time: f64) -> ModelResult {
        self.start_time = start_time;
        self.time = start_time;
        Ok(())
    }

    fn exit_initialization(&mut self) -> ModelResult {
        let positive = |name: &str, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(err(format!("{name} = {x}: must be finite and positive")))
            }
        };
        positive("h0", self.h0)?;
        positive("g", self.g)?;
        positive("v_min", self.v_min)?;
        positive("stair_period", self.stair_period)?;
        if !(self.e > 0.0 && self.e < 1.0) {
            return Err(err(format!("e = {}: must be in (0, 1)", self.e)));
        }
        if self.max_bounces < 0 {
            return Err(err(format!(
                "max_bounces = {}: must be >= 0",
                self.max_bounces
            )));
        }
        if !self.singular_at.is_finite() {
            return Err(err(format!(
                "singular_at = {}: must be finite",
                self.singular_at
            )));
        }
        if !matches!(self.endless_events, 0 | 1) {
            return Err(err(format!(
                "endless_events = {}: must be 0 or 1",
                self.endless_events
            )));
        }
        self.x = [self.h0, 0.0];
        self.resting = false;
        self.bounces = 0;
        self.bounce_time = -1.0;
        self.bounce_speed = 0.0;
        self.stair = 0;
        self.stair_time = -1.0;
        self.apexes = 0;
        self.v_last_step = 0.0;
        self.apex_pending = false;
        Ok(())
    }

    fn set_time(&mut self, t: f64) {
        self.time = t;
    }

    fn continuous_states(&mut self, x: &mut [f64]) -> ModelResult {
        x.copy_from_slice(&self.x);
        Ok(())
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> ModelResult {
        self.x.copy_from_slice(x);
        Ok(())
    }

    fn derivatives(&mut self, dx: &mut [f64]) -> ModelResult {
        dx[0] = self.x[1];
        dx[1] = self.acceleration();
        Ok(())
    }

    fn event_indicators(&mut self, z: &mut [f64]) -> ModelResult {
        z[0] = if self.resting { 1.0 } else { self.x[0] };
        Ok(())
    }

    fn new_discrete_states(&mut self, time: f64) -> ModelResult<EventUpdate> {
        let mut update = EventUpdate {
            new_discrete_states_needed: self.endless_events == 1,
            ..EventUpdate::default()
        };
        // Time event: every stair step due at this time (the importer may arrive a little late).
        while time >= self.next_stair_time() {
            self.stair += 1;
            self.stair_time = time;
        }
        if !self.resting && self.x[0] <= 0.0 && self.x[1] < 0.0 {
            self.bounces += 1;
            self.bounce_time = time;
            let after = -self.e * self.x[1];
            if after < self.v_min {
                self.resting = true;
                self.x = [0.0, 0.0];
                self.bounce_speed = 0.0;
            } else {
                self.x = [f64::MIN_POSITIVE, after];
                self.bounce_speed = after;
            }
            update.values_of_continuous_states_changed = true;
            if self.bounces == self.max_bounces {
                update.terminate_simulation = true;
            }
        }
        if self.apex_pending {
            self.apex_pending = false;
            self.apexes += 1;
        }
        self.v_last_step = self.x[1];
        update.next_event_time = Some(self.next_stair_time());
        Ok(update)
    }

    fn completed_integrator_step(&mut self, _time: f64) -> ModelResult<(bool, bool)> {
        let apex = !self.resting && self.v_last_step > 0.0 && self.x[1] <= 0.0;
        self.v_last_step = self.x[1];
        if apex {
            self.apex_pending = true;
        }
        Ok((apex, false))
    }

    fn check_restored(&self) -> ModelResult {
        if !self.x.iter().all(|x| x.is_finite()) {
            return Err(err("non-finite state"));
        }
        Ok(())
    }
}
