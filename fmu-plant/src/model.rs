//! The plant model behind the FMI layer.
//!
//! - Before `fmi2ExitInitializationMode` the state is `(q0, qd0)` from the parameters; leaving
//!   initialization validates the parameters (every reason names the parameter: non-positive
//!   lengths or masses, ...) and the initial state (the robot assembles there, not singular; a
//!   geometry need not reach the paper's path), else `fmi2Error`.
//! - Co-Simulation: `fmi2DoStep(t, h)` holds `tau` over the step and integrates with
//!   `ceil(h / h_max)` RK4 sub-steps ([`delta::Plant::do_step`]); `h_max` is at least
//!   [`delta::H_MAX_FLOOR`] and one step at most [`delta::MAX_SUB_STEPS`] sub-steps, so that
//!   every call does bounded work (longer steps are fmi2Error with the numbers).
//! - Model Exchange: states `[q_1, q_2, q_3, qd_1, qd_2, qd_3]`, derivatives from the forward
//!   dynamics at the current state and torque.
//! - Joint end stops (`q_min`, `q_max`, `k_stop`, `d_stop`; [`delta::EndStops`]) act in both
//!   interfaces: without torque, or with a moderate bounded torque (tested up to +-100 N m),
//!   the robot stays in its workspace (unpowered it comes to rest on the stops at `q_max`).
//! - A state that leaves the workspace or reaches a singularity is an `fmi2Error` of
//!   `fmi2DoStep` whose message names it; outputs are never NaN, and a failed step leaves the
//!   state as it was. In Model Exchange such a trial state of the importer's integrator
//!   (`fmi2SetContinuousStates`, `fmi2GetDerivatives`) is `fmi2Discard`, so that the
//!   integrator can shorten its step.
//! - Sensor noise (docs/model.md section 2.6): with `q_noise` or `qd_noise` > 0 the Co-Simulation
//!   outputs `q_i`, `qd_i` are a reading of [`delta::sensor::SensorNoise`], six fresh samples of
//!   the generator seeded from `seed` at each communication point (`fmi2ExitInitializationMode`
//!   and each successful `fmi2DoStep`), held until the next one. The generator and the reading
//!   are part of the model, so FMU states restore them; `fmi2Reset` starts from the start values
//!   and `fmi2ExitInitializationMode` re-seeds. Model Exchange outputs are always the state: the
//!   layer tells the model its interface, and a Model Exchange instance draws no reading.

use delta::sensor::{SensorNoise, StandardNormal};
use delta::{Plant, PlantState};
use fmi2_export::{Fmi2Model, ModelError, ModelInfo, ModelResult, VarSpec};
use serde::{Deserialize, Serialize};

use crate::vars::Vr;

/// The plant FMU's model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DeltaRobot {
    pub(crate) plant: Plant,
    pub(crate) q0: [f64; 3],
    pub(crate) qd0: [f64; 3],
    pub(crate) tau: [f64; 3],
    initialized: bool,
    /// The sensor noise levels `q_noise`, `qd_noise`.
    pub(crate) noise: SensorNoise,
    /// `seed` (>= 0): the noise generator starts from it at `fmi2ExitInitializationMode`.
    pub(crate) seed: i32,
    /// The noise generator (its state is part of the FMU state).
    normal: StandardNormal,
    /// The noisy outputs `[q_1..3, qd_1..3]` of the current communication point; `None`: the
    /// outputs are the state (no noise, before initialization ends, or Model Exchange).
    reading: Option<[f64; 6]>,
    /// The instance serves Model Exchange: its outputs are the state, never a noisy reading
    /// (set by the layer through [`Fmi2Model::set_interface`]).
    #[serde(skip)]
    model_exchange: bool,
    /// Forward kinematics of the current state, computed once per state (x, y, z are read
    /// together after every step).
    #[serde(skip)]
    platform: Option<[f64; 3]>,
}

pub(crate) fn err(e: impl std::fmt::Display) -> ModelError {
    ModelError::error(e.to_string())
}

impl DeltaRobot {
    /// The simulation core (for tests: the same code a direct-call loop uses).
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    #[inline]
    pub(crate) fn platform(&mut self, axis: usize) -> ModelResult<f64> {
        let x = match self.platform {
            Some(x) => x,
            None => {
                let x = self.plant.platform_position().map_err(err)?;
                self.platform = Some(x);
                x
            }
        };
        Ok(x[axis])
    }

    /// A new reading of the state at a communication point, `None` without noise or in Model
    /// Exchange (the importer integrates the true state).
    fn read_sensors(&mut self) -> Option<[f64; 6]> {
        (!self.noise.is_off() && !self.model_exchange)
            .then(|| self.noise.measure(&self.plant.state, &mut self.normal))
    }

    /// Output `i` of `[q_1..3, qd_1..3]`: the sensor reading, or the state.
    #[inline]
    pub(crate) fn output(&self, i: usize) -> f64 {
        let s = &self.plant.state;
        match &self.reading {
            Some(reading) => reading[i],
            None if i < 3 => s.q[i],
            None => s.qd[i - 3],
        }
    }

    /// Joint acceleration `i` from the forward dynamics at the current state and torque.
    pub(crate) fn acceleration(&mut self, i: usize) -> ModelResult<f64> {
        let dx = self
            .plant
            .derivatives(&self.plant.state, self.tau)
            .map_err(err)?;
        Ok(dx[3 + i])
    }

    /// Changes the initial state `(q0, qd0)`; the state is the initial one until
    /// initialization ends.
    pub(crate) fn set_initial_state(
        &mut self,
        change: impl FnOnce(&mut PlantState),
    ) -> ModelResult {
        let mut s = PlantState {
            q: self.q0,
            qd: self.qd0,
        };
        change(&mut s);
        (self.q0, self.qd0) = (s.q, s.qd);
        self.plant.state = s;
        Ok(())
    }
}

impl Fmi2Model for DeltaRobot {
    const INFO: ModelInfo = ModelInfo {
        model_name: "delta_robot",
        model_identifier: "delta_robot",
        description: "Delta parallel robot: Codourey's lumped-mass rigid-body dynamics with viscous \
                      and Coulomb friction (Lu & Liu 2016, Eq. 1-7); joint torques in, joint \
                      angles, rates and platform position out",
        author: "it2flc-delta project",
        version: env!("CARGO_PKG_VERSION"),
        co_simulation: true,
        model_exchange: true,
        number_of_continuous_states: 6,
        can_handle_variable_communication_step_size: true,
        default_experiment: (0.0, 4.0, 0.001),
    };
    const VARIABLES: &'static [VarSpec] = Vr::VARIABLES;

    fn instantiate() -> Self {
        DeltaRobot {
            plant: Plant::default(),
            q0: [delta::DEFAULT_Q0; 3],
            qd0: [0.0; 3],
            tau: [0.0; 3],
            initialized: false,
            noise: SensorNoise::NONE,
            seed: 0,
            normal: StandardNormal::new(0),
            reading: None,
            model_exchange: false,
            platform: None,
        }
    }

    fn set_interface(&mut self, interface: fmi2_export::instance::Interface) {
        self.model_exchange = interface == fmi2_export::instance::Interface::ModelExchange;
        if self.model_exchange {
            self.reading = None;
        }
    }

    fmi2_export::variable_hooks!(Vr: get_real, get_integer, set_integer);

    #[inline]
    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult {
        // Parameters and the initial state move the platform. Robot parameters and end stops
        // are checked together when initialization ends: single values may pass through
        // combinations that make no robot on the way.
        self.platform = None;
        Vr::set_vr(self, vr, value)
    }

    fn exit_initialization(&mut self) -> ModelResult {
        let state = PlantState {
            q: self.q0,
            qd: self.qd0,
        };
        let p = &self.plant;
        self.plant = Plant::with_stops(p.params, p.stops, state, p.h_max).map_err(|e| {
            err(format!(
                "the parameters or the initial state (q0_i, qd0_i) make no valid robot: {e}"
            ))
        })?;
        self.initialized = true;
        self.platform = None;
        // The first communication point: the stream starts from `seed` (set_integer refuses a
        // negative one).
        self.normal = StandardNormal::new(u64::from(self.seed.unsigned_abs()));
        self.reading = self.read_sensors();
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> ModelResult {
        self.platform = None;
        self.plant
            .do_step(self.tau, h)
            .map_err(|e| err(format!("step from t = {t:?} s failed: {e}")))?;
        self.reading = self.read_sensors();
        Ok(())
    }

    fn continuous_states(&mut self, x: &mut [f64]) -> ModelResult {
        x.copy_from_slice(&self.plant.state.to_array());
        Ok(())
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> ModelResult {
        let mut a = [0.0; 6];
        a.copy_from_slice(x);
        let state = PlantState::from_array(a);
        // A trial state of the importer's integrator outside the workspace: fmi2Discard, so
        // that the integrator can shorten its step (FMI 2.0 section 2.1.3).
        self.plant
            .check_state(&state)
            .map_err(|e| ModelError::discard(e.to_string()))?;
        self.plant.state = state;
        self.platform = None;
        Ok(())
    }

    fn derivatives(&mut self, dx: &mut [f64]) -> ModelResult {
        let d = self
            .plant
            .derivatives(&self.plant.state, self.tau)
            .map_err(|e| ModelError::discard(e.to_string()))?;
        dx.copy_from_slice(&d);
        Ok(())
    }

    fn nominals(&self, nominals: &mut [f64]) {
        nominals.fill(1.0);
    }

    fn check_restored(&self) -> ModelResult {
        self.plant.params.validate().map_err(err)?;
        self.plant.stops.validate().map_err(err)?;
        delta::check_h_max(self.plant.h_max).map_err(err)?;
        if let Some(i) = self.tau.iter().position(|t| !t.is_finite()) {
            return Err(err(format!(
                "tau_{} = {:?} is not finite",
                i + 1,
                self.tau[i]
            )));
        }
        self.noise.validate().map_err(err)?;
        if self.seed < 0 || !self.normal.is_valid() {
            return Err(err("invalid seed or noise generator state"));
        }
        if !self.reading.iter().flatten().all(|x| x.is_finite()) {
            return Err(err("non-finite sensor reading"));
        }
        if self.initialized {
            self.plant.check_state(&self.plant.state).map_err(err)?;
        }
        Ok(())
    }
}
