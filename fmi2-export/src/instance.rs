//! One FMU instance: the model, where it is in the state machine, its clock and its logger.

use crate::logger::{Category, Logger};
use crate::model::{Fmi2Model, ModelError};
use crate::state::State;
use crate::types::Fmi2Status;
use crate::vars::{Causality, TypeKind, VarSpec, Variability};

/// The interface an instance was created for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    /// Model Exchange.
    ModelExchange,
    /// Co-Simulation.
    CoSimulation,
}

/// Tag in every instance, to reject pointers that are not instances of this model.
pub(crate) const fn instance_tag(identifier: &str) -> u64 {
    0x4649_4d32_494e_5354 ^ const_hash(identifier)
}

/// Tag in every saved state.
pub(crate) const fn state_tag(identifier: &str) -> u64 {
    0x4649_4d32_5354_4154 ^ const_hash(identifier)
}

const fn const_hash(s: &str) -> u64 {
    let b = s.as_bytes();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < b.len() {
        h ^= b[i] as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    h
}

/// A failed call: its status and the reason to log.
#[derive(Debug)]
pub struct Failure {
    /// `fmi2Warning`, `fmi2Discard`, `fmi2Error` or `fmi2Fatal`.
    pub status: Fmi2Status,
    /// Why.
    pub message: String,
}

impl Failure {
    /// An `fmi2Error`.
    pub fn error(message: impl Into<String>) -> Self {
        Failure {
            status: Fmi2Status::Error,
            message: message.into(),
        }
    }
}

impl From<ModelError> for Failure {
    fn from(e: ModelError) -> Self {
        match e {
            ModelError::Discard(message) => Failure {
                status: Fmi2Status::Discard,
                message,
            },
            ModelError::Error(message) => Failure {
                status: Fmi2Status::Error,
                message,
            },
        }
    }
}

/// Result of the body of an API function.
pub type CallResult<T = ()> = Result<T, Failure>;

/// One instance (what `fmi2Component` points to). `repr(C)` with the tag first, so that the
/// layer can read the tag of a pointer before it forms a reference to an instance.
#[repr(C)]
pub struct Instance<M: Fmi2Model> {
    pub(crate) tag: u64,
    /// Addresses of the FMU states this instance handed out and has not freed yet.
    pub(crate) live_states: Vec<usize>,
    /// The model.
    pub model: M,
    /// The interface of this instance.
    pub interface: Interface,
    /// State-machine state.
    pub state: State,
    /// Set when a panic was caught: the model may be inconsistent, only reset and free work.
    pub poisoned: bool,
    /// The logger.
    pub logger: Logger,
    /// The GUID of the interface.
    pub guid: crate::xml::Guid,
    /// Current time (communication point for CS, the time set for ME).
    pub time: f64,
    /// Start time of `fmi2SetupExperiment`.
    pub start_time: f64,
    /// Stop time of `fmi2SetupExperiment`, if defined.
    pub stop_time: Option<f64>,
    /// Set when a step was discarded: the slave cannot go on (`fmi2Terminated` status).
    pub terminate_requested: bool,
    /// Per value reference, what the get and set functions check, resolved once: see
    /// [`Access`].
    pub(crate) access: Box<[Access]>,
    /// The value references of the last `fmi2GetReal` (0) and `fmi2SetReal` (1) whose checks
    /// passed, and the state they passed in: see [`Instance::check_reals`].
    checked_reals: [CheckedList; 2],
}

/// A list of value references that passed the checks of [`Instance::checked`] in `state`.
#[derive(Clone, Debug, Default)]
struct CheckedList {
    state: Option<State>,
    vrs: Vec<u32>,
}

/// The longest list [`Instance::check_reals`] keeps (an importer that exchanges more values per
/// call pays the per-value checks, nothing else).
const CHECKED_LIST_MAX: usize = 256;

/// What `fmi2Get*` and `fmi2Set*` check of one value reference, resolved once per instance from
/// the variable table, so that a call checks each value by two comparisons: the variable's type
/// (`None`: no variable has this value reference) and the states in which it may be set (a mask
/// of [`State`] bits, as [`Instance::check_settable`] decides). A value that fails either goes
/// through [`Instance::variable`] and [`Instance::check_settable`] for the error message, so the
/// checks and their messages are those of the variable table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Access {
    pub(crate) kind: Option<TypeKind>,
    pub(crate) settable: u16,
}

/// The states [`Instance::check_settable`] distinguishes.
const SETTABLE_STATES: [State; 5] = [
    State::Instantiated,
    State::InitializationMode,
    State::EventMode,
    State::ContinuousTimeMode,
    State::StepComplete,
];

impl<M: Fmi2Model> Instance<M> {
    /// A new instance in state `instantiated`.
    pub fn new(interface: Interface, logger: Logger, guid: crate::xml::Guid) -> Self {
        Self::with_model(interface, logger, guid, M::instantiate())
    }

    /// A new instance of `model` in state `instantiated`.
    pub fn with_model(
        interface: Interface,
        logger: Logger,
        guid: crate::xml::Guid,
        mut model: M,
    ) -> Self {
        model.set_interface(interface);
        Instance {
            tag: instance_tag(M::INFO.model_identifier),
            live_states: Vec::new(),
            model,
            interface,
            state: State::Instantiated,
            poisoned: false,
            logger,
            guid,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            terminate_requested: false,
            access: Self::access_table(),
            checked_reals: Default::default(),
        }
    }

    /// The [`Access`] of every value reference `0..VARIABLES.len()`.
    fn access_table() -> Box<[Access]> {
        (0..M::VARIABLES.len())
            .map(
                |i| match M::VARIABLES.get(i).filter(|s| s.vr as usize == i) {
                    None => Access::default(),
                    Some(spec) => Access {
                        kind: Some(spec.ty.kind()),
                        settable: SETTABLE_STATES
                            .iter()
                            .filter(|&&state| Self::settable_in(spec, state))
                            .fold(0, |mask, &state| mask | state as u16),
                    },
                },
            )
            .collect()
    }

    /// The variable of `vr` if it is of type `expected` (and, with `set`, may be set in the
    /// current state): two comparisons per value. On failure the error of [`Self::variable`] or
    /// [`Self::check_settable`].
    #[inline]
    pub(crate) fn checked(&self, vr: u32, expected: TypeKind, set: bool) -> CallResult {
        let a = self.access.get(vr as usize).copied().unwrap_or_default();
        if a.kind == Some(expected) && (!set || self.state.is_in(a.settable)) {
            return Ok(());
        }
        self.refused(vr, expected, set)
    }

    /// [`Self::checked`] of every Real value reference of one `fmi2GetReal` (`set` false) or
    /// `fmi2SetReal` (`set` true). An importer exchanges the same list at every step, so the
    /// list that passed last, in the same state, passes again without a lookup: the outcome of
    /// the checks depends only on the value reference, the type and the state. Any other list
    /// is checked value by value (and kept, if it passes).
    #[inline]
    pub(crate) fn check_reals(&mut self, vrs: &[u32], set: bool) -> CallResult {
        let last = &self.checked_reals[usize::from(set)];
        if last.state == Some(self.state) && last.vrs.as_slice() == vrs {
            return Ok(());
        }
        for &vr in vrs {
            self.checked(vr, TypeKind::Real, set)?;
        }
        if vrs.len() <= CHECKED_LIST_MAX {
            let last = &mut self.checked_reals[usize::from(set)];
            last.state = Some(self.state);
            last.vrs.clear();
            last.vrs.extend_from_slice(vrs);
        }
        Ok(())
    }

    /// The error of a value reference that [`Self::checked`] refused.
    #[cold]
    #[inline(never)]
    fn refused(&self, vr: u32, expected: TypeKind, set: bool) -> CallResult {
        let spec = self.variable(vr, expected)?;
        if set {
            self.check_settable(spec)?;
        }
        Err(Failure::error(format!(
            "value reference {vr}: refused by the access table but not by the variable table \
             (an internal inconsistency)"
        )))
    }

    /// Back to the state after `fmi2Instantiate` (`fmi2Reset`); the logger settings stay.
    pub fn reset(&mut self) {
        self.model.reset();
        self.model.set_interface(self.interface);
        self.state = State::Instantiated;
        self.poisoned = false;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.terminate_requested = false;
    }

    /// Logs an event message (category `logEvents`).
    pub fn log_event(&self, message: &str) {
        self.logger.log(Fmi2Status::Ok, Category::Events, message);
    }

    /// The variable of a value reference, checked against the expected type.
    pub fn variable(&self, vr: u32, expected: TypeKind) -> CallResult<&'static VarSpec> {
        let spec = M::VARIABLES
            .get(vr as usize)
            .filter(|s| s.vr == vr)
            .ok_or_else(|| Failure::error(format!("unknown value reference {vr}")))?;
        if spec.ty.kind() != expected {
            return Err(Failure::error(format!(
                "variable \"{}\" (value reference {vr}) is of type {}, not {}",
                spec.name,
                spec.ty.name(),
                expected.name()
            )));
        }
        Ok(spec)
    }

    /// Whether the standard allows setting `spec` in the current state (FMI 2.0 sections 3.2.3
    /// and 4.2.4): before and during initialization anything with a start value that is not a
    /// constant; afterwards inputs and tunable parameters; in continuous-time mode only
    /// continuous inputs.
    pub fn check_settable(&self, spec: &VarSpec) -> CallResult {
        if Self::settable_in(spec, self.state) {
            Ok(())
        } else {
            Err(Failure::error(format!(
                "variable \"{}\" (causality {}, variability {}) cannot be set in state {}",
                spec.name,
                spec.causality.as_str(),
                spec.variability.as_str(),
                self.state.name()
            )))
        }
    }

    /// Whether `spec` may be set in `state` (see [`Self::check_settable`]).
    fn settable_in(spec: &VarSpec, state: State) -> bool {
        match state {
            // The common case first: inputs between steps.
            State::StepComplete | State::EventMode => {
                spec.causality == Causality::Input
                    || (spec.causality == Causality::Parameter
                        && spec.variability == Variability::Tunable)
            }
            // Instantiated: anything with initial exact or approx; Initialization Mode: initial
            // exact or inputs (FMI 2.0 table footnotes 1 and 3).
            State::Instantiated => {
                spec.variability != Variability::Constant
                    && matches!(
                        spec.effective_initial(),
                        Some(crate::vars::Initial::Exact | crate::vars::Initial::Approx)
                    )
            }
            State::InitializationMode => {
                spec.variability != Variability::Constant
                    && (spec.causality == Causality::Input
                        || spec.effective_initial() == Some(crate::vars::Initial::Exact))
            }
            // Continuous inputs, and continuous-time states (footnote 5, as clarified in 2.0.1).
            State::ContinuousTimeMode => {
                spec.variability == Variability::Continuous
                    && (spec.causality == Causality::Input
                        || M::VARIABLES
                            .iter()
                            .any(|d| d.derivative_of == Some(spec.name)))
            }
            _ => false,
        }
    }

    /// The number of continuous states.
    pub fn n_states(&self) -> usize {
        M::INFO.number_of_continuous_states
    }
}
