//! The faulty pass-through. `fmi2DoStep` number `k` (counted from 0 after initialization)
//! fires the chosen fault when `k >= fault_step` and `|u| >= threshold`: the status faults
//! return `fmi2Error` or `fmi2Discard` from that step; the NaN fault makes `y` NaN from then on
//! (the layer refuses to hand out a non-finite value, so the importer's `fmi2GetReal` gets
//! `fmi2Error`); the sleep fault blocks the step for `sleep_seconds`; abort and segfault end
//! the process (SIGABRT, SIGSEGV).

use fmi2_export::{Fmi2Model, ModelError, ModelInfo, ModelResult, VarSpec};
use serde::{Deserialize, Serialize};

use crate::vars::Vr;

/// What the FMU does when its fault fires.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Fault {
    /// Pass through forever.
    None,
    /// `fmi2DoStep` returns `fmi2Error`.
    Error,
    /// `fmi2DoStep` returns `fmi2Discard`.
    Discard,
    /// `y` becomes NaN.
    NanOutput,
    /// `fmi2DoStep` sleeps `sleep_seconds`.
    Sleep,
    /// `std::process::abort()`.
    Abort,
    /// A segmentation fault.
    Segfault,
}

impl Fault {
    /// The fault of the `fault` parameter's value.
    pub fn from_code(code: i32) -> Option<Fault> {
        Some(match code {
            0 => Fault::None,
            1 => Fault::Error,
            2 => Fault::Discard,
            3 => Fault::NanOutput,
            4 => Fault::Sleep,
            5 => Fault::Abort,
            6 => Fault::Segfault,
            _ => return None,
        })
    }

    /// The parameter value of this fault.
    pub fn code(self) -> i32 {
        self as i32
    }
}

/// The faulty FMU's model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Faulty {
    pub(crate) u: f64,
    pub(crate) fault: Fault,
    pub(crate) fault_step: i32,
    pub(crate) threshold: f64,
    pub(crate) sleep_seconds: f64,
    /// `fmi2DoStep` calls since initialization.
    steps: i64,
    /// The NaN fault has fired.
    pub(crate) nan: bool,
}

fn err(message: impl Into<String>) -> ModelError {
    ModelError::error(message)
}

impl Fmi2Model for Faulty {
    const INFO: ModelInfo = ModelInfo {
        model_name: "faulty",
        model_identifier: "faulty",
        description: "Test-only pass-through y = u that returns fmi2Error or fmi2Discard, \
                      outputs NaN, sleeps, aborts or segfaults at a chosen step",
        author: "it2flc-delta project (test support)",
        version: env!("CARGO_PKG_VERSION"),
        co_simulation: true,
        model_exchange: false,
        number_of_continuous_states: 0,
        can_handle_variable_communication_step_size: true,
        default_experiment: (0.0, 4.0, 0.001),
    };
    const VARIABLES: &'static [VarSpec] = Vr::VARIABLES;

    fn instantiate() -> Self {
        Faulty {
            u: 0.0,
            fault: Fault::None,
            fault_step: 0,
            threshold: 0.0,
            sleep_seconds: 60.0,
            steps: 0,
            nan: false,
        }
    }

    fmi2_export::variable_hooks!(Vr);

    fn exit_initialization(&mut self) -> ModelResult {
        if !(self.sleep_seconds >= 0.0 && self.sleep_seconds.is_finite()) {
            return Err(err(format!(
                "sleep_seconds = {}: must be finite and not negative",
                self.sleep_seconds
            )));
        }
        self.steps = 0;
        self.nan = false;
        Ok(())
    }

    fn do_step(&mut self, t: f64, _h: f64) -> ModelResult {
        let k = self.steps;
        self.steps += 1;
        if k < i64::from(self.fault_step) || self.u.abs() < self.threshold {
            return Ok(());
        }
        let at = format!("injected fault at step {k} (t = {t:?} s, u = {:?})", self.u);
        match self.fault {
            Fault::None => Ok(()),
            Fault::Error => Err(ModelError::error(at)),
            Fault::Discard => Err(ModelError::discard(at)),
            Fault::NanOutput => {
                self.nan = true;
                Ok(())
            }
            Fault::Sleep => {
                std::thread::sleep(std::time::Duration::from_secs_f64(self.sleep_seconds));
                Ok(())
            }
            Fault::Abort => std::process::abort(),
            Fault::Segfault => fmi2_export::crash_with_segfault_for_tests(),
        }
    }
}
