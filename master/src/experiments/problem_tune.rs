//! NSGA-II over the decision variables of a problem file (docs/problems.md), on any system:
//! each candidate is one closed loop (or fails), scored by the problem's measures and bounds.
//! Pure: it returns the front and the full runs of its chosen points; `crate::artifacts`
//! writes them.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::Progress;
use super::evaluator::{Evaluator, FailureReason};
use super::score::{Scored, Statistics, Status};
use crate::error::{Error, Result};
use crate::problem::{Measured, Problem};
use cosim::runner::{ParamHandle, ParamValue, RunResult};

/// The name of the chosen point that is best in the objective `objective` (its response files
/// and its entry in the summary).
pub fn best_name(objective: &str) -> String {
    format!("min_{objective}")
}

/// The name of the chosen compromise point.
pub const COMPROMISE: &str = "compromise";

/// The names a problem's chosen points may have, in order: each objective's best, then the
/// compromise (which a tuning of one objective has not).
pub fn chosen_names(problem: &Problem) -> Vec<String> {
    let mut names: Vec<String> = problem
        .objectives
        .iter()
        .map(|o| best_name(&o.name))
        .collect();
    names.push(COMPROMISE.into());
    names
}

/// The NSGA-II settings of a tuning.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// File-name prefix of the results.
    pub label: String,
    /// Population.
    pub pop: usize,
    /// Generations.
    pub generations: usize,
    /// Seed.
    pub seed: u64,
}

/// A problem's fitness on one system: the candidate's parameter values set on top of `fixed`.
pub struct Fitness<'a> {
    problem: &'a Problem,
    evaluator: &'a Evaluator,
    handles: Vec<ParamHandle>,
    fixed: Vec<(ParamHandle, ParamValue)>,
}

impl<'a> Fitness<'a> {
    /// The fitness of `problem` scored by `evaluator` (an [`Evaluator::for_problem`] of the
    /// same problem), with parameters `fixed` set in every run before the candidate's.
    pub fn new(
        problem: &'a Problem,
        evaluator: &'a Evaluator,
        fixed: Vec<(ParamHandle, ParamValue)>,
    ) -> Result<Self> {
        let handles = problem
            .variables
            .iter()
            .map(|v| evaluator.parameter(&v.var))
            .collect::<Result<Vec<_>>>()?;
        Ok(Fitness {
            problem,
            evaluator,
            handles,
            fixed,
        })
    }

    /// The parameter settings of search-space point `s` (ln of the value on a log scale).
    pub fn settings(&self, s: &[f64]) -> Vec<(ParamHandle, ParamValue)> {
        self.settings_of_values(&self.values(s))
    }

    /// The parameter settings of the parameter values `x`.
    pub fn settings_of_values(&self, x: &[f64]) -> Vec<(ParamHandle, ParamValue)> {
        let mut out = self.fixed.clone();
        out.extend(
            self.handles
                .iter()
                .zip(x)
                .map(|(h, &v)| (*h, ParamValue::Real(v))),
        );
        out
    }

    /// The parameter values of search-space point `s`.
    pub fn values(&self, s: &[f64]) -> Vec<f64> {
        self.problem
            .variables
            .iter()
            .zip(s)
            .map(|(v, &si)| v.value(si))
            .collect()
    }

    /// Scores search-space point `s` by one closed loop.
    pub fn score(&self, s: &[f64]) -> Scored {
        self.score_values(&self.values(s))
    }

    /// Scores the parameter values `x` by one closed loop.
    pub fn score_values(&self, x: &[f64]) -> Scored {
        let o = self.evaluator.evaluate_problem(&self.settings_of_values(x));
        let evaluation = self
            .problem
            .evaluation(o.measured.as_ref(), o.fraction, o.stopped_early);
        let failed = o.failure.is_some() || !o.measured.as_ref().is_some_and(Measured::is_finite);
        Scored {
            evaluation,
            status: if failed {
                Status::Failed
            } else if o.stopped_early {
                Status::StoppedEarly
            } else {
                Status::Ok
            },
            message: match (&o.failure, failed) {
                (Some(why), _) => Some(why.clone()),
                (None, true) => Some("non-finite objectives".into()),
                (None, false) => None,
            },
            statistics: Statistics {
                early_stops: usize::from(o.stopped_early),
                failures: usize::from(failed),
                steps: o.rows,
            },
        }
    }
}

impl super::score::Score for Fitness<'_> {
    fn score_values(&self, x: &[f64]) -> Scored {
        Fitness::score_values(self, x)
    }
    fn runs(&self) -> usize {
        1
    }
}

struct Search<'a> {
    fitness: &'a Fitness<'a>,
    progress: &'a dyn Progress,
    early_stops: AtomicUsize,
    failures: AtomicUsize,
    steps: AtomicUsize,
}

impl optim::problem::Problem for Search<'_> {
    fn n_var(&self) -> usize {
        self.fitness.problem.variables.len()
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.fitness
            .problem
            .variables
            .iter()
            .map(|v| v.search_bounds())
            .unzip()
    }
    fn n_obj(&self) -> usize {
        self.fitness.problem.objectives.len()
    }
    fn n_constr(&self) -> usize {
        self.fitness.problem.n_constraints()
    }
    fn evaluate(&self, s: &[f64]) -> optim::problem::Evaluation {
        let scored = self.fitness.score(s);
        self.progress.inc(1);
        let add = |counter: &AtomicUsize, n| counter.fetch_add(n, Ordering::Relaxed);
        add(&self.early_stops, scored.statistics.early_stops);
        add(&self.failures, scored.statistics.failures);
        add(&self.steps, scored.statistics.steps);
        scored.evaluation
    }
}

/// A point of the front: the parameter values, the objectives, and the constraints' values
/// from a full run after the tuning.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Parameter values, in the order of the problem's variables.
    pub x: Vec<f64>,
    /// Objectives, in the problem's order.
    pub f: Vec<f64>,
    /// The constraints' values (not violations), in the problem's order.
    pub constraints: Vec<f64>,
}

/// The outcome of a tuning.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Tuning {
    /// The settings.
    pub settings: Settings,
    /// The feasible Pareto set, sorted by the first objective, then the others.
    pub pareto: Vec<Point>,
    /// The point of least value of each objective, by objective name.
    pub best: Vec<(String, Point)>,
    /// The Pareto point nearest the ideal point, each objective scaled to [0, 1] over the front
    /// (`None` with one objective or an empty front).
    pub compromise: Option<Point>,
    /// Hypervolume of the feasible front per generation, when every objective has an upper
    /// bound (the reference point).
    pub hypervolume: Vec<f64>,
    /// Closed loops of the tuning.
    pub evaluations: usize,
    /// Their early stops, failures and communication steps.
    pub statistics: Statistics,
    /// Cancelled (Ctrl-C) before the last generation.
    pub cancelled: bool,
    /// The failures of the tuning's runs, by kind.
    pub failure_reasons: Vec<FailureReason>,
}

/// Where a tuning keeps its state after every generation, and whether it goes on from there.
#[derive(Clone, Debug)]
pub struct Checkpoint {
    /// The checkpoint file (NSGA-II's state and this tuning's statistics).
    pub path: std::path::PathBuf,
    /// Go on from the checkpoint instead of starting afresh.
    pub resume: bool,
}

/// Runs NSGA-II on `fitness`; `post` (the same system, no early stop) runs each Pareto point
/// once more to the end for its constraints' values. With `checkpoint`, the state is kept
/// after every generation, and a resumed tuning ends at the front of an uninterrupted one.
/// Returns the tuning and the full runs of its best and compromise points, by name
/// (`min_<objective>`, `compromise`).
pub fn run(
    fitness: &Fitness<'_>,
    post: &Fitness<'_>,
    settings: &Settings,
    checkpoint: Option<&Checkpoint>,
    progress: &dyn Progress,
    cancel: Arc<AtomicBool>,
) -> Result<(Tuning, Vec<(String, RunResult)>)> {
    let problem = fitness.problem;
    fitness.evaluator.take_failure_reasons();
    let search = Search {
        fitness,
        progress,
        early_stops: AtomicUsize::new(0),
        failures: AtomicUsize::new(0),
        steps: AtomicUsize::new(0),
    };
    let uppers: Option<Vec<f64>> = problem.objectives.iter().map(|o| o.upper).collect();
    let config = optim::nsga2::Nsga2Config {
        pop_size: settings.pop,
        n_gen: settings.generations,
        seed: settings.seed,
        hv_reference: uppers,
        ..Default::default()
    };
    // The statistics of the parts before this one, kept with the checkpoint.
    let mut before = Statistics::default();
    if let Some(c) = checkpoint.filter(|c| c.resume) {
        before = super::tune::resumed_statistics(&c.path, settings.generations)?;
    }
    let statistics_now = || Statistics {
        early_stops: search.early_stops.load(Ordering::Relaxed),
        failures: search.failures.load(Ordering::Relaxed),
        steps: search.steps.load(Ordering::Relaxed),
    };
    progress.start(
        (settings.pop * settings.generations) as u64,
        &format!("NSGA-II ({})", settings.label),
    );
    let mut nsga = optim::nsga2::Nsga2::new(&search, config)
        .map_err(|e| Error::config("tune", e.to_string()))?
        .with_cancel_flag(cancel);
    if let Some(c) = checkpoint {
        nsga = nsga
            .with_checkpoint(&c.path)
            .with_checkpoint_extra(move || {
                serde_json::to_value(before.plus(statistics_now())).unwrap_or_default()
            });
    }
    let result = match checkpoint {
        Some(c) if c.resume => nsga.resume(&c.path),
        _ => nsga.run(),
    }
    .map_err(|e| Error::config("tune", e.to_string()))?;
    drop(nsga);
    progress.finish();
    let cancelled = result.termination == optim::nsga2::Termination::Cancelled;
    if cancelled && result.state.generation == 0 {
        return Err(Error::config(
            "tune",
            "cancelled (Ctrl-C) before the first generation",
        ));
    }
    let statistics = before.plus(statistics_now());
    finish(
        fitness,
        post,
        settings,
        &result,
        statistics,
        cancelled,
        fitness.evaluator.take_failure_reasons(),
    )
}

/// A tuning from NSGA-II's `result`: the feasible front sorted, each point run once more to
/// the end on `post` for its constraints' values, the best point of each objective, the
/// compromise, and the full runs of these chosen points. `failure_reasons` are those of the
/// search's runs; the failures of `post`'s runs join them.
pub fn finish(
    fitness: &Fitness<'_>,
    post: &Fitness<'_>,
    settings: &Settings,
    result: &optim::nsga2::Nsga2Result,
    statistics: Statistics,
    cancelled: bool,
    failure_reasons: Vec<FailureReason>,
) -> Result<(Tuning, Vec<(String, RunResult)>)> {
    let problem = fitness.problem;
    post.evaluator.take_failure_reasons();
    let mut front: Vec<&optim::problem::Individual> =
        result.front.iter().filter(|i| i.is_feasible()).collect();
    front.sort_by(|a, b| {
        a.f.iter()
            .zip(&b.f)
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let full: Vec<Option<Measured>> = front
        .par_iter()
        .map(|i| {
            post.evaluator
                .evaluate_problem(&post.settings(&i.x))
                .measured
        })
        .collect();
    let pareto: Vec<Point> = front
        .iter()
        .zip(full)
        .map(|(i, m)| Point {
            x: fitness.values(&i.x),
            f: i.f.clone(),
            constraints: m.map(|m| m.constraints).unwrap_or_default(),
        })
        .collect();
    let best: Vec<(String, Point)> = problem
        .objectives
        .iter()
        .enumerate()
        .filter_map(|(j, o)| {
            let p = pareto.iter().min_by(|a, b| a.f[j].total_cmp(&b.f[j]))?;
            Some((best_name(&o.name), p.clone()))
        })
        .collect();
    let compromise = (problem.objectives.len() > 1)
        .then(|| compromise_of(&pareto))
        .flatten();
    // The responses of the chosen points, in order: each objective's best, the compromise.
    let chosen: Vec<(String, &Point)> = best
        .iter()
        .map(|(n, p)| (n.clone(), p))
        .chain(compromise.iter().map(|p| (COMPROMISE.to_string(), p)))
        .collect();
    let mut runs = Vec::new();
    for (name, p) in chosen {
        runs.push((
            name,
            post.evaluator.simulate(&post.settings_of_values(&p.x))?,
        ));
    }
    let tuning = Tuning {
        settings: settings.clone(),
        pareto,
        best,
        compromise,
        hypervolume: result.state.hv_history.clone(),
        evaluations: result.state.evaluations,
        statistics,
        cancelled,
        failure_reasons: super::evaluator::merge_failure_reasons([
            failure_reasons,
            post.evaluator.take_failure_reasons(),
        ]),
    };
    Ok((tuning, runs))
}

/// The point nearest the ideal point, each objective scaled to [0, 1] over `front`.
pub fn compromise_of(front: &[Point]) -> Option<Point> {
    let n = front.first()?.f.len();
    let range: Vec<(f64, f64)> = (0..n)
        .map(|j| {
            front
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p.f[j]), hi.max(p.f[j]))
                })
        })
        .collect();
    let distance = |p: &Point| {
        p.f.iter()
            .zip(&range)
            .map(|(&v, &(lo, hi))| if hi > lo { (v - lo) / (hi - lo) } else { 0.0 })
            .map(|s| s * s)
            .sum::<f64>()
    };
    front
        .iter()
        .min_by(|a, b| distance(a).total_cmp(&distance(b)))
        .cloned()
}
