//! The reference model behind the FMI layer.
//!
//! - The outputs are the reference at the instance's time: the start time of
//!   `fmi2SetupExperiment` in Initialization Mode and after it, `t + h` after
//!   `fmi2DoStep(t, h)`. Each is computed once per time and geometry, exactly as the master's
//!   built-in reference computes it ([`PaperTrajectory::joint_reference`] with the
//!   [`Kinematics`] of the geometry), so the two agree bit for bit.
//! - Leaving initialization checks the geometry (finite, positive) and that it reaches the
//!   path's start point; every reason names the parameter or the point, else `fmi2Error`.
//! - Computed samples are kept by time for the current geometry (at most [`MEMO_CAPACITY`]),
//!   also across `fmi2Reset`: a tuning runs the same trajectory thousands of times on one
//!   instance, and the reference is a pure function of the geometry and the time.
//! - A later path point the geometry cannot reach (or reaches only at a singularity) is an
//!   `fmi2Error` of `fmi2DoStep` naming the time and the point; the outputs keep the last
//!   reachable sample, never NaN.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use delta::{Kinematics, PaperTrajectory, RobotParams};
use fmi2_export::{Fmi2Model, ModelError, ModelInfo, ModelResult, VarSpec};
use serde::{Deserialize, Serialize};

use crate::vars::Vr;

/// The outputs at one time, in value-reference order: `q_ref_1..3`, `qd_ref_1..3`,
/// `x_ref, y_ref, z_ref`.
pub type Sample = [f64; 9];

/// Most samples the memo keeps (4,001 for the paper's 4 s at 1 ms); past it, samples are
/// computed without being kept.
pub const MEMO_CAPACITY: usize = 1 << 16;

/// Hashes the bits of a time by one multiplication and a shift: the memo's keys are times of one
/// run, not input an adversary chooses, and the default hasher (SipHash) cost more than the
/// rest of a step's lookup.
#[derive(Clone, Copy, Debug, Default)]
struct TimeHasher(u64);

impl Hasher for TimeHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(self.0.rotate_left(8) ^ u64::from(b));
        }
    }
    fn write_u64(&mut self, x: u64) {
        let h = x.wrapping_mul(0x9e37_79b9_7f4a_7c15);
        self.0 = h ^ (h >> 32);
    }
}

/// Samples already computed for one geometry, in the order they were first asked for, with an
/// index by the bits of their time. A run asks for the times of the last run in the same order,
/// so the lookup first tries the sample after the last one found: one comparison per step.
/// Not part of the model's state: two models that differ only in their memos are equal.
#[derive(Clone, Debug, Default)]
struct Memo {
    geometry: [u64; 4],
    /// The bits of each sample's time.
    times: Vec<u64>,
    samples: Vec<Sample>,
    /// Position in `times` by time bits.
    index: HashMap<u64, usize, BuildHasherDefault<TimeHasher>>,
    /// Where the next lookup looks first: after the last sample found or kept.
    next: usize,
}

impl PartialEq for Memo {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Memo {
    /// The reference at `t` for `params`, from the memo or computed (and kept).
    fn reference(&mut self, params: &RobotParams, t: f64) -> Result<Sample, String> {
        let g = &params.geometry;
        let geometry = [g.r_base, g.r_platform, g.l_arm, g.l_rod].map(f64::to_bits);
        if geometry != self.geometry {
            *self = Memo {
                geometry,
                ..Memo::default()
            };
        }
        let bits = t.to_bits();
        let at = match self.times.get(self.next) {
            Some(&b) if b == bits => Some(self.next),
            _ => self.index.get(&bits).copied(),
        };
        if let Some(i) = at {
            self.next = i + 1;
            return Ok(self.samples[i]);
        }
        let s = reference(params, t)?;
        if self.samples.len() < MEMO_CAPACITY {
            self.index.insert(bits, self.samples.len());
            self.times.push(bits);
            self.samples.push(s);
            self.next = self.samples.len();
        }
        Ok(s)
    }
}

/// The reference FMU's model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DeltaTrajectory {
    /// The geometry (`R_base`, `r_platform`, `l_arm`, `l_rod`) the reference is inverted for;
    /// the other robot parameters stay at their defaults and are not used.
    pub(crate) params: RobotParams,
    /// The time of the outputs (s).
    time: f64,
    /// The reference at `time` for `params`, once computed.
    sample: Option<Sample>,
    #[serde(skip)]
    memo: Memo,
}

fn err(e: impl std::fmt::Display) -> ModelError {
    ModelError::error(e.to_string())
}

/// The reference at `t` for the geometry of `params`: the master's computation, plus the
/// desired platform position.
pub fn reference(params: &RobotParams, t: f64) -> Result<Sample, String> {
    let trajectory = PaperTrajectory::default();
    let g = &params.geometry;
    let [x, q, qd] = trajectory
        .loop_reference(&Kinematics::new(g), t)
        .map_err(|e| {
            let x = trajectory.position(t);
            format!(
                "no joint reference at t = {t} s: the path point X = ({:?}, {:?}, {:?}) m cannot \
                 be reached with R_base = {:?}, r_platform = {:?}, l_arm = {:?}, l_rod = {:?} m ({e})",
                x.x, x.y, x.z, g.r_base, g.r_platform, g.l_arm, g.l_rod
            )
        })?;
    let s = [q.x, q.y, q.z, qd.x, qd.y, qd.z, x.x, x.y, x.z];
    if s.iter().all(|v| v.is_finite()) {
        Ok(s)
    } else {
        Err(format!("the reference at t = {t} s is not finite: {s:?}"))
    }
}

impl DeltaTrajectory {
    /// The geometry the reference is inverted for.
    pub fn params(&self) -> &RobotParams {
        &self.params
    }

    /// The time of the outputs (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    #[inline]
    pub(crate) fn sample(&mut self) -> ModelResult<&Sample> {
        match self.sample {
            Some(ref s) => Ok(s),
            None => {
                let s = self.memo.reference(&self.params, self.time).map_err(err)?;
                Ok(self.sample.insert(s))
            }
        }
    }

    /// Finite, positive lengths ([`RobotParams::validate`]); whether the geometry reaches the
    /// path is checked point by point, the start by [`DeltaTrajectory::exit_initialization`].
    fn check_geometry(&self) -> ModelResult {
        self.params.validate().map_err(err)
    }
}

impl Fmi2Model for DeltaTrajectory {
    const INFO: ModelInfo = ModelInfo {
        model_name: "delta_trajectory",
        model_identifier: "delta_trajectory",
        description: "Reference of the Delta robot: the desired platform path (Lu & Liu 2016, \
                      Eq. 16) and its joint reference, q_ref by closed-form inverse kinematics \
                      (elbow out) and qd_ref = J^-1 Xdot, exact at every communication point",
        author: "it2flc-delta project",
        version: env!("CARGO_PKG_VERSION"),
        co_simulation: true,
        model_exchange: false,
        number_of_continuous_states: 0,
        can_handle_variable_communication_step_size: true,
        default_experiment: (0.0, 4.0, 0.001),
    };
    const VARIABLES: &'static [VarSpec] = Vr::VARIABLES;

    fn instantiate() -> Self {
        DeltaTrajectory {
            params: RobotParams::default(),
            time: 0.0,
            sample: None,
            memo: Memo::default(),
        }
    }

    fn reset(&mut self) {
        let memo = std::mem::take(&mut self.memo);
        *self = Self::instantiate();
        self.memo = memo;
    }

    fmi2_export::variable_hooks!(Vr: get_real);

    #[inline]
    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult {
        // Geometry is checked as a whole when initialization ends: single values may pass
        // through combinations that make no robot on the way.
        self.sample = None;
        Vr::set_vr(self, vr, value)
    }

    fn enter_initialization(&mut self, start_time: f64) -> ModelResult {
        self.time = start_time;
        self.sample = None;
        Ok(())
    }

    fn exit_initialization(&mut self) -> ModelResult {
        self.check_geometry()?;
        self.sample().map(|_| ()).map_err(|e| {
            err(format!(
                "the geometry (R_base, r_platform, l_arm, l_rod) cannot follow the path from \
                 its start: {e}"
            ))
        })
    }

    fn do_step(&mut self, t: f64, h: f64) -> ModelResult {
        let next = t + h;
        let s = self
            .memo
            .reference(&self.params, next)
            .map_err(|e| err(format!("step from t = {t:?} s: {e}")))?;
        self.time = next;
        self.sample = Some(s);
        Ok(())
    }

    fn check_restored(&self) -> ModelResult {
        self.check_geometry()?;
        if !self.time.is_finite() {
            return Err(err(format!("time {} is not finite", self.time)));
        }
        if let Some(s) = self.sample {
            let want = reference(&self.params, self.time).map_err(err)?;
            if s.map(f64::to_bits) != want.map(f64::to_bits) {
                return Err(err(format!(
                    "the saved outputs are not the reference at t = {:?} s",
                    self.time
                )));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The memo gives the computed reference bit for bit whatever the order of the times: in
    /// order (the next-sample path), again from the start (a reset), out of order (an FMU state
    /// restored to an earlier time, or a time not on the grid), and after the geometry changed.
    #[test]
    fn memo_matches_the_reference_in_any_order() {
        let mut params = RobotParams::default();
        let mut memo = Memo::default();
        let times: Vec<f64> = (0..50).map(|k| k as f64 * 1e-3).collect();
        let check = |memo: &mut Memo, params: &RobotParams, t: f64| {
            let got = memo.reference(params, t).unwrap().map(f64::to_bits);
            let want = reference(params, t).unwrap().map(f64::to_bits);
            assert_eq!(got, want, "t = {t}");
        };
        for &t in &times {
            check(&mut memo, &params, t);
        }
        assert_eq!(memo.samples.len(), 50);
        for &t in &times {
            check(&mut memo, &params, t);
        }
        for &t in [7e-3, 3e-3, 0.0375, 49e-3, 0.0].iter() {
            check(&mut memo, &params, t);
        }
        assert_eq!(memo.samples.len(), 51, "only the new time 0.0375 is added");
        params.geometry.l_rod = 0.76;
        for &t in times.iter().rev() {
            check(&mut memo, &params, t);
        }
        assert_eq!(memo.samples.len(), 50, "a new geometry starts a new memo");
    }
}
