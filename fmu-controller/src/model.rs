//! The controller model behind the FMI layer.
//!
//! Timing (docs/model.md 4.2): `fmi2DoStep(t_k, h)` samples the inputs set since the last step,
//! computes `U_k` and `tau_k` with the current integral `I_k`, makes them the outputs (held over
//! `[t_k, t_k + h)`), then advances `I_{k+1} = I_k + h U_k`. In Initialization Mode the outputs
//! are the law at the current inputs with `I = 0`; from `fmi2ExitInitializationMode` until the
//! first step they hold the law at the inputs of that moment.
//!
//! Parameters are checked when they are set: a value the controller cannot use (alpha outside
//! [0, 1], a negative gain, tau_max <= 0, an unknown mode or type reducer) is refused with an
//! error naming the variable, and the previous value stays. Gains, `tau_max` and the PID gains
//! are tunable between steps (the integrals are kept); `mode`, `alpha`, the centres and the
//! type reducer shape the fuzzy core and are fixed after initialization.

use fmi2_export::{Fmi2Model, ModelError, ModelInfo, ModelResult, VarSpec};
use it2_fuzzy::controller::{
    ControllerInputs, ControllerOutputs, ControllerParams, SampledController,
};
use serde::{Deserialize, Serialize};

use crate::vars::Vr;

/// The controller FMU's model: parameters, the last inputs, the sampled controller and the
/// outputs it holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    pub(crate) inputs: ControllerInputs,
    core: SampledController,
    /// The outputs held since the last step (or since initialization).
    held: ControllerOutputs,
    /// False until `fmi2ExitInitializationMode`: outputs follow the inputs (law at I = 0).
    initialized: bool,
}

impl Controller {
    /// The parameters in force.
    pub fn params(&self) -> &ControllerParams {
        self.core.params()
    }

    /// The sampled controller (for tests: the same code a direct-call loop uses).
    pub fn core(&self) -> &SampledController {
        &self.core
    }

    pub(crate) fn with_params(
        &mut self,
        change: impl FnOnce(&mut ControllerParams),
    ) -> ModelResult {
        let mut params = *self.core.params();
        change(&mut params);
        // Validation names the offending variable; nothing changes on error. The fuzzy core
        // is rebuilt only when its shape (alpha, centres, type reducer) changes.
        self.core
            .set_params(params)
            .map_err(|e| crate::params::param_error(&e))
    }

    /// Output `i` (0..6: tau_1..3, U_1..3): the held value, or in Initialization Mode the
    /// law at the current inputs with I = 0.
    #[inline(always)]
    pub(crate) fn output(&self, i: usize) -> ModelResult<f64> {
        if self.initialized {
            Ok(pick(&self.held, i))
        } else {
            self.initial_output(i)
        }
    }

    /// [`Controller::output`] in Initialization Mode: the law at the current inputs, I = 0.
    #[cold]
    #[inline(never)]
    fn initial_output(&self, i: usize) -> ModelResult<f64> {
        self.core
            .evaluate(&self.inputs)
            .map(|o| pick(&o, i))
            .map_err(|e| ModelError::error(e.to_string()))
    }
}

/// Output `i` of `[tau_1..3, U_1..3]`.
#[inline(always)]
fn pick(o: &ControllerOutputs, i: usize) -> f64 {
    if i < 3 { o.tau[i] } else { o.u[i - 3] }
}

impl Fmi2Model for Controller {
    const INFO: ModelInfo = ModelInfo {
        model_name: "it2flc_controller",
        model_identifier: "it2flc_controller",
        description: "PID-type interval type-2 fuzzy logic controller for the three joints of a \
                      Delta robot (Lu & Liu 2016), sampled with zero-order hold; plain PID mode",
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
        Controller {
            inputs: ControllerInputs::default(),
            core: SampledController::default(),
            held: ControllerOutputs::default(),
            initialized: false,
        }
    }

    fmi2_export::variable_hooks!(Vr);

    fn exit_initialization(&mut self) -> ModelResult {
        self.core.reset();
        self.held = self
            .core
            .evaluate(&self.inputs)
            .map_err(|e| ModelError::error(e.to_string()))?;
        self.initialized = true;
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64) -> ModelResult {
        self.held = self
            .core
            .sample(&self.inputs, h)
            .map_err(|e| ModelError::error(e.to_string()))?;
        Ok(())
    }

    fn check_restored(&self) -> ModelResult {
        // Deserializing the SampledController already validated its parameters.
        let finite = self.core.integral().iter().all(|x| x.is_finite())
            && self
                .held
                .tau
                .iter()
                .chain(&self.held.u)
                .all(|x| x.is_finite());
        if finite {
            Ok(())
        } else {
            Err(ModelError::error("non-finite integral or output"))
        }
    }
}
