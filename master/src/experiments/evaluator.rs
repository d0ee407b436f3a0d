//! Evaluating a controller setting by one closed-loop co-simulation, from any thread: each
//! worker thread keeps its own [`Runner`] (rust-fmi instances are not `Send`) and resets it
//! between runs, so results do not depend on which thread ran them.

use std::cell::RefCell;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::error::{Error, Result};
use crate::objectives::{self, ItaeAccumulator, ObjectiveColumns, Objectives};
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

/// Evaluates settings of the paper's system.
pub struct Evaluator {
    system: Arc<System>,
    columns: ObjectiveColumns,
    /// Stop a run as soon as its running ITAE exceeds this (the paper's f1 <= 10).
    pub early_stop_f1: Option<f64>,
    /// What happened so far.
    pub counters: Counters,
}

thread_local! {
    static RUNNERS: RefCell<Vec<(usize, Runner)>> = const { RefCell::new(Vec::new()) };
}

impl Evaluator {
    /// An evaluator of `system`, which must record q_i, q_ref_i and tau_i.
    pub fn new(system: Arc<System>, early_stop_f1: Option<f64>) -> Result<Self> {
        let mut columns = vec!["time".to_string()];
        columns.extend(system.columns().iter().cloned());
        let columns = ObjectiveColumns::find(&columns).ok_or_else(|| {
            Error::config(
                &system.config().origin.label,
                "the system must record q_i, q_ref_i and tau_i (i = 1..3)",
            )
        })?;
        Ok(Evaluator {
            system,
            columns,
            early_stop_f1,
            counters: Counters::default(),
        })
    }

    /// The system.
    pub fn system(&self) -> &Arc<System> {
        &self.system
    }

    /// A parameter handle of the system.
    pub fn parameter(&self, path: &str) -> Result<ParamHandle> {
        self.system.parameter(path)
    }

    /// Runs `f` with this thread's runner of the system (created on first use).
    fn with_runner<T>(&self, f: impl FnOnce(&mut Runner) -> T) -> Result<T> {
        let key = Arc::as_ptr(&self.system) as usize;
        RUNNERS.with(|cell| {
            let mut runners = cell.borrow_mut();
            if !runners.iter().any(|(k, _)| *k == key) {
                runners.push((key, Runner::new(Arc::clone(&self.system))?));
            }
            let (_, runner) = runners
                .iter_mut()
                .find(|(k, _)| *k == key)
                .expect("just inserted");
            Ok(f(runner))
        })
    }

    /// The full recorded run of `settings` (no early stop).
    pub fn simulate(&self, settings: &[(ParamHandle, ParamValue)]) -> Result<RunResult> {
        self.with_runner(|r| r.run(settings, &mut |_, _| StepControl::Continue))
    }

    /// Evaluates `settings`: objectives of the run, early stop when the ITAE limit is passed.
    pub fn evaluate(&self, settings: &[(ParamHandle, ParamValue)]) -> Outcome {
        let c = self.columns;
        let limit = self.early_stop_f1;
        let total_rows = self.system.config().n_steps() + 1;
        let run = self.with_runner(|r| {
            let mut itae = ItaeAccumulator::default();
            r.run(settings, &mut |_, row| {
                if let Some(limit) = limit {
                    let e: f64 = (0..3).map(|i| (row[c.q_ref[i]] - row[c.q[i]]).abs()).sum();
                    itae.push(row[0], e);
                    if itae.value > limit {
                        return StepControl::Stop;
                    }
                }
                StepControl::Continue
            })
        });
        self.counters.evaluations.fetch_add(1, Ordering::Relaxed);
        let run = match run {
            Ok(run) => run,
            Err(e) => {
                self.counters.failures.fetch_add(1, Ordering::Relaxed);
                return Outcome {
                    objectives: Objectives {
                        f1: f64::INFINITY,
                        f2: f64::INFINITY,
                        rmse: [f64::INFINITY; 3],
                        rows: 0,
                    },
                    complete: false,
                    stopped_early: false,
                    failure: Some(e.to_string()),
                    fraction: 0.0,
                    max_abs_error: f64::INFINITY,
                };
            }
        };
        let objectives = objectives::compute(&run, &c);
        let max_abs_error = objectives::max_error_after(&run, &c, f64::NEG_INFINITY);
        self.counters
            .steps
            .fetch_add(run.n_rows(), Ordering::Relaxed);
        if run.stopped_by_observer {
            self.counters.early_stops.fetch_add(1, Ordering::Relaxed);
        }
        if run.error.is_some() {
            self.counters.failures.fetch_add(1, Ordering::Relaxed);
        }
        Outcome {
            objectives,
            complete: run.complete,
            stopped_early: run.stopped_by_observer,
            failure: run.error.as_ref().map(|e| e.to_string()),
            fraction: run.n_rows() as f64 / total_rows as f64,
            max_abs_error,
        }
    }
}
