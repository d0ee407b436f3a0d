//! Step 2 of the paper (Sec. 4-5, Eq. 18-20, Tables 1-2, Fig. 13-15, 17): NSGA-II over the
//! scaling factors x = [Kp, Kd, Ki, Ka] of the PID-type IT2 FLC at a fixed blurring degree and
//! Ku, minimising f1 (ITAE) and f2 (mean |tau|) subject to f1 <= 10 and f2 <= 20.
//!
//! A candidate whose simulation fails (the robot leaves its workspace, a singularity) is
//! infeasible with a violation of 1000 (1 + the share of the run not simulated), so longer
//! failing runs rank better. With early stopping (default, as the paper imposes f1 <= 10 "to
//! improve the computational efficiency") a run stops once its running ITAE passes 10; it is
//! infeasible with the violation of its partial f1.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::scenarios::{Aggregate, ScenarioSet};
pub use super::score::{Scored, Statistics, Status};
use super::{Context, ControllerHandles, Evaluator, Progress};
use crate::error::{Error, Result};
use cosim::runner::RunResult;

pub use crate::paper::{GAIN_BOUNDS as BOUNDS, LIMITS, USABLE_MAX_ERROR};

/// Tuning settings.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TuneConfig {
    /// File-name prefix ("it2", "type1").
    pub label: String,
    /// Blurring degree; `None` (null in JSON) for a controller without one (a `.fis`
    /// controller, docs/fis.md 9.5).
    pub alpha: Option<f64>,
    /// Output scaling factor.
    pub ku: f64,
    /// Population (paper: 200).
    pub pop: usize,
    /// Generations (paper: 200).
    pub generations: usize,
    /// Seed.
    pub seed: u64,
    /// Resume from the checkpoint in the output folder (not written to the summary, so that
    /// resuming a finished run rewrites the same files).
    #[serde(skip)]
    pub resume: bool,
}

impl TuneConfig {
    /// alpha in words: its value, or that the controller has none.
    pub fn alpha_text(&self) -> String {
        alpha_text(self.alpha)
    }
}

/// A blurring degree in words: its value, or that the controller has none (its sets are those
/// of its `.fis` file).
pub fn alpha_text(alpha: Option<f64>) -> String {
    alpha.map_or_else(|| "none (the .fis file's sets)".into(), |a| a.to_string())
}

/// A short fingerprint of the problem candidates are scored on: alpha, Ku, the f1 early stop,
/// the system (with every `--set`) and the scenarios. `master evaluate` writes it in every row
/// of a results file and `master tell` compares it with its state's, so that results scored on
/// another problem are never merged (16 hex digits of FNV-1a 64; it detects mistakes, it is not
/// a cryptographic hash).
pub fn problem_fingerprint(
    alpha: Option<f64>,
    ku: f64,
    early_stop_f1: Option<f64>,
    system: &str,
    scenarios: Option<&ScenarioSet>,
) -> String {
    let text = serde_json::to_string(&(
        alpha.map(f64::to_bits),
        ku.to_bits(),
        early_stop_f1.map(f64::to_bits),
        system,
        scenarios,
    ))
    .unwrap_or_default();
    crate::problem::fingerprint_of(&text)
}

impl RunIdentity {
    /// The [`problem_fingerprint`] of this run.
    pub fn problem(&self) -> String {
        problem_fingerprint(
            self.alpha,
            self.ku,
            self.early_stop_f1,
            &self.system,
            self.scenarios.as_ref(),
        )
    }
}

/// What a tuning run depends on beyond the NSGA-II settings: written beside its checkpoint,
/// checked on `--resume` so that a resumed run cannot silently continue another problem.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunIdentity {
    /// Blurring degree (`None`: the controller has none).
    pub alpha: Option<f64>,
    /// Output scaling factor.
    pub ku: f64,
    /// Population.
    pub pop: usize,
    /// Seed.
    pub seed: u64,
    /// The f1 early-stop limit, if on.
    pub early_stop_f1: Option<f64>,
    /// The system description (TOML, with every `--set` and `--algorithm` applied).
    pub system: String,
    /// The scenarios of a robust tuning (`--scenarios`, `--aggregate`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenarios: Option<ScenarioSet>,
}

/// A Pareto point.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParetoPoint {
    /// Kp
    pub kp: f64,
    /// Kd
    pub kd: f64,
    /// Ki
    pub ki: f64,
    /// Ka
    pub ka: f64,
    /// ITAE
    pub f1: f64,
    /// mean |tau| summed
    pub f2: f64,
    /// Largest |e_i,k| over the joints and the run (rad), from a full run after the tuning;
    /// `None` in files written before it was recorded.
    #[serde(default)]
    pub max_abs_error: Option<f64>,
}

impl ParetoPoint {
    /// x = [Kp, Kd, Ki, Ka].
    pub fn x(&self) -> [f64; 4] {
        [self.kp, self.kd, self.ki, self.ka]
    }

    /// Usable: largest joint error at most 1 deg (docs/model.md 3.5).
    pub fn usable(&self) -> bool {
        self.max_abs_error.is_some_and(|m| m <= USABLE_MAX_ERROR)
    }
}

/// The tuning result (written as `<label>_summary.json`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TuneResult {
    /// Settings.
    pub config: TuneConfig,
    /// The feasible Pareto set, sorted by f1.
    pub pareto: Vec<ParetoPoint>,
    /// Minimum f1 point (like Table 2).
    pub min_f1: Option<ParetoPoint>,
    /// Minimum f2 point.
    pub min_f2: Option<ParetoPoint>,
    /// Compromise: the usable Pareto point nearest the ideal point, objectives scaled to [0, 1]
    /// over the usable set; `None` when no point is usable (docs/model.md 3.5).
    pub compromise: Option<ParetoPoint>,
    /// Pareto points that are usable (largest joint error <= 1 deg).
    #[serde(default)]
    pub usable: usize,
    /// Hypervolume of the feasible front per generation, reference point (10, 20).
    pub hypervolume: Vec<f64>,
    /// Closed loops simulated.
    pub evaluations: usize,
    /// Runs stopped early by the f1 limit (all parts of a resumed run).
    pub early_stops: usize,
    /// Runs that failed, left the workspace etc. (all parts).
    pub failures: usize,
    /// Communication points simulated by the tuning's runs (all parts; not the runs of the
    /// front afterwards).
    pub steps: usize,
    /// Whether the run was cancelled (Ctrl-C) before the last generation.
    pub cancelled: bool,
    /// How the min-f1, min-f2 and compromise gains behave in a full run.
    #[serde(default)]
    pub responses: Vec<ResponseSummary>,
    /// The scenarios of a robust tuning (f1, f2 aggregated over them); `None` for the nominal.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenarios: Option<ScenarioSet>,
    /// The failures of the tuning's closed loops (and of its runs afterwards), by kind (in
    /// ask/tell, from the messages of the results files told).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure_reasons: Option<Vec<super::evaluator::FailureReason>>,
}

/// What a control engineer checks first in a response.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResponseSummary {
    /// "min_f1", "min_f2" or "compromise".
    pub name: String,
    /// Largest |q_ref - q| over the joints and the run (rad).
    pub max_abs_error: f64,
    /// Lowest platform z of the run (m); the trajectory stays between -0.7019 and -0.6519.
    pub z_min: f64,
    /// Largest |tau| (N m).
    pub max_abs_torque: f64,
    /// Gains on a bound of the search box ("Kp upper", ...).
    pub gains_on_bound: Vec<String>,
}

/// The tuning's fitness of x = [Kp, Kd, Ki, Ka] at a fixed alpha and Ku: one closed loop on the
/// nominal system, or one per scenario with f1, f2 aggregated. `master tune`, `master evaluate`
/// and ask/tell all score candidates with [`Fitness::score`].
pub struct Fitness<'a> {
    cases: Vec<(&'a Evaluator, ControllerHandles, Option<String>)>,
    alpha: Option<f64>,
    ku: f64,
    aggregate: Aggregate,
}

impl<'a> Fitness<'a> {
    /// The nominal fitness on `e` (which carries the early-stop setting).
    pub fn nominal(e: &'a Evaluator, alpha: Option<f64>, ku: f64) -> Result<Self> {
        let h = ControllerHandles::new(e)?;
        h.check_alpha(alpha)?;
        Ok(Fitness {
            cases: vec![(e, h, None)],
            alpha,
            ku,
            aggregate: Aggregate::Mean,
        })
    }

    /// The robust fitness over `set`, with one evaluator per scenario
    /// ([`super::scenarios::evaluators`]).
    pub fn robust(
        evaluators: &'a [Evaluator],
        set: &ScenarioSet,
        alpha: Option<f64>,
        ku: f64,
    ) -> Result<Self> {
        let cases = evaluators
            .iter()
            .zip(&set.scenarios)
            .map(|(e, s)| {
                let h = ControllerHandles::new(e)?;
                h.check_alpha(alpha)?;
                Ok((e, h, Some(s.id.clone())))
            })
            .collect::<Result<Vec<_>>>()?;
        if cases.is_empty() {
            return Err(Error::config("--scenarios", "no scenarios"));
        }
        Ok(Fitness {
            cases,
            alpha,
            ku,
            aggregate: set.aggregate,
        })
    }

    /// The evaluators of its closed loops.
    pub fn evaluators(&self) -> impl Iterator<Item = &'a Evaluator> + '_ {
        self.cases.iter().map(|c| c.0)
    }

    /// Closed loops per candidate (1, or the number of scenarios).
    pub fn runs(&self) -> usize {
        self.cases.len()
    }

    /// Scores `x`. A failed run makes the candidate infeasible with violation `1000 (2 - share
    /// simulated)`; a run stopped early adds the share it did not simulate times the limit.
    pub fn score(&self, x: [f64; 4]) -> Scored {
        let mut statistics = Statistics::default();
        let mut outcomes = Vec::with_capacity(self.cases.len());
        let mut message = None;
        for (e, h, id) in &self.cases {
            let o = e.evaluate(&h.fuzzy(self.alpha, self.ku, x));
            statistics.steps += o.objectives.rows;
            statistics.early_stops += usize::from(o.stopped_early);
            if let Some(why) = &o.failure {
                statistics.failures += 1;
                if message.is_none() {
                    message = Some(match id {
                        Some(id) => format!("scenario {id}: {why}"),
                        None => why.clone(),
                    });
                }
            }
            outcomes.push(o);
        }
        let agg = |f: &dyn Fn(&super::Outcome) -> f64| self.aggregate.of(outcomes.iter().map(f));
        let f1 = agg(&|o| o.objectives.f1);
        let f2 = agg(&|o| o.objectives.f2);
        let fraction = Aggregate::Mean.of(outcomes.iter().map(|o| o.fraction));
        let failed = outcomes.iter().any(|o| o.failure.is_some());
        let stopped_early = outcomes.iter().any(|o| o.stopped_early);
        if failed || !f1.is_finite() || !f2.is_finite() {
            let v = 1000.0 * (2.0 - fraction);
            return Scored {
                evaluation: optim::problem::Evaluation::constrained(
                    vec![1e6 * (2.0 - fraction), 1e6],
                    vec![v, 0.0],
                ),
                status: Status::Failed,
                message: message.or_else(|| Some("non-finite objectives".into())),
                statistics,
            };
        }
        // A run stopped early has passed f1 = 10 only just; add the share it did not simulate
        // (times the limit) so that a run that fails the constraint sooner ranks worse.
        let unsimulated = if stopped_early {
            LIMITS[0] * (1.0 - fraction)
        } else {
            0.0
        };
        Scored {
            evaluation: optim::problem::Evaluation::constrained(
                vec![f1, f2],
                vec![f1 - LIMITS[0] + unsimulated, f2 - LIMITS[1]],
            ),
            status: if stopped_early {
                Status::StoppedEarly
            } else {
                Status::Ok
            },
            message: None,
            statistics,
        }
    }
}

impl super::score::Score for Fitness<'_> {
    fn score_values(&self, x: &[f64]) -> Scored {
        Fitness::score(self, gains(x))
    }
    fn runs(&self) -> usize {
        Fitness::runs(self)
    }
}

/// The search space of step 2 (bounds, two objectives, two constraints), for NSGA-II's
/// ask/tell where the evaluations happen elsewhere; it never evaluates.
pub struct Shape;

impl optim::problem::Problem for Shape {
    fn n_var(&self) -> usize {
        4
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (BOUNDS.0.to_vec(), BOUNDS.1.to_vec())
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn n_constr(&self) -> usize {
        2
    }
    fn evaluate(&self, _x: &[f64]) -> optim::problem::Evaluation {
        optim::problem::Evaluation::failed(2, 2)
    }
}

/// The NSGA-II configuration of a tuning (docs/model.md 3.4).
pub fn nsga_config(pop: usize, generations: usize, seed: u64) -> optim::nsga2::Nsga2Config {
    optim::nsga2::Nsga2Config {
        pop_size: pop,
        n_gen: generations,
        seed,
        hv_reference: Some(LIMITS.to_vec()),
        ..Default::default()
    }
}

/// x as the fixed-size gain vector (a candidate has 4 values).
pub fn gains(x: &[f64]) -> [f64; 4] {
    std::array::from_fn(|i| x.get(i).copied().unwrap_or(f64::NAN))
}

struct TuneProblem<'a> {
    fitness: &'a Fitness<'a>,
    progress: &'a dyn Progress,
    early_stops: AtomicUsize,
    failures: AtomicUsize,
    steps: AtomicUsize,
}

impl TuneProblem<'_> {
    fn statistics(&self) -> Statistics {
        Statistics {
            early_stops: self.early_stops.load(Ordering::Relaxed),
            failures: self.failures.load(Ordering::Relaxed),
            steps: self.steps.load(Ordering::Relaxed),
        }
    }
}

impl optim::problem::Problem for TuneProblem<'_> {
    fn n_var(&self) -> usize {
        4
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (BOUNDS.0.to_vec(), BOUNDS.1.to_vec())
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn n_constr(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> optim::problem::Evaluation {
        let s = self.fitness.score(gains(x));
        self.progress.inc(1);
        self.early_stops
            .fetch_add(s.statistics.early_stops, Ordering::Relaxed);
        self.failures
            .fetch_add(s.statistics.failures, Ordering::Relaxed);
        self.steps.fetch_add(s.statistics.steps, Ordering::Relaxed);
        s.evaluation
    }
}

/// The statistics of the parts of an interrupted tuning, from its checkpoint: refused when
/// there is no checkpoint, or when it has more generations done than `generations` (`--gen`).
pub fn resumed_statistics(checkpoint: &Path, generations: usize) -> Result<Statistics> {
    if !checkpoint.is_file() {
        return Err(Error::config(
            "tune --resume",
            format!("no checkpoint at {}", checkpoint.display()),
        ));
    }
    let c = optim::nsga2::Checkpoint::load(checkpoint)
        .map_err(|err| Error::config("tune --resume", err.to_string()))?;
    if c.state.generation > generations {
        return Err(Error::config(
            "tune --resume",
            format!(
                "the run has {} generations done, more than --gen {generations}: give --gen {} or more",
                c.state.generation, c.state.generation
            ),
        ));
    }
    match c.extra {
        None => Ok(Statistics::default()),
        Some(extra) => serde_json::from_value(extra).map_err(|err| {
            Error::config(
                checkpoint.display().to_string(),
                format!("statistics: {err}"),
            )
        }),
    }
}

/// The identity of a tuning on `e`'s system (the nominal one for a robust tuning).
pub fn identity(
    e: &Evaluator,
    cfg: &TuneConfig,
    early_stop_f1: Option<f64>,
    scenarios: Option<&ScenarioSet>,
) -> RunIdentity {
    RunIdentity {
        alpha: cfg.alpha,
        ku: cfg.ku,
        pop: cfg.pop,
        seed: cfg.seed,
        early_stop_f1,
        system: e.system_text(),
        scenarios: scenarios.cloned(),
    }
}

/// Where a tuning keeps its state, and how it starts: NSGA-II's checkpoint file (written after
/// every generation), the identity of the interrupted run when `TuneConfig::resume` is set, and
/// what to do once the settings are known to be valid, before the first generation (the
/// command writes the identity beside the checkpoint then, so that a refused start never
/// replaces that of an earlier run).
pub struct Persistence<'a> {
    /// The checkpoint file.
    pub checkpoint: PathBuf,
    /// The identity of the run to resume (required with `resume`).
    pub saved: Option<RunIdentity>,
    /// Called with this run's identity once its settings are valid (not on a resume).
    pub started: &'a dyn Fn(&RunIdentity) -> Result<()>,
}

/// A finished (or cancelled) tuning: the result, and the full runs of min f1, min f2 and the
/// compromise (those it has), by name.
pub struct Tuned {
    /// The result (the summary).
    pub result: TuneResult,
    /// The full runs of the chosen points.
    pub runs: Vec<(String, RunResult)>,
}

/// Runs NSGA-II on the nominal system of `e`: the Pareto set, min f1, min f2, the compromise
/// and their full runs.
pub fn run(e: &Evaluator, cfg: &TuneConfig, files: &Persistence, ctx: &Context) -> Result<Tuned> {
    let fitness = Fitness::nominal(e, cfg.alpha, cfg.ku)?;
    run_with(&fitness, e, e.early_stop_f1, None, cfg, files, ctx)
}

/// A robust tuning over `set` (docs/scale-out.md): `post` (the nominal system, no early stop)
/// runs the front's full responses afterwards.
pub fn run_robust(
    post: &Evaluator,
    set: &ScenarioSet,
    early_stop_f1: Option<f64>,
    cfg: &TuneConfig,
    files: &Persistence,
    ctx: &Context,
) -> Result<Tuned> {
    let evaluators = super::scenarios::evaluators(post.system().config(), set, early_stop_f1)?;
    let fitness = Fitness::robust(&evaluators, set, cfg.alpha, cfg.ku)?;
    run_with(&fitness, post, early_stop_f1, Some(set), cfg, files, ctx)
}

/// The first setting in which a resumed run differs from the interrupted one, in words.
pub fn resume_differs(saved: &RunIdentity, now: &RunIdentity) -> Option<String> {
    if saved.alpha != now.alpha || saved.ku != now.ku {
        let alpha = saved.alpha.map_or("none".to_string(), |a| a.to_string());
        return Some(format!("alpha/Ku ({alpha}, {})", saved.ku));
    }
    if saved.pop != now.pop || saved.seed != now.seed {
        return Some("population or seed".into());
    }
    if saved.early_stop_f1 != now.early_stop_f1 {
        return Some("early-stop setting".into());
    }
    if saved.system != now.system {
        return Some("system (parameters, --set, --algorithm)".into());
    }
    if saved.scenarios != now.scenarios {
        return Some("scenarios (--scenarios, --aggregate)".into());
    }
    None
}

fn run_with(
    fitness: &Fitness<'_>,
    post: &Evaluator,
    early_stop_f1: Option<f64>,
    scenarios: Option<&ScenarioSet>,
    cfg: &TuneConfig,
    files: &Persistence,
    ctx: &Context,
) -> Result<Tuned> {
    // The failures of this tuning are those its evaluators see from now on.
    let sources: Vec<&Evaluator> = fitness.evaluators().chain([post]).collect();
    for e in &sources {
        e.take_failure_reasons();
    }
    let problem = TuneProblem {
        fitness,
        progress: &*ctx.progress,
        early_stops: AtomicUsize::new(0),
        failures: AtomicUsize::new(0),
        steps: AtomicUsize::new(0),
    };
    let config = nsga_config(cfg.pop, cfg.generations, cfg.seed);
    let checkpoint = &files.checkpoint;
    let identity = identity(post, cfg, early_stop_f1, scenarios);
    // The statistics of the parts before this one (stored with the checkpoint).
    let mut before = Statistics::default();
    if cfg.resume {
        let saved = files
            .saved
            .as_ref()
            .ok_or_else(|| Error::config("tune --resume", "no identity of the interrupted run"))?;
        if let Some(what) = resume_differs(saved, &identity) {
            return Err(Error::config(
                "tune --resume",
                format!("the interrupted run had another {what}; resume with the same settings"),
            ));
        }
        before = resumed_statistics(checkpoint, cfg.generations)?;
    }
    let mut nsga = optim::nsga2::Nsga2::new(&problem, config)
        .map_err(|err| Error::config("tune", err.to_string()))?
        .with_checkpoint(checkpoint)
        .with_checkpoint_extra(|| {
            serde_json::to_value(before.plus(problem.statistics())).unwrap_or_default()
        })
        .with_cancel_flag(ctx.cancel.clone());
    if !cfg.resume {
        (files.started)(&identity)?;
    }
    ctx.progress.start(
        (cfg.pop * cfg.generations) as u64,
        &format!("step 2: NSGA-II ({})", cfg.label),
    );
    let result = if cfg.resume {
        nsga.resume(checkpoint)
    } else {
        nsga.run()
    }
    .map_err(|err| Error::config("tune", err.to_string()));
    ctx.progress.finish();
    let result = result?;
    drop(nsga);
    let cancelled = result.termination == optim::nsga2::Termination::Cancelled;
    if cancelled && result.state.generation == 0 {
        // Nothing to report, and the files of an earlier run stay as they are.
        return Err(Error::config(
            "tune",
            "cancelled (Ctrl-C) before the first generation",
        ));
    }
    let statistics = before.plus(problem.statistics());
    let out = finish(
        post,
        cfg,
        &result,
        statistics,
        cancelled,
        scenarios,
        &sources,
        Vec::new(),
    )?;
    if cancelled {
        let how = if cfg.label.starts_with(crate::paper::labels::IT2)
            && cfg.label != crate::paper::labels::IT2_PAPER
        {
            format!(
                "continue it with `master tune --resume{}` (checkpoint {})",
                if scenarios.is_some() {
                    " --scenarios FILE"
                } else {
                    ""
                },
                checkpoint.display()
            )
        } else {
            "run the command again (it starts afresh)".to_string()
        };
        eprintln!(
            "master: tuning ({}) interrupted after generation {}; {how}",
            cfg.label, result.state.generation
        );
    }
    Ok(out)
}

/// A finished (or cancelled) tuning from NSGA-II's result: the Pareto set with each point's
/// largest joint error from one full run on `post`, min f1, min f2, the usable compromise and
/// their full runs and response summaries, with the failures that `failure_sources` saw
/// joined to `failures` (those of runs elsewhere: ask/tell).
#[allow(clippy::too_many_arguments)]
pub fn finish(
    post: &Evaluator,
    cfg: &TuneConfig,
    result: &optim::nsga2::Nsga2Result,
    statistics: Statistics,
    cancelled: bool,
    scenarios: Option<&ScenarioSet>,
    failure_sources: &[&Evaluator],
    failures: Vec<super::evaluator::FailureReason>,
) -> Result<Tuned> {
    let h = ControllerHandles::new(post)?;
    let mut pareto: Vec<ParetoPoint> = result
        .front
        .iter()
        .filter(|i| i.is_feasible())
        .map(|i| ParetoPoint {
            kp: i.x[0],
            kd: i.x[1],
            ki: i.x[2],
            ka: i.x[3],
            f1: i.f[0],
            f2: i.f[1],
            max_abs_error: None,
        })
        .collect();
    pareto.sort_by(|a, b| a.f1.total_cmp(&b.f1).then(a.f2.total_cmp(&b.f2)));
    // The largest joint error of each Pareto point, from one full run after the tuning (the
    // front is small, and a resumed run has no record of the runs before the interruption).
    let errors: Vec<f64> = pareto
        .par_iter()
        .map(|p| {
            post.evaluate(&h.fuzzy(cfg.alpha, cfg.ku, p.x()))
                .max_abs_error
        })
        .collect();
    for (p, m) in pareto.iter_mut().zip(errors) {
        p.max_abs_error = Some(m);
    }
    let min_f1 = pareto.first().copied();
    let min_f2 = pareto.iter().copied().min_by(|a, b| a.f2.total_cmp(&b.f2));
    let usable: Vec<ParetoPoint> = pareto.iter().copied().filter(|p| p.usable()).collect();
    let compromise = compromise_of(&usable);
    let mut out = TuneResult {
        config: cfg.clone(),
        min_f1,
        min_f2,
        compromise,
        usable: usable.len(),
        hypervolume: result.state.hv_history.clone(),
        evaluations: result.state.evaluations,
        early_stops: statistics.early_stops,
        failures: statistics.failures,
        steps: statistics.steps,
        cancelled,
        pareto,
        responses: Vec::new(),
        scenarios: scenarios.cloned(),
        failure_reasons: None,
    };
    let mut runs = Vec::new();
    for (name, point) in [
        ("min_f1", out.min_f1),
        ("min_f2", out.min_f2),
        ("compromise", out.compromise),
    ] {
        let Some(p) = point else { continue };
        let run = post.simulate(&h.fuzzy(cfg.alpha, cfg.ku, p.x()))?;
        out.responses.push(summarize(name, p.x(), &run));
        runs.push((name.to_string(), run));
    }
    // Every run of this tuning is done: its failures, by kind.
    out.failure_reasons = Some(super::evaluator::merge_failure_reasons(
        std::iter::once(failures).chain(failure_sources.iter().map(|e| e.take_failure_reasons())),
    ));
    Ok(Tuned { result: out, runs })
}

/// The point of `pareto` nearest the ideal point with both objectives scaled to [0, 1] over
/// `pareto` (pass the usable points for the report's compromise).
pub fn compromise_of(pareto: &[ParetoPoint]) -> Option<ParetoPoint> {
    let (lo1, hi1) = pareto
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.f1), b.max(p.f1))
        });
    let (lo2, hi2) = pareto
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.f2), b.max(p.f2))
        });
    let s = |v: f64, lo: f64, hi: f64| if hi > lo { (v - lo) / (hi - lo) } else { 0.0 };
    pareto.iter().copied().min_by(|a, b| {
        let da = s(a.f1, lo1, hi1).hypot(s(a.f2, lo2, hi2));
        let db = s(b.f1, lo1, hi1).hypot(s(b.f2, lo2, hi2));
        da.total_cmp(&db)
    })
}

fn on_bounds(x: [f64; 4]) -> Vec<String> {
    let names = crate::paper::GAINS;
    let mut out = Vec::new();
    for i in 0..4 {
        let span = BOUNDS.1[i] - BOUNDS.0[i];
        if x[i] <= BOUNDS.0[i] + 1e-3 * span {
            out.push(format!("{} lower", names[i]));
        } else if x[i] >= BOUNDS.1[i] - 1e-3 * span {
            out.push(format!("{} upper", names[i]));
        }
    }
    out
}

fn summarize(name: &str, x: [f64; 4], run: &cosim::runner::RunResult) -> ResponseSummary {
    let col = |n: &str| run.column(n).unwrap_or_default();
    let max_abs_error = crate::objectives::ObjectiveColumns::find(&run.columns)
        .map_or(f64::NAN, |c| {
            crate::objectives::max_error_after(run, &c, f64::NEG_INFINITY)
        });
    let max_abs_torque = (1..=3)
        .flat_map(|i| col(&format!("tau_{i}")))
        .fold(0.0f64, |m, t| m.max(t.abs()));
    let z_min = col("z").into_iter().fold(f64::INFINITY, f64::min);
    ResponseSummary {
        name: name.to_string(),
        max_abs_error,
        z_min,
        max_abs_torque,
        gains_on_bound: on_bounds(x),
    }
}
