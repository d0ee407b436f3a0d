//! The paper's method (docs/model.md 3) and the tuning of any problem file, as pure steps over
//! the co-simulation core: each takes its settings and an [`Evaluator`] (closed loops on one
//! system) and returns its result; progress goes through [`Progress`] and Ctrl-C through the
//! cancel flag of a [`Context`]. No experiment names, reads or writes a file: `crate::artifacts`
//! does, and the command line (`master`) joins the two.
//! - [`sweep`]: step 1, the blurring degree alpha from 0 to 1 and Ku for each (docs/model.md
//!   3.3);
//! - [`tune`]: step 2, NSGA-II over [Kp, Kd, Ki, Ka] with f1 <= 10, f2 <= 20; usable points
//!   and the compromise among them (3.4, 3.5);
//! - [`baseline`]: the PSO-tuned PID on f1 (the type-1 FLC is [`tune`] at alpha = 0);
//! - [`robustness`]: the reported controllers in the scenarios of 3.7, without re-tuning;
//! - [`problem_tune`], [`problem_robustness`]: the same for a problem file (docs/problems.md);
//! - [`score`], [`batch`], [`asktell`], [`scenarios`]: how candidates are scored, and step 2
//!   beyond one machine and over scenarios (`master evaluate`, `ask`, `tell`, `--scenarios`;
//!   docs/scale-out.md).

pub mod asktell;
pub mod baseline;
pub mod batch;
pub mod evaluator;
pub mod problem_robustness;
pub mod problem_tune;
pub mod robustness;
pub mod scenarios;
pub mod score;
pub mod sweep;
pub mod tune;

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use crate::error::{Error, Result};
use crate::paper;
use cosim::runner::{ParamHandle, ParamValue};

pub use evaluator::{Evaluator, Outcome};

/// The median of `v` (NaN when `v` is empty), as the reports and benchmarks print it.
pub fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// How an experiment reports its progress (the command line draws a bar).
pub trait Progress: Sync {
    /// A phase of `len` steps begins.
    fn start(&self, len: u64, what: &str);
    /// `n` steps are done.
    fn inc(&self, n: u64);
    /// The phase is over.
    fn finish(&self);
}

/// No progress report.
pub struct Silent;

impl Progress for Silent {
    fn start(&self, _: u64, _: &str) {}
    fn inc(&self, _: u64) {}
    fn finish(&self) {}
}

/// What a long experiment is given besides its inputs: where it reports progress, and the
/// flag that stops it at the next checkpoint (set by Ctrl-C).
#[derive(Clone)]
pub struct Context {
    /// Progress of the experiment's phases.
    pub progress: Arc<dyn Progress + Send>,
    /// Set to stop.
    pub cancel: Arc<AtomicBool>,
}

impl Context {
    /// No progress report, never cancelled (tests, benchmarks).
    pub fn silent() -> Self {
        Context {
            progress: Arc::new(Silent),
            cancel: Arc::new(AtomicBool::new(false)),
        }
    }
}

/// The controller's parameters by their FMU names, resolved once. The scaling factors and Ku
/// are required; the mode, alpha and the plain PID's gains only where the controller has them:
/// a `.fis` controller (`master fis --pid-type`, docs/fis.md 9.5) has no blurring degree and no
/// PID mode, and the experiments that need them say so.
#[derive(Clone, Copy, Debug)]
pub struct ControllerHandles {
    /// mode (0 fuzzy PID-type, 1 plain PID), if the controller has one
    pub mode: Option<ParamHandle>,
    /// alpha, if the controller has a blurring degree
    pub alpha: Option<ParamHandle>,
    /// Ku
    pub ku: ParamHandle,
    /// Kp
    pub kp: ParamHandle,
    /// Kd
    pub kd: ParamHandle,
    /// Ki
    pub ki: ParamHandle,
    /// Ka
    pub ka: ParamHandle,
    /// pid_Kp, pid_Ki, pid_Kd, if the controller has a plain PID mode
    pub pid: Option<[ParamHandle; 3]>,
}

impl ControllerHandles {
    /// Resolves the handles in the evaluator's system (FMU `controller`). The experiments set
    /// these parameters for every run, so a value the system gives them (its parameters, a
    /// `--set`, a scenario's `set`) would be silently overridden: it is refused, naming it.
    pub fn new(e: &Evaluator) -> Result<Self> {
        let config = e.system().config();
        let path = |n: &str| format!("{}.{n}", paper::CONTROLLER);
        let p = |n: &str| {
            let fixed = config
                .fmu
                .iter()
                .any(|f| f.name == paper::CONTROLLER && f.parameters.contains_key(n));
            if fixed {
                return Err(Error::config(
                    &config.origin.label,
                    format!(
                        "controller.{n} is given a value (--set, the system's parameters or a \
                         scenario's set), but this experiment sets it for every run (the \
                         candidate's gains; alpha and Ku by --alpha and --ku): remove it"
                    ),
                ));
            }
            e.parameter(&path(n))
        };
        // A parameter the controller may lack: absent is `None`, present is resolved as above.
        let optional = |n: &str| match e.system().variable(&path(n)) {
            Ok(_) => p(n).map(Some),
            Err(_) => Ok(None),
        };
        let [kp, kd, ki, ka] = paper::GAINS;
        let [pid_kp, pid_ki, pid_kd] = paper::CONTROLLER_PID_GAINS;
        let pid = match (optional(pid_kp)?, optional(pid_ki)?, optional(pid_kd)?) {
            (Some(a), Some(b), Some(c)) => Some([a, b, c]),
            _ => None,
        };
        Ok(ControllerHandles {
            mode: optional(paper::CONTROLLER_MODE)?,
            alpha: optional(paper::CONTROLLER_ALPHA)?,
            ku: p(paper::CONTROLLER_KU)?,
            kp: p(kp)?,
            kd: p(kd)?,
            ki: p(ki)?,
            ka: p(ka)?,
            pid,
        })
    }

    /// The handles of a controller with a blurring degree (step 1 sweeps it): an error names
    /// the controller that has none.
    pub fn with_alpha(e: &Evaluator) -> Result<Self> {
        let h = Self::new(e)?;
        if h.alpha.is_none() {
            return Err(Error::config(
                "controller",
                "the controller FMU has no parameter alpha (a .fis controller, docs/fis.md \
                 9.5): the blurring degree does not apply to it, so step 1 (the sweep over \
                 alpha) is refused; tune it at a Ku with `master tune --controller FMU --ku K`",
            ));
        }
        Ok(h)
    }

    /// Whether a blurring degree `alpha` fits this controller: one is required where the
    /// controller has the parameter, and refused where it has none (a `.fis` controller's sets
    /// are those of its file).
    pub fn check_alpha(&self, alpha: Option<f64>) -> Result<()> {
        match (self.alpha, alpha) {
            (Some(_), Some(_)) | (None, None) => Ok(()),
            (Some(_), None) => Err(Error::config(
                "alpha",
                "the controller has a blurring degree alpha, but none was given",
            )),
            (None, Some(a)) => Err(Error::config(
                "alpha",
                format!(
                    "alpha = {a} was given, but the controller FMU has no parameter alpha (a \
                     .fis controller, docs/fis.md 9.5): its sets are those of its file"
                ),
            )),
        }
    }

    /// The fuzzy PID-type settings `alpha, Ku, [Kp, Kd, Ki, Ka]` (the mode where the controller
    /// has one; alpha where given, which [`Self::check_alpha`] matches to the controller).
    pub fn fuzzy(
        &self,
        alpha: Option<f64>,
        ku: f64,
        x: [f64; 4],
    ) -> Vec<(ParamHandle, ParamValue)> {
        let mut out = Vec::with_capacity(7);
        if let Some(mode) = self.mode {
            out.push((mode, ParamValue::Integer(0)));
        }
        if let (Some(a), Some(alpha)) = (self.alpha, alpha) {
            out.push((a, ParamValue::Real(alpha)));
        }
        out.extend([
            (self.ku, ParamValue::Real(ku)),
            (self.kp, ParamValue::Real(x[0])),
            (self.kd, ParamValue::Real(x[1])),
            (self.ki, ParamValue::Real(x[2])),
            (self.ka, ParamValue::Real(x[3])),
        ]);
        out
    }

    /// The plain PID settings `[Kp, Ki, Kd]`: an error when the controller has no PID mode.
    pub fn pid(&self, x: [f64; 3]) -> Result<Vec<(ParamHandle, ParamValue)>> {
        Ok(self.pid_mode()?.settings(x))
    }

    /// The controller's plain PID mode: an error when it has none.
    pub fn pid_mode(&self) -> Result<PidMode> {
        match (self.mode, self.pid) {
            (Some(mode), Some(gains)) => Ok(PidMode { mode, gains }),
            _ => Err(Error::config(
                "controller",
                "the controller FMU has no plain PID mode (mode, pid_Kp, pid_Ki, pid_Kd): the PID \
                 baseline runs on the project's controller FMU",
            )),
        }
    }
}

/// The plain PID mode of a controller: its mode and gain parameters.
#[derive(Clone, Copy, Debug)]
pub struct PidMode {
    mode: ParamHandle,
    gains: [ParamHandle; 3],
}

impl PidMode {
    /// The settings of the gains `[Kp, Ki, Kd]`.
    pub fn settings(&self, x: [f64; 3]) -> Vec<(ParamHandle, ParamValue)> {
        let [kp, ki, kd] = self.gains;
        vec![
            (self.mode, ParamValue::Integer(1)),
            (kp, ParamValue::Real(x[0])),
            (ki, ParamValue::Real(x[1])),
            (kd, ParamValue::Real(x[2])),
        ]
    }
}
