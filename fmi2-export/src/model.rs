//! The trait a model implements to become an FMU. The model code has no FFI: it sees value
//! references, plain Rust values and `Result`s; the layer does pointers, states and logging.

use serde::{Serialize, de::DeserializeOwned};

use crate::instance::Interface;
use crate::vars::VarSpec;
use crate::xml::Guid;

/// What `fmi2Instantiate` passes to [`Fmi2Model::instantiate_with`].
#[derive(Clone, Copy, Debug)]
pub struct InstantiateArgs<'a> {
    /// `fmuGUID`, as the importer read it from the modelDescription.xml.
    pub guid: &'a str,
    /// `fmuResourceLocation`; `None` if the importer passed NULL (or not UTF-8).
    pub resource_location: Option<&'a str>,
    /// The interface asked for.
    pub interface: Interface,
}

/// What a model failed with. `Discard` means "this step (or this value) cannot be done, the
/// instance is still sound"; `Error` means the instance cannot go on (only reset or free it).
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// Leads to `fmi2Discard`.
    Discard(String),
    /// Leads to `fmi2Error`.
    Error(String),
}

impl ModelError {
    /// An `Error` with a message.
    pub fn error(message: impl Into<String>) -> Self {
        ModelError::Error(message.into())
    }

    /// A `Discard` with a message.
    pub fn discard(message: impl Into<String>) -> Self {
        ModelError::Discard(message.into())
    }

    /// The message.
    pub fn message(&self) -> &str {
        match self {
            ModelError::Discard(m) | ModelError::Error(m) => m,
        }
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.message())
    }
}

impl std::error::Error for ModelError {}

/// Result of a model hook.
pub type ModelResult<T = ()> = Result<T, ModelError>;

/// Static facts about a model: they go into the modelDescription.xml and into the GUID.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelInfo {
    /// `modelName`.
    pub model_name: &'static str,
    /// `modelIdentifier` of both interfaces; also the shared library's file name.
    pub model_identifier: &'static str,
    /// `description`.
    pub description: &'static str,
    /// `author`.
    pub author: &'static str,
    /// `version` of the model (not of FMI).
    pub version: &'static str,
    /// Whether the FMU offers Co-Simulation.
    pub co_simulation: bool,
    /// Whether the FMU offers Model Exchange.
    pub model_exchange: bool,
    /// Number of continuous states (Model Exchange).
    pub number_of_continuous_states: usize,
    /// `canHandleVariableCommunicationStepSize` (Co-Simulation).
    pub can_handle_variable_communication_step_size: bool,
    /// DefaultExperiment: start time, stop time, step size.
    pub default_experiment: (f64, f64, f64),
}

/// What a model reports from one event iteration (`fmi2NewDiscreteStates`, FMI 2.0 section
/// 3.2.2, `fmi2EventInfo`); the default is "no further iteration, no time event".
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventUpdate {
    /// Another iteration is needed at the same time instant (super-dense time).
    pub new_discrete_states_needed: bool,
    /// The model asks the importer to end the simulation.
    pub terminate_simulation: bool,
    /// The nominal values of the continuous states changed.
    pub nominals_of_continuous_states_changed: bool,
    /// The continuous states were re-initialized (the importer must read them again).
    pub values_of_continuous_states_changed: bool,
    /// The next time event, if any (must not be before the current time).
    pub next_event_time: Option<f64>,
}

/// A model that the layer can export. Value references are row positions of
/// [`Fmi2Model::VARIABLES`]; the layer has checked type, causality, variability and the current
/// state before any `get_*`/`set_*` hook is called, and checks Real values for finiteness on the
/// way in and out.
pub trait Fmi2Model: Sized + Clone + Send + Serialize + DeserializeOwned + 'static {
    /// Static facts.
    const INFO: ModelInfo;
    /// The variable table (build it with [`variables!`](crate::variables)).
    const VARIABLES: &'static [VarSpec];
    /// Number of event indicators (Model Exchange, `numberOfEventIndicators`); a model with
    /// state events implements [`Fmi2Model::event_indicators`] (docs/model-exchange.md 2).
    const NUMBER_OF_EVENT_INDICATORS: usize = 0;
    /// Whether the model needs `fmi2CompletedIntegratorStep` (it asks for step events there):
    /// `completedIntegratorStepNotNeeded` is its negation.
    const NEEDS_COMPLETED_INTEGRATOR_STEP: bool = false;

    /// A model with every variable at its start value.
    fn instantiate() -> Self;

    /// Builds the model for `fmi2Instantiate` and gives the GUID of the instance's interface
    /// (it keys the instance's serialized FMU states). `Err(message)` makes `fmi2Instantiate`
    /// log the message and return NULL.
    ///
    /// The default checks `args.guid` against [`crate::xml::guid`] of the variable table and
    /// calls [`Fmi2Model::instantiate`]. A model configured by a file in its resources folder
    /// (crate `fmu-fis`) overrides it: it reads the file from `args.resource_location`
    /// ([`crate::resources::resource_dir`]) and checks the GUID against the file.
    fn instantiate_with(args: &InstantiateArgs<'_>) -> Result<(Self, Guid), String> {
        let guid = crate::xml::guid::<Self>();
        if args.guid != guid.as_str() {
            return Err(format!(
                "GUID {} does not match this FMU's GUID {guid}: the modelDescription.xml and \
                 the binary are from different versions",
                args.guid
            ));
        }
        Ok((Self::instantiate(), guid))
    }

    /// Tells the model the interface of its instance, right after `instantiate`, `reset` and an
    /// FMU state restore (a model whose outputs differ between the interfaces keeps it).
    fn set_interface(&mut self, _interface: crate::instance::Interface) {}

    /// Back to the start values (`fmi2Reset`). The default makes a new model; a model may keep
    /// what does not change its behaviour, such as a cache of a pure function.
    fn reset(&mut self) {
        *self = Self::instantiate();
    }

    /// Reads a Real variable.
    fn get_real(&mut self, vr: u32) -> ModelResult<f64>;
    /// Writes a Real variable.
    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult;

    /// Reads the Real variables `vrs` into `values` (of the same length) for `fmi2GetReal`,
    /// after the layer has checked that each is a Real variable; on failure, the position of
    /// the value that failed and why. The default calls [`Fmi2Model::get_real`] for each.
    #[inline]
    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), (usize, ModelError)> {
        for (i, (&vr, v)) in vrs.iter().zip(values.iter_mut()).enumerate() {
            *v = self.get_real(vr).map_err(|e| (i, e))?;
        }
        Ok(())
    }

    /// Writes the Real variables `vrs` from `values` for `fmi2SetReal`, after the layer has
    /// checked that each may be set now and every value is finite; on failure, the position of
    /// the value that failed and why. The default calls [`Fmi2Model::set_real`] for each.
    #[inline]
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), (usize, ModelError)> {
        for (i, (&vr, &v)) in vrs.iter().zip(values).enumerate() {
            self.set_real(vr, v).map_err(|e| (i, e))?;
        }
        Ok(())
    }

    /// Reads an Integer variable.
    fn get_integer(&mut self, vr: u32) -> ModelResult<i32> {
        Err(ModelError::error(format!(
            "no Integer variable with value reference {vr}"
        )))
    }
    /// Writes an Integer variable.
    fn set_integer(&mut self, vr: u32, value: i32) -> ModelResult {
        let _ = value;
        Err(ModelError::error(format!(
            "no Integer variable with value reference {vr}"
        )))
    }
    /// Reads a Boolean variable.
    fn get_boolean(&mut self, vr: u32) -> ModelResult<bool> {
        Err(ModelError::error(format!(
            "no Boolean variable with value reference {vr}"
        )))
    }
    /// Writes a Boolean variable.
    fn set_boolean(&mut self, vr: u32, value: bool) -> ModelResult {
        let _ = value;
        Err(ModelError::error(format!(
            "no Boolean variable with value reference {vr}"
        )))
    }

    /// Called by `fmi2EnterInitializationMode` with the start time of `fmi2SetupExperiment`.
    fn enter_initialization(&mut self, start_time: f64) -> ModelResult {
        let _ = start_time;
        Ok(())
    }

    /// Called by `fmi2ExitInitializationMode`: check the parameters, compute the initial state.
    fn exit_initialization(&mut self) -> ModelResult {
        Ok(())
    }

    /// Co-Simulation: advance from `t` by `h > 0`.
    fn do_step(&mut self, t: f64, h: f64) -> ModelResult {
        let _ = (t, h);
        Err(ModelError::error(
            "this model does not implement Co-Simulation",
        ))
    }

    /// Model Exchange: the independent variable.
    fn set_time(&mut self, t: f64) {
        let _ = t;
    }

    /// Model Exchange: writes the continuous states into `x` (length
    /// [`ModelInfo::number_of_continuous_states`]).
    fn continuous_states(&mut self, x: &mut [f64]) -> ModelResult {
        let _ = x;
        Err(ModelError::error("this model has no continuous states"))
    }

    /// Model Exchange: sets the continuous states.
    fn set_continuous_states(&mut self, x: &[f64]) -> ModelResult {
        let _ = x;
        Err(ModelError::error("this model has no continuous states"))
    }

    /// Model Exchange: the state derivatives at the current time, states and inputs.
    fn derivatives(&mut self, dx: &mut [f64]) -> ModelResult {
        let _ = dx;
        Err(ModelError::error("this model has no continuous states"))
    }

    /// Model Exchange: writes the event indicators into `z` (length
    /// [`Fmi2Model::NUMBER_OF_EVENT_INDICATORS`]) at the current time, states and inputs. A
    /// state event happens where one changes between `z > 0` and `z <= 0`.
    fn event_indicators(&mut self, z: &mut [f64]) -> ModelResult {
        let _ = z;
        Ok(())
    }

    /// Model Exchange, Event Mode (`fmi2NewDiscreteStates`) at `time`: handle the events of
    /// this instant (time events due, indicators that changed sign, a step event), update the
    /// discrete variables and, where the model re-initializes them, the continuous states. The
    /// first call after `fmi2ExitInitializationMode` gives the first time event. The default
    /// has no discrete states and no events.
    fn new_discrete_states(&mut self, time: f64) -> ModelResult<EventUpdate> {
        let _ = time;
        Ok(EventUpdate::default())
    }

    /// Model Exchange: `fmi2CompletedIntegratorStep` at `time` after an accepted integrator
    /// step; returns (enter Event Mode, terminate the simulation). The default asks for
    /// neither.
    fn completed_integrator_step(&mut self, time: f64) -> ModelResult<(bool, bool)> {
        let _ = time;
        Ok((false, false))
    }

    /// Model Exchange: nominal values of the states (default 1).
    fn nominals(&self, nominals: &mut [f64]) {
        nominals.fill(1.0);
    }

    /// Checks a model restored from a serialized FMU state (after the layer has verified the
    /// envelope and checksum); reject values no model of this kind could have.
    fn check_restored(&self) -> ModelResult {
        Ok(())
    }
}
