//! Mechanical joint end stops (crate README, "Joint end stops").
//!
//! A real Delta robot rests on mechanical stops when its motors give no torque. Each joint has
//! a one-sided stiff spring-damper that acts only outside `[q_min, q_max]`:
//!
//! ```text
//! tau_stop_i = min(0, -k_stop (q_i - q_max) - d_stop qd_i)   if q_i > q_max
//! tau_stop_i = max(0, -k_stop (q_i - q_min) - d_stop qd_i)   if q_i < q_min
//! tau_stop_i = 0                                             otherwise
//! ```
//!
//! The clamp keeps the stop from pulling the arm back into it when the arm leaves the stop.
//! The stop torque is added to the joint torque in the plant's forward dynamics,
//! `qdd = A^-1 (tau + tau_stop - Tcc qd - Tg - friction)` ([`crate::Plant::derivatives`]); it is
//! exactly zero inside the box, so motion inside `[q_min, q_max]^3` is the paper's model
//! unchanged.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::params::{ParamError, UnknownParam};

/// The joint end stops: range `[q_min, q_max]` and the one-sided spring-damper outside it.
///
/// [`EndStops::NAMES`], [`EndStops::get`] and [`EndStops::set`] use the plant FMU's parameter
/// names, serde as well.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EndStops {
    /// `q_min` (rad): lower stop (arm raised above the base plane).
    #[serde(rename = "q_min")]
    pub q_min: f64,
    /// `q_max` (rad): upper stop (arm hanging down).
    #[serde(rename = "q_max")]
    pub q_max: f64,
    /// `k_stop` (N m/rad): stop stiffness.
    #[serde(rename = "k_stop")]
    pub k_stop: f64,
    /// `d_stop` (N m s/rad): stop damping.
    #[serde(rename = "d_stop")]
    pub d_stop: f64,
}

impl Default for EndStops {
    /// [`EndStops::DEFAULT`].
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl EndStops {
    /// The defaults (crate README): `q_min = -45 deg`, `q_max = 85 deg`, `k_stop = 1e4 N m/rad`,
    /// `d_stop = 50 N m s/rad`.
    pub const DEFAULT: Self = Self {
        q_min: -core::f64::consts::FRAC_PI_4,
        q_max: 1.483_529_864_195_180_2,
        k_stop: 1e4,
        d_stop: 50.0,
    };

    /// The parameter names (plant FMU names), in table order.
    pub const NAMES: [&'static str; 4] = ["q_min", "q_max", "k_stop", "d_stop"];

    /// No stops: `k_stop = d_stop = 0` (the paper's model without any stop, which falls out of
    /// its workspace without torque). The range is the default one.
    pub const fn none() -> Self {
        Self {
            k_stop: 0.0,
            d_stop: 0.0,
            ..Self::DEFAULT
        }
    }

    fn slot(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "q_min" => &mut self.q_min,
            "q_max" => &mut self.q_max,
            "k_stop" => &mut self.k_stop,
            "d_stop" => &mut self.d_stop,
            _ => return None,
        })
    }

    /// Value of the parameter `name`.
    pub fn get(&self, name: &str) -> Option<f64> {
        let mut copy = *self;
        copy.slot(name).map(|v| *v)
    }

    /// Sets the parameter `name` (no validation; call [`EndStops::validate`]).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), UnknownParam> {
        match self.slot(name) {
            Some(v) => {
                *v = value;
                Ok(())
            }
            None => Err(UnknownParam(name.to_owned())),
        }
    }

    /// Checks the stops: all four finite, `q_min < q_max`, `k_stop >= 0`, `d_stop >= 0`
    /// (zero stiffness and damping switch the stops off). The first violation is reported, in
    /// table order, naming the parameter.
    pub fn validate(&self) -> Result<(), ParamError> {
        for name in Self::NAMES {
            let value = self.get(name).unwrap_or(f64::NAN);
            if !value.is_finite() {
                return Err(ParamError::NotFinite { name, value });
            }
            if matches!(name, "k_stop" | "d_stop") && value < 0.0 {
                return Err(ParamError::Negative { name, value });
            }
        }
        if !(self.q_min < self.q_max) {
            return Err(ParamError::EmptyStopRange {
                q_min: self.q_min,
                q_max: self.q_max,
            });
        }
        Ok(())
    }

    /// Whether every joint angle lies in `[q_min, q_max]` (where the stop torque is zero).
    pub fn contains(&self, q: &[f64; 3]) -> bool {
        q.iter().all(|&v| self.q_min <= v && v <= self.q_max)
    }

    /// Stop torque of one joint at angle `q` (rad) and rate `qd` (rad/s), in N m: the one-sided
    /// spring-damper outside `[q_min, q_max]`, clamped so that it only pushes back; exactly 0
    /// inside.
    #[inline]
    pub fn joint_torque(&self, q: f64, qd: f64) -> f64 {
        if q > self.q_max {
            (-self.k_stop * (q - self.q_max) - self.d_stop * qd).min(0.0)
        } else if q < self.q_min {
            (-self.k_stop * (q - self.q_min) - self.d_stop * qd).max(0.0)
        } else {
            0.0
        }
    }

    /// Stop torques `tau_stop` of the three joints (N m).
    #[inline]
    pub fn torque(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            self.joint_torque(q.x, qd.x),
            self.joint_torque(q.y, qd.y),
            self.joint_torque(q.z, qd.z),
        )
    }
}
