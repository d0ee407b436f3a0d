//! Evaluating a controller setting by one closed-loop co-simulation, from any thread: each
//! worker thread keeps its own [`Runner`] (rust-fmi instances are not `Send`) and resets it
//! between runs, so results do not depend on which thread ran them. Under the isolation policy
//! ([`crate::isolate`]) the runs go to worker processes instead, with the same results.

use std::cell::RefCell;
use std::sync::Arc;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::error::{Error, Result};
use crate::isolate::{self, Isolation};
use crate::objectives::{self, ObjectiveColumns, Objectives};
use crate::problem::{Measured, Problem, Resolved, StopRule, recorded_column};
use cosim::runner::{ParamHandle, ParamValue, RunResult, Runner, StepControl, System};

/// One evaluation's outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Objectives of the rows simulated (the whole run if `complete`).
    pub objectives: Objectives,
    /// The run reached the stop time.
    pub complete: bool,
    /// Stopped because the running ITAE passed the early-stop limit.
    pub stopped_early: bool,
    /// Why the simulation failed (FMU error: left the workspace, diverged, ...).
    pub failure: Option<String>,
    /// Share of the communication points simulated, in [0, 1].
    pub fraction: f64,
    /// Largest |e_i,k| over the joints and the rows simulated (rad; docs/model.md 3.5).
    pub max_abs_error: f64,
}

/// Counts of what happened, for progress reports and benchmarks.
#[derive(Debug, Default)]
pub struct Counters {
    /// Evaluations.
    pub evaluations: AtomicUsize,
    /// Runs stopped by the ITAE limit.
    pub early_stops: AtomicUsize,
    /// Runs that failed.
    pub failures: AtomicUsize,
    /// Communication steps simulated in all (rows - 1 per run).
    pub steps: AtomicUsize,
}

/// Evaluates settings of a system: the paper's objectives ([`Evaluator::evaluate`], for a
/// system that records q_i, q_ref_i and tau_i) or a problem's ([`Evaluator::evaluate_problem`]).
pub struct Evaluator {
    system: Arc<System>,
    /// The system of the runs [`Evaluator::evaluate`] scores: for the paper's objectives in
    /// this process, `system` recording only the nine columns they read (q_i, q_ref_i,
    /// tau_i); else `system` itself.
    scoring: Arc<System>,
    /// The paper's columns in the runs of `scoring`, if it records them.
    columns: Option<ObjectiveColumns>,
    /// A problem evaluator's criteria on the columns of `scoring`'s runs.
    resolved: Option<Resolved>,
    /// The paper's f1 early-stop limit, if the early stop is the paper's (for run identities).
    pub early_stop_f1: Option<f64>,
    /// Stop a run as soon as this rule says so (the paper's: running ITAE above f1 <= 10).
    early_stop: Option<StopRule>,
    /// What happened so far.
    pub counters: Counters,
    /// Worker processes instead of this process's runners (see [`crate::isolate`]).
    isolation: Option<Isolation>,
    /// Failure messages not yet taken, by kind: (kind, count, first examples).
    failures: Mutex<Vec<FailureReason>>,
}

/// Failures of one kind (the message without time, step and logged lines).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FailureReason {
    /// What kind of failure ([`isolate::failure_kind`]).
    pub reason: String,
    /// How many runs failed so.
    pub count: usize,
    /// The first few of them: the settings' values and the whole message.
    pub examples: Vec<(Vec<f64>, String)>,
}

/// Examples kept per failure kind.
const FAILURE_EXAMPLES: usize = 3;

/// The failures of several evaluators, by kind: counts added, the first examples kept.
pub fn merge_failure_reasons(
    lists: impl IntoIterator<Item = Vec<FailureReason>>,
) -> Vec<FailureReason> {
    let mut out: Vec<FailureReason> = Vec::new();
    for r in lists.into_iter().flatten() {
        match out.iter_mut().find(|o| o.reason == r.reason) {
            Some(o) => {
                o.count += r.count;
                let room = FAILURE_EXAMPLES.saturating_sub(o.examples.len());
                o.examples.extend(r.examples.into_iter().take(room));
            }
            None => out.push(r),
        }
    }
    out
}

thread_local! {
    static RUNNERS: RefCell<Vec<(usize, Runner)>> = const { RefCell::new(Vec::new()) };
}

impl Evaluator {
    /// An evaluator of the paper's objectives on `system`, which must record q_i, q_ref_i and
    /// tau_i, stopping a run once its running ITAE passes `early_stop_f1`.
    pub fn new(system: Arc<System>, early_stop_f1: Option<f64>) -> Result<Self> {
        if ObjectiveColumns::find(&system.run_columns()).is_none() {
            return Err(Error::config(
                &system.config().origin.label,
                "the system must record q_i, q_ref_i and tau_i (i = 1..3)",
            ));
        }
        let isolation = isolate::for_system(&system)?;
        let scoring = scoring_system(&system, &isolation, &ObjectiveColumns::NAMES)?;
        let columns = ObjectiveColumns::find(&scoring.run_columns())
            .expect("the scoring system records the objectives' columns");
        let pairs: Vec<(usize, usize)> = (0..3).map(|i| (columns.q[i], columns.q_ref[i])).collect();
        let early_stop = early_stop_f1.map(|limit| StopRule::itae_of_columns(&pairs, limit));
        Ok(Evaluator {
            isolation,
            system,
            scoring,
            columns: Some(columns),
            resolved: None,
            early_stop_f1,
            early_stop,
            counters: Counters::default(),
            failures: Mutex::new(Vec::new()),
        })
    }

    /// An evaluator of `problem` on `system` ([`Evaluator::evaluate_problem`]), a system that
    /// records the problem's signals ([`Problem::prepare`]), with the problem's early-stop
    /// rule when `early_stop`. In this process its runs record only the columns the criteria
    /// read (`system` itself runs for [`Evaluator::simulate`]).
    pub fn for_problem(system: Arc<System>, problem: &Problem, early_stop: bool) -> Result<Self> {
        let isolation = isolate::for_system(&system)?;
        let names = problem
            .recorded_variables()
            .iter()
            .map(|v| {
                recorded_column(system.config(), v).ok_or_else(|| {
                    Error::config(&problem.origin, format!("\"{v}\" is not recorded"))
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let scoring = scoring_system(&system, &isolation, &names)?;
        // Resolved on the scoring system's own columns, so the stop rule reads none past them.
        let resolved = problem.resolve(&scoring)?;
        let early_stop = if early_stop {
            resolved.stop_rule(problem)
        } else {
            None
        };
        Ok(Evaluator {
            isolation,
            columns: ObjectiveColumns::find(&scoring.run_columns()),
            resolved: Some(resolved),
            scoring,
            system,
            early_stop_f1: None,
            early_stop,
            counters: Counters::default(),
            failures: Mutex::new(Vec::new()),
        })
    }

    /// The system.
    pub fn system(&self) -> &Arc<System> {
        &self.system
    }

    /// The system as TOML, with every `--set` and `--algorithm` applied: the text that run
    /// identities, sweeps and problem fingerprints compare to tell one loop from another.
    pub fn system_text(&self) -> String {
        toml::to_string(self.system.config()).unwrap_or_default()
    }

    /// A parameter handle of the system.
    pub fn parameter(&self, path: &str) -> Result<ParamHandle> {
        self.system.parameter(path)
    }

    /// Runs `f` with this thread's runner of `system` (created on first use).
    fn with_runner<T>(&self, system: &Arc<System>, f: impl FnOnce(&mut Runner) -> T) -> Result<T> {
        let key = Arc::as_ptr(system) as usize;
        RUNNERS.with(|cell| {
            let mut runners = cell.borrow_mut();
            if !runners.iter().any(|(k, _)| *k == key) {
                runners.push((key, Runner::new(Arc::clone(system))?));
            }
            let (_, runner) = runners
                .iter_mut()
                .find(|(k, _)| *k == key)
                .expect("just inserted");
            Ok(f(runner))
        })
    }

    /// Whether runs go to worker processes.
    pub fn is_isolated(&self) -> bool {
        self.isolation.is_some()
    }

    /// Takes the failures recorded since the last call, by kind.
    pub fn take_failure_reasons(&self) -> Vec<FailureReason> {
        self.failures
            .lock()
            .map(|mut f| std::mem::take(&mut *f))
            .unwrap_or_default()
    }

    fn record_failure(&self, settings: &[(ParamHandle, ParamValue)], message: &str) {
        let values = settings
            .iter()
            .map(|(_, v)| match *v {
                ParamValue::Real(x) => x,
                ParamValue::Integer(i) => f64::from(i),
                ParamValue::Boolean(b) => f64::from(u8::from(b)),
            })
            .collect();
        let kind = isolate::failure_kind(message);
        if let Ok(mut list) = self.failures.lock() {
            let at = match list.iter().position(|r| r.reason == kind) {
                Some(i) => i,
                None => {
                    list.push(FailureReason {
                        reason: kind,
                        count: 0,
                        examples: Vec::new(),
                    });
                    list.len() - 1
                }
            };
            let r = &mut list[at];
            r.count += 1;
            if r.examples.len() < FAILURE_EXAMPLES {
                r.examples.push((values, message.to_string()));
            }
        }
    }

    /// One run of `settings` on `system` (this evaluator's `system` or `scoring`), in process
    /// or in a worker, with the early stop `stop`.
    fn run(
        &self,
        system: &Arc<System>,
        settings: &[(ParamHandle, ParamValue)],
        stop: Option<&StopRule>,
    ) -> Result<RunResult> {
        if let Some(isolation) = &self.isolation {
            return isolation.run(settings, stop);
        }
        self.with_runner(system, |r| match stop {
            Some(rule) => r.run(settings, &mut rule.observer()),
            None => r.run(settings, &mut |_, _| StepControl::Continue),
        })
    }

    /// The full recorded run of `settings` (no early stop).
    pub fn simulate(&self, settings: &[(ParamHandle, ParamValue)]) -> Result<RunResult> {
        self.run(&self.system, settings, None)
    }

    /// One counted evaluation run of `settings` on `system` with the evaluator's early stop:
    /// the run (or `None` if it could not be made), why it failed if it did (an error, or an
    /// FMU that ended it early), and the share of the communication points simulated.
    fn counted_run(
        &self,
        system: &Arc<System>,
        settings: &[(ParamHandle, ParamValue)],
    ) -> (Option<RunResult>, Option<String>, f64) {
        let total_rows = system.config().n_steps() + 1;
        let run = self.run(system, settings, self.early_stop.as_ref());
        self.counters.evaluations.fetch_add(1, Ordering::Relaxed);
        let (run, failure) = match run {
            Err(e) => (None, Some(e.to_string())),
            Ok(run) => {
                self.counters
                    .steps
                    .fetch_add(run.n_rows(), Ordering::Relaxed);
                if run.stopped_by_observer {
                    self.counters.early_stops.fetch_add(1, Ordering::Relaxed);
                }
                let failure = run
                    .error
                    .as_ref()
                    .map(|e| e.to_string())
                    .or_else(|| run.terminated_by.as_ref().map(ended_early));
                (Some(run), failure)
            }
        };
        if let Some(e) = &failure {
            self.counters.failures.fetch_add(1, Ordering::Relaxed);
            self.record_failure(settings, e);
        }
        let fraction = run
            .as_ref()
            .map_or(0.0, |r| r.n_rows() as f64 / total_rows as f64);
        (run, failure, fraction)
    }

    /// Evaluates `settings`: objectives of the run, early stop when the ITAE limit is passed.
    pub fn evaluate(&self, settings: &[(ParamHandle, ParamValue)]) -> Outcome {
        let failed = |why: String| Outcome {
            objectives: Objectives {
                f1: f64::INFINITY,
                f2: f64::INFINITY,
                rmse: [f64::INFINITY; 3],
                rows: 0,
            },
            complete: false,
            stopped_early: false,
            failure: Some(why),
            fraction: 0.0,
            max_abs_error: f64::INFINITY,
        };
        let Some(c) = self.columns else {
            return failed("the system does not record q_i, q_ref_i and tau_i (i = 1..3)".into());
        };
        let (run, failure, fraction) = self.counted_run(&self.scoring, settings);
        let Some(run) = run else {
            return failed(failure.unwrap_or_default());
        };
        let (objectives, max_abs_error) = objectives::compute_with_max_error(&run, &c);
        Outcome {
            objectives,
            complete: run.complete,
            stopped_early: run.stopped_by_observer,
            failure,
            fraction,
            max_abs_error,
        }
    }

    /// Evaluates `settings` on the evaluator's problem ([`Evaluator::for_problem`]): its
    /// criteria on the rows the run recorded (`None` if the run failed), with the evaluator's
    /// early stop. An evaluator of the paper's objectives has no problem: the outcome is a
    /// failure that says so.
    pub fn evaluate_problem(&self, settings: &[(ParamHandle, ParamValue)]) -> ProblemOutcome {
        let Some(resolved) = &self.resolved else {
            return ProblemOutcome {
                measured: None,
                stopped_early: false,
                failure: Some("this evaluator scores the paper's objectives, not a problem".into()),
                fraction: 0.0,
                rows: 0,
            };
        };
        let (run, failure, fraction) = self.counted_run(&self.scoring, settings);
        ProblemOutcome {
            measured: run
                .as_ref()
                .filter(|_| failure.is_none())
                .map(|r| resolved.measure(r)),
            stopped_early: run.as_ref().is_some_and(|r| r.stopped_by_observer),
            failure,
            fraction,
            rows: run.as_ref().map_or(0, RunResult::n_rows),
        }
    }
}

/// The system of an evaluator's scoring runs: `system` recording only `columns`, or `system`
/// itself when the runs go to worker processes (a worker runs the system it was given).
fn scoring_system(
    system: &Arc<System>,
    isolation: &Option<Isolation>,
    columns: &[&str],
) -> Result<Arc<System>> {
    Ok(match isolation {
        Some(_) => Arc::clone(system),
        None => Arc::new(system.recording(columns)?),
    })
}

/// The failure of a run that an FMU ended before the stop time: measures of a shorter run are
/// no score beside those of whole runs.
fn ended_early((fmu, t): &(String, f64)) -> String {
    format!(
        "the FMU {fmu} asked to end the simulation at t = {t} s (fmi2Terminated), before the stop time"
    )
}

/// One evaluation of a problem's criteria.
#[derive(Clone, Debug, PartialEq)]
pub struct ProblemOutcome {
    /// The criteria on the rows recorded; `None` if the run failed.
    pub measured: Option<Measured>,
    /// Stopped by the early-stop rule.
    pub stopped_early: bool,
    /// Why the simulation failed.
    pub failure: Option<String>,
    /// Share of the communication points simulated, in [0, 1].
    pub fraction: f64,
    /// Rows recorded.
    pub rows: usize,
}
