//! The paper's closed loop calling the Rust libraries directly (no FMI): the same controller
//! (`it2-fuzzy`), the same plant (`delta`), the same order and recording as the FMI master on
//! the embedded system. It exists to check the co-simulation (both must agree to 1e-12) and to
//! measure what FMI costs.

use delta::{Plant, PlantState, RobotParams};
use it2_fuzzy::controller::{ControllerInputs, ControllerParams, SampledController};

use crate::error::{Error, Result};
use cosim::runner::RunResult;

/// Columns of the paper's loop, after `time` (as in the embedded system).
pub const COLUMNS: [&str; 18] = [
    "q_1", "q_2", "q_3", "qd_1", "qd_2", "qd_3", "tau_1", "tau_2", "tau_3", "U_1", "U_2", "U_3",
    "x", "y", "z", "q_ref_1", "q_ref_2", "q_ref_3",
];

/// The direct-call loop's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct DirectLoop {
    /// Controller parameters.
    pub controller: ControllerParams,
    /// Robot parameters.
    pub robot: RobotParams,
    /// Initial state (used when `start_at_reference` is false).
    pub initial: PlantState,
    /// Start at rest at q_ref(0) (the paper's setting).
    pub start_at_reference: bool,
    /// Plant RK4 step bound.
    pub h_max: f64,
    /// Communication step.
    pub step: f64,
    /// Number of steps.
    pub n_steps: usize,
}

impl Default for DirectLoop {
    fn default() -> Self {
        DirectLoop {
            controller: ControllerParams::default(),
            robot: RobotParams::default(),
            initial: PlantState::default(),
            start_at_reference: true,
            h_max: delta::DEFAULT_H_MAX,
            step: 1e-3,
            n_steps: 4000,
        }
    }
}

impl DirectLoop {
    /// The reference samples `[q_ref, qd_ref]` at `t_k = k h`, k = 0..N (with the loop's
    /// geometry).
    pub fn reference(&self) -> Result<Vec<[f64; 6]>> {
        crate::reference::samples(&self.robot, 0.0, self.step, self.n_steps)
    }

    /// Runs the loop; stops at the first error, returning the rows so far marked incomplete.
    pub fn run(&self) -> RunResult {
        match self.reference() {
            Ok(r) => self.run_with_reference(&r),
            Err(e) => {
                let mut result = self.run_with_reference(&[]);
                result.error = Some(e);
                result
            }
        }
    }

    /// Runs the loop on precomputed reference samples (see [`DirectLoop::reference`]).
    pub fn run_with_reference(&self, reference: &[[f64; 6]]) -> RunResult {
        let mut columns = vec!["time".to_string()];
        columns.extend(COLUMNS.iter().map(|c| c.to_string()));
        let mut result = RunResult {
            columns,
            data: Vec::with_capacity((self.n_steps + 1) * (COLUMNS.len() + 1)),
            complete: false,
            stopped_by_observer: false,
            error: None,
            terminated_by: None,
        };
        match self.run_inner(reference, &mut result.data) {
            Ok(()) => result.complete = true,
            Err(e) => result.error = Some(e),
        }
        result
    }

    fn run_inner(&self, reference: &[[f64; 6]], data: &mut Vec<f64>) -> Result<()> {
        let lib = |m: String| Error::config("direct loop", m);
        let mut controller =
            SampledController::new(self.controller).map_err(|e| lib(e.to_string()))?;
        // At rest at q_ref(0), as the FMI loop's connection of q_ref_i to the plant's q0_i.
        let initial = match reference.first() {
            Some(r) if self.start_at_reference => PlantState::at_rest([r[0], r[1], r[2]]),
            _ => self.initial,
        };
        let mut plant =
            Plant::new(self.robot, initial, self.h_max).map_err(|e| lib(e.to_string()))?;
        let h = self.step;
        if reference.len() != self.n_steps + 1 {
            return Err(lib(format!(
                "{} reference samples for {} steps",
                reference.len(),
                self.n_steps
            )));
        }
        let mut held = it2_fuzzy::controller::ControllerOutputs::default();
        for (k, r) in reference.iter().enumerate() {
            let t = k as f64 * h;
            let s = plant.state;
            let inputs = ControllerInputs {
                q_ref: [r[0], r[1], r[2]],
                qd_ref: [r[3], r[4], r[5]],
                q: s.q,
                qd: s.qd,
            };
            // The run ends at t_N: the last row repeats the torque held over the last step
            // (the FMI loop steps no FMU at t_N either).
            if k < self.n_steps {
                held = controller
                    .sample(&inputs, h)
                    .map_err(|e| lib(e.to_string()))?;
            }
            let out = held;
            let x = plant.platform_position().map_err(|e| lib(e.to_string()))?;
            data.push(t);
            data.extend_from_slice(&s.q);
            data.extend_from_slice(&s.qd);
            data.extend_from_slice(&out.tau);
            data.extend_from_slice(&out.u);
            data.extend_from_slice(&x);
            data.extend_from_slice(&inputs.q_ref);
            if k < self.n_steps {
                plant
                    .do_step(out.tau, h)
                    .map_err(|e| lib(format!("plant step at t = {t}: {e}")))?;
            }
        }
        Ok(())
    }
}
