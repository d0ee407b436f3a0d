//! The simulation core shared by the plant FMU and direct-call masters (docs/model.md 2.5, 4.1).
//!
//! State `(q, qd)`; over one communication step `h` the joint torque `tau` is held constant and
//! the state is integrated by `n = ceil(h / h_max - 1e-12)` equal classical RK4 sub-steps.
//! The joint end stops ([`EndStops`]) add their torque to `tau` at every stage, so zero torque
//! or any moderate bounded torque (tested up to +-100 N m) keeps the robot inside its
//! workspace: without torque it falls onto the stops at `q_max` and comes to rest there.
//! Every stage is checked: a state that leaves the workspace, reaches a singularity or turns
//! non-finite (for example under a torque far beyond what the stops can hold, or with the stops
//! switched off) makes [`Plant::do_step`] fail with an error naming it, and leaves the state
//! unchanged.

use core::fmt;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::dynamics::{Dynamics, DynamicsError};
use crate::kinematics::{Configuration, Geometry, Kinematics, KinematicsError};
use crate::params::{ParamError, RobotParams};
use crate::stops::EndStops;

/// Default internal step bound `h_max` (s): one RK4 sub-step per 1 ms communication step.
///
/// Measured (README, `tests/plant.rs`): over 1 s of a gravity-compensating torque plus a
/// 1 N m, 1 Hz sinusoid per joint, held over 1 ms steps, the joint angles differ from an RK4
/// reference at 1 us steps by at most 2.4e-9 rad and the rates by 6.6e-8 rad/s (error ~h^4:
/// 1.6e-10 rad at 0.5 ms). One sub-step keeps `do_step` near 1 us.
pub const DEFAULT_H_MAX: f64 = 1e-3;

/// Default initial joint angle `q0_i` (rad): the inverse kinematics of the trajectory start
/// (0, 0, -0.6769) m with the default geometry (docs/model.md 4.1).
pub const DEFAULT_Q0: f64 = 0.312_066_628_811_653_6;

/// The smallest accepted internal step bound `h_max` (s). Below it RK4's truncation error on
/// this model is far under the rounding of the state (README, accuracy table), and a 1 ms
/// communication step already takes 1,000 sub-steps.
pub const H_MAX_FLOOR: f64 = 1e-6;

/// Most RK4 sub-steps one [`Plant::do_step`] may take: 100,000, about 0.1 s of work, so that no
/// call runs unbounded (with the default `h_max` a step of up to 100 s). A longer step is refused
/// with the numbers, before any work.
pub const MAX_SUB_STEPS: u64 = 100_000;

/// The continuous state of the plant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantState {
    /// Joint angles `q_1..3` (rad).
    pub q: [f64; 3],
    /// Joint rates `qd_1..3` (rad/s).
    pub qd: [f64; 3],
}

impl Default for PlantState {
    /// At rest at [`DEFAULT_Q0`] (the default trajectory start).
    fn default() -> Self {
        Self::at_rest([DEFAULT_Q0; 3])
    }
}

impl PlantState {
    /// At rest at `q`.
    pub fn at_rest(q: [f64; 3]) -> Self {
        Self { q, qd: [0.0; 3] }
    }

    /// `[q_1, q_2, q_3, qd_1, qd_2, qd_3]` (the Model Exchange state vector order).
    pub fn to_array(&self) -> [f64; 6] {
        let [a, b, c] = self.q;
        let [d, e, f] = self.qd;
        [a, b, c, d, e, f]
    }

    /// Inverse of [`PlantState::to_array`].
    pub fn from_array(x: [f64; 6]) -> Self {
        Self {
            q: [x[0], x[1], x[2]],
            qd: [x[3], x[4], x[5]],
        }
    }
}

/// Why a plant operation failed. No variant leaves NaN anywhere: on error the state is unchanged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlantError {
    /// The state at `q` (possibly an intermediate RK4 stage) is out of the workspace or singular.
    Kinematics {
        /// Joint angles where it happened (rad).
        q: [f64; 3],
        /// The kinematic reason.
        source: KinematicsError,
    },
    /// The robot does not assemble at the initial state `q` (or only at a singularity): the
    /// geometry and `q` admit no regular configuration.
    NoAssembly {
        /// Initial joint angles (rad).
        q: [f64; 3],
        /// The geometry.
        geometry: Geometry,
        /// The kinematic reason.
        source: KinematicsError,
    },
    /// The inertia matrix is not positive definite at `q`.
    SingularInertia {
        /// Joint angles (rad).
        q: [f64; 3],
    },
    /// A non-finite input or state; `what` names it.
    NonFinite {
        /// `"tau"`, `"qd"`, `"qdd"`, `"q"` ...
        what: &'static str,
    },
    /// The communication step `h` is negative or not finite.
    InvalidStepSize {
        /// Communication step (s).
        h: f64,
    },
    /// The internal step bound `h_max` is not finite or below [`H_MAX_FLOOR`].
    InvalidStepBound {
        /// Internal step bound (s).
        h_max: f64,
    },
    /// The step would need more than [`MAX_SUB_STEPS`] RK4 sub-steps.
    TooManySubSteps {
        /// Communication step (s).
        h: f64,
        /// Internal step bound (s).
        h_max: f64,
        /// Sub-steps it would need.
        n: f64,
    },
    /// Invalid parameters.
    Params(ParamError),
}

impl fmt::Display for PlantError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlantError::Kinematics { q, source } => {
                write!(
                    f,
                    "robot state left the workspace at q = {q:?} rad: {source}"
                )
            }
            PlantError::NoAssembly {
                q,
                geometry,
                source,
            } => write!(
                f,
                "the robot does not assemble at the initial state q = {q:?} rad with R_base = \
                 {:?}, r_platform = {:?}, l_arm = {:?}, l_rod = {:?} m: {source}",
                geometry.r_base, geometry.r_platform, geometry.l_arm, geometry.l_rod
            ),
            PlantError::SingularInertia { q } => write!(
                f,
                "inertia matrix A(q) is not positive definite at q = {q:?} rad"
            ),
            PlantError::NonFinite { what } => write!(f, "{what} is not finite"),
            PlantError::InvalidStepSize { h } => write!(
                f,
                "the communication step h = {h:?} s must be finite and >= 0"
            ),
            PlantError::InvalidStepBound { h_max } => write!(
                f,
                "h_max = {h_max:?} s must be finite and at least {H_MAX_FLOOR:?} s (the floor \
                 that bounds the work of one step)"
            ),
            PlantError::TooManySubSteps { h, h_max, n } => write!(
                f,
                "a step of h = {h:?} s needs {n:.0} RK4 sub-steps of at most h_max = {h_max:?} \
                 s, more than the {MAX_SUB_STEPS} one step may take: use shorter communication \
                 steps or a larger h_max"
            ),
            PlantError::Params(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for PlantError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            PlantError::Kinematics { source, .. } | PlantError::NoAssembly { source, .. } => {
                Some(source)
            }
            PlantError::Params(e) => Some(e),
            _ => None,
        }
    }
}

impl From<ParamError> for PlantError {
    fn from(e: ParamError) -> Self {
        PlantError::Params(e)
    }
}

fn dyn_err(q: &Vector3<f64>, e: DynamicsError) -> PlantError {
    let q = [q.x, q.y, q.z];
    match e {
        DynamicsError::Kinematics(source) => PlantError::Kinematics { q, source },
        DynamicsError::SingularInertia { q } => PlantError::SingularInertia { q },
        DynamicsError::NonFinite { what } => PlantError::NonFinite { what },
    }
}

/// The Delta robot plant: parameters, end stops, state and the internal step bound.
///
/// The fields are public; after changing `params` or `stops` call [`RobotParams::validate`] and
/// [`EndStops::validate`] (the step functions do not re-validate, but still never produce NaN:
/// a degenerate model fails with an error instead).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    /// Robot parameters.
    pub params: RobotParams,
    /// Joint end stops.
    pub stops: EndStops,
    /// Continuous state.
    pub state: PlantState,
    /// Internal RK4 step bound (s), the FMU parameter `h_max`.
    pub h_max: f64,
    /// The configuration of `state` found when the last step checked its end state (not
    /// serialized; ignored by `==`).
    #[serde(skip)]
    pub checked: CheckedConfiguration,
}

impl Default for Plant {
    /// Default parameters and end stops, at rest at the trajectory start, [`DEFAULT_H_MAX`].
    fn default() -> Self {
        Self {
            params: RobotParams::default(),
            stops: EndStops::default(),
            state: PlantState::default(),
            h_max: DEFAULT_H_MAX,
            checked: CheckedConfiguration::default(),
        }
    }
}

/// The forward kinematics of the state at the end of the last step, which that step computes
/// to check the state (docs/model.md 2.5) and which the next step's first RK4 stage and the
/// platform position need again: kept so that nothing is computed twice. It is used only
/// while the state and the geometry are bit for bit those it was computed for, so assigning
/// [`Plant::state`] or [`Plant::params`] needs no care. Equal to any other (`==` ignores it).
#[derive(Debug, Clone, Copy)]
pub struct CheckedConfiguration {
    valid: bool,
    geometry: Geometry,
    configuration: Configuration,
    /// Scratch of the RK4 stages' configurations (no meaning between steps; kept here so that
    /// a step does not clear 400 bytes each time).
    stage: Configuration,
}

impl Default for CheckedConfiguration {
    fn default() -> Self {
        Self {
            valid: false,
            geometry: Geometry::default(),
            configuration: Configuration::zeroed(),
            stage: Configuration::zeroed(),
        }
    }
}

impl PartialEq for CheckedConfiguration {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl CheckedConfiguration {
    /// Whether the configuration is that of `q` with `geometry`.
    #[inline]
    fn is_for(&self, geometry: &Geometry, q: &[f64; 3]) -> bool {
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        let (g, c) = (&self.geometry, &self.configuration);
        self.valid
            && same(g.r_base, geometry.r_base)
            && same(g.r_platform, geometry.r_platform)
            && same(g.l_arm, geometry.l_arm)
            && same(g.l_rod, geometry.l_rod)
            && same(c.q.x, q[0])
            && same(c.q.y, q[1])
            && same(c.q.z, q[2])
    }
}

/// Checks an internal step bound: finite and at least [`H_MAX_FLOOR`].
pub fn check_h_max(h_max: f64) -> Result<(), PlantError> {
    if h_max.is_finite() && h_max >= H_MAX_FLOOR {
        Ok(())
    } else {
        Err(PlantError::InvalidStepBound { h_max })
    }
}

/// Number of equal sub-steps for a communication step `h`: `ceil(h / h_max - 1e-12)`, at least
/// 1 for `h > 0`, 0 for `h = 0`; at most [`MAX_SUB_STEPS`].
pub fn sub_steps(h: f64, h_max: f64) -> Result<u64, PlantError> {
    check_h_max(h_max)?;
    if !(h.is_finite() && h >= 0.0) {
        return Err(PlantError::InvalidStepSize { h });
    }
    if h == 0.0 {
        return Ok(0);
    }
    let n = (h / h_max - 1e-12).ceil().max(1.0);
    if n > MAX_SUB_STEPS as f64 {
        return Err(PlantError::TooManySubSteps { h, h_max, n });
    }
    Ok(n as u64)
}

impl Plant {
    /// A plant with validated parameters, `h_max` and initial state, and the default end stops.
    pub fn new(params: RobotParams, state: PlantState, h_max: f64) -> Result<Self, PlantError> {
        Self::with_stops(params, EndStops::default(), state, h_max)
    }

    /// A plant with validated parameters, end stops, `h_max` and initial state. The initial
    /// state must be a regular configuration; it may lie outside `[q_min, q_max]` (the stops
    /// then push it back).
    pub fn with_stops(
        params: RobotParams,
        stops: EndStops,
        state: PlantState,
        h_max: f64,
    ) -> Result<Self, PlantError> {
        params.validate()?;
        stops.validate()?;
        check_h_max(h_max)?;
        let plant = Self {
            params,
            stops,
            state,
            h_max,
            checked: CheckedConfiguration::default(),
        };
        plant.check_state(&plant.state).map_err(|e| match e {
            PlantError::Kinematics { q, source } => PlantError::NoAssembly {
                q,
                geometry: plant.params.geometry,
                source,
            },
            other => other,
        })?;
        Ok(plant)
    }

    /// The initial state at rest at the inverse kinematics of `x` (m).
    pub fn state_at_rest_at(
        params: &RobotParams,
        x: [f64; 3],
    ) -> Result<PlantState, KinematicsError> {
        let q = Kinematics::new(&params.geometry).inverse(&Vector3::from(x))?;
        Ok(PlantState::at_rest([q.x, q.y, q.z]))
    }

    /// The lumped dynamic model of the current parameters.
    #[inline]
    pub fn dynamics(&self) -> Dynamics {
        Dynamics::new(&self.params)
    }

    /// Checks that `state` is finite and a regular configuration.
    pub fn check_state(&self, state: &PlantState) -> Result<(), PlantError> {
        if !state.q.iter().all(|v| v.is_finite()) {
            return Err(PlantError::NonFinite { what: "q" });
        }
        if !state.qd.iter().all(|v| v.is_finite()) {
            return Err(PlantError::NonFinite { what: "qd" });
        }
        let q = Vector3::from(state.q);
        Kinematics::new(&self.params.geometry)
            .configuration(&q)
            .map(|_| ())
            .map_err(|source| PlantError::Kinematics { q: state.q, source })
    }

    /// Model Exchange derivatives `[qd, qdd]` at `state` with torque `tau` (N m), with
    /// `qdd = A^-1 (tau + tau_stop - Tcc qd - Tg - friction)`.
    pub fn derivatives(&self, state: &PlantState, tau: [f64; 3]) -> Result<[f64; 6], PlantError> {
        let q = Vector3::from(state.q);
        let qd = Vector3::from(state.qd);
        if !q.iter().all(|v| v.is_finite()) {
            return Err(PlantError::NonFinite { what: "q" });
        }
        let tau = Vector3::from(tau) + self.stops.torque(&q, &qd);
        let qdd = self
            .dynamics()
            .forward_dynamics(&q, &qd, &tau)
            .map_err(|e| dyn_err(&q, e))?;
        Ok([qd.x, qd.y, qd.z, qdd.x, qdd.y, qdd.z])
    }

    /// Advances the state over one communication step `h` (s) with `tau` (N m) held constant:
    /// `n = ceil(h / h_max - 1e-12)` classical RK4 sub-steps of `h / n`. `h = 0` is a no-op.
    /// On error the state is left unchanged.
    pub fn do_step(&mut self, tau: [f64; 3], h: f64) -> Result<(), PlantError> {
        let n = sub_steps(h, self.h_max)?;
        let tau = Vector3::from(tau);
        if !tau.iter().all(|v| v.is_finite()) {
            return Err(PlantError::NonFinite { what: "tau" });
        }
        if n == 0 {
            return Ok(());
        }
        let Plant {
            params,
            stops,
            state,
            checked,
            ..
        } = self;
        let dynamics = Dynamics::new(params);
        let start = checked.is_for(&params.geometry, &state.q);
        // the buffer holds the start configuration (when valid) and receives the end's
        checked.valid = false;
        *state = integrate_held(
            &dynamics,
            stops,
            state,
            h / n as f64,
            n,
            tau,
            start,
            &mut checked.configuration,
            &mut checked.stage,
        )?;
        checked.geometry = params.geometry;
        checked.valid = true;
        Ok(())
    }

    /// Integrates `n` classical RK4 steps of `dt` from `state` with a torque law
    /// `torque(q, qd)` evaluated at every stage (for [`Plant::do_step`] a constant), plus the
    /// end-stop torque, and returns the checked final state. Pure: `self` is not modified.
    pub fn integrate<F>(
        &self,
        state: &PlantState,
        dt: f64,
        n: u64,
        torque: F,
    ) -> Result<PlantState, PlantError>
    where
        F: Fn(&Vector3<f64>, &Vector3<f64>) -> Vector3<f64>,
    {
        let dynamics = self.dynamics();
        let stops = self.stops;
        let f = |q: &Vector3<f64>, qd: &Vector3<f64>| {
            let tau = torque(q, qd) + stops.torque(q, qd);
            dynamics
                .forward_dynamics(q, qd, &tau)
                .map_err(|e| dyn_err(q, e))
        };
        let half = 0.5 * dt;
        let sixth = dt / 6.0;
        let mut q = Vector3::from(state.q);
        let mut qd = Vector3::from(state.qd);
        for _ in 0..n {
            let a1 = f(&q, &qd)?;
            let q2 = q + qd * half;
            let v2 = qd + a1 * half;
            let a2 = f(&q2, &v2)?;
            let q3 = q + v2 * half;
            let v3 = qd + a2 * half;
            let a3 = f(&q3, &v3)?;
            let q4 = q + v3 * dt;
            let v4 = qd + a3 * dt;
            let a4 = f(&q4, &v4)?;
            q += (qd + (v2 + v3) * 2.0 + v4) * sixth;
            qd += (a1 + (a2 + a3) * 2.0 + a4) * sixth;
        }
        let new = PlantState {
            q: [q.x, q.y, q.z],
            qd: [qd.x, qd.y, qd.z],
        };
        self.check_state(&new)?;
        Ok(new)
    }

    /// Platform centre `(x, y, z)` (m) by forward kinematics of the current state.
    pub fn platform_position(&self) -> Result<[f64; 3], PlantError> {
        if self.checked.is_for(&self.params.geometry, &self.state.q) {
            let x = &self.checked.configuration.x;
            return Ok([x.x, x.y, x.z]);
        }
        let q = Vector3::from(self.state.q);
        Kinematics::new(&self.params.geometry)
            .forward(&q)
            .map(|x| [x.x, x.y, x.z])
            .map_err(|source| PlantError::Kinematics {
                q: self.state.q,
                source,
            })
    }

    /// Total mechanical energy `T + V` (J) of the current state (see
    /// [`Dynamics::energy`]).
    pub fn energy(&self) -> Result<f64, PlantError> {
        let q = Vector3::from(self.state.q);
        self.dynamics()
            .energy(&q, &Vector3::from(self.state.qd))
            .map_err(|e| dyn_err(&q, e))
    }
}

/// [`Plant::integrate`] with the torque `tau` held, for [`Plant::do_step`]: the same operations
/// in the same order (so the same bits), with the configurations written in place. `buffer`
/// holds the configuration of `state` when `start` is true (the first stage uses it), and
/// receives the configuration of the end state, computed by its check; `stage` is scratch for
/// the configurations of the other stages.
#[allow(clippy::too_many_arguments)]
fn integrate_held(
    dynamics: &Dynamics,
    stops: &EndStops,
    state: &PlantState,
    dt: f64,
    n: u64,
    tau: Vector3<f64>,
    start: bool,
    buffer: &mut Configuration,
    stage: &mut Configuration,
) -> Result<PlantState, PlantError> {
    let kinematics = &dynamics.kinematics;
    let f = |c: &Configuration, qd: &Vector3<f64>| {
        let tau = tau + stops.torque(&c.q, qd);
        dynamics
            .forward_dynamics_in(c, qd, &tau)
            .map_err(|e| dyn_err(&c.q, e))
    };
    let configuration = |q: &Vector3<f64>, out: &mut Configuration| {
        kinematics
            .configuration_into(q, out)
            .map_err(|e| dyn_err(q, DynamicsError::Kinematics(e)))
    };
    let half = 0.5 * dt;
    let sixth = dt / 6.0;
    let mut q = Vector3::from(state.q);
    let mut qd = Vector3::from(state.qd);
    let mut have_start = start;
    for _ in 0..n {
        if !have_start {
            configuration(&q, buffer)?;
        }
        have_start = false;
        let a1 = f(buffer, &qd)?;
        let q2 = q + qd * half;
        let v2 = qd + a1 * half;
        configuration(&q2, stage)?;
        let a2 = f(stage, &v2)?;
        let q3 = q + v2 * half;
        let v3 = qd + a2 * half;
        configuration(&q3, stage)?;
        let a3 = f(stage, &v3)?;
        let q4 = q + v3 * dt;
        let v4 = qd + a3 * dt;
        configuration(&q4, stage)?;
        let a4 = f(stage, &v4)?;
        q += (qd + (v2 + v3) * 2.0 + v4) * sixth;
        qd += (a1 + (a2 + a3) * 2.0 + a4) * sixth;
    }
    let new = PlantState {
        q: [q.x, q.y, q.z],
        qd: [qd.x, qd.y, qd.z],
    };
    // `Plant::check_state`, keeping the configuration it computes
    if !new.q.iter().all(|v| v.is_finite()) {
        return Err(PlantError::NonFinite { what: "q" });
    }
    if !new.qd.iter().all(|v| v.is_finite()) {
        return Err(PlantError::NonFinite { what: "qd" });
    }
    kinematics
        .configuration_into(&q, buffer)
        .map_err(|source| PlantError::Kinematics { q: new.q, source })?;
    Ok(new)
}
