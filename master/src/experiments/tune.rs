//! Step 2 of the paper (Sec. 4-5, Eq. 18-20, Tables 1-2, Fig. 13-15, 17): NSGA-II over the
//! scaling factors x = [Kp, Kd, Ki, Ka] of the PID-type IT2 FLC at a fixed blurring degree and
//! Ku, minimising f1 (ITAE) and f2 (mean |tau|) subject to f1 <= 10 and f2 <= 20.
//!
//! A candidate whose simulation fails (the robot leaves its workspace, a singularity) is
//! infeasible with a violation of 1000 (1 + the share of the run not simulated), so longer
//! failing runs rank better. With early stopping (default, as the paper imposes f1 <= 10 "to
//! improve the computational efficiency") a run stops once its running ITAE passes 10; it is
//! infeasible with the violation of its partial f1.

use std::path::PathBuf;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{Common, ControllerHandles, Evaluator, write_response};
use crate::error::{Error, Result};
use crate::output;
use crate::report::plot::{Plot, Series};

/// The bounds of x = [Kp, Kd, Ki, Ka] (docs/model.md 3.4).
pub const BOUNDS: ([f64; 4], [f64; 4]) = ([10.0, 0.0, 0.0, 0.0], [70.0, 5.0, 5.0, 5.0]);
/// Constraint limits f1 <= 10, f2 <= 20.
pub const LIMITS: [f64; 2] = [10.0, 20.0];
/// A Pareto point is usable when its largest joint error is at most 1 deg (docs/model.md 3.5).
pub const USABLE_MAX_ERROR: f64 = std::f64::consts::PI / 180.0;

/// Tuning settings.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TuneConfig {
    /// File-name prefix ("it2", "type1").
    pub label: String,
    /// Blurring degree.
    pub alpha: f64,
    /// Output scaling factor.
    pub ku: f64,
    /// Population (paper: 200).
    pub pop: usize,
    /// Generations (paper: 200).
    pub generations: usize,
    /// Seed.
    pub seed: u64,
    /// Resume from the checkpoint in the output folder.
    pub resume: bool,
}

/// What a tuning run depends on beyond the NSGA-II settings: written beside its checkpoint,
/// checked on `--resume` so that a resumed run cannot silently continue another problem.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunIdentity {
    /// Blurring degree.
    pub alpha: f64,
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
}

fn identity_path(common: &Common, label: &str) -> PathBuf {
    common.path(&format!("{label}_run.json"))
}

/// The identity of the tuning run `label` in the output folder, if there is one.
pub fn saved_identity(common: &Common, label: &str) -> Option<RunIdentity> {
    let text = std::fs::read_to_string(identity_path(common, label)).ok()?;
    serde_json::from_str(&text).ok()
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
    /// Runs stopped early by the f1 limit (in this invocation; a resumed run counts its part).
    pub early_stops: usize,
    /// Runs that failed, left the workspace etc. (in this invocation).
    pub failures: usize,
    /// Communication steps simulated (in this invocation).
    pub steps: usize,
    /// Whether the run was cancelled (Ctrl-C) before the last generation.
    pub cancelled: bool,
    /// How the min-f1, min-f2 and compromise gains behave in a full run.
    #[serde(default)]
    pub responses: Vec<ResponseSummary>,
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

struct TuneProblem<'a> {
    e: &'a Evaluator,
    h: ControllerHandles,
    alpha: f64,
    ku: f64,
    bar: &'a indicatif::ProgressBar,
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
        let o = self
            .e
            .evaluate(&self.h.fuzzy(self.alpha, self.ku, [x[0], x[1], x[2], x[3]]));
        self.bar.inc(1);
        let (f1, f2) = (o.objectives.f1, o.objectives.f2);
        if o.failure.is_some() || !f1.is_finite() || !f2.is_finite() {
            let v = 1000.0 * (2.0 - o.fraction);
            return optim::problem::Evaluation::constrained(
                vec![1e6 * (2.0 - o.fraction), 1e6],
                vec![v, 0.0],
            );
        }
        // A run stopped early has passed f1 = 10 only just; add the share it did not simulate
        // (times the limit) so that a run that fails the constraint sooner ranks worse.
        let unsimulated = if o.stopped_early {
            LIMITS[0] * (1.0 - o.fraction)
        } else {
            0.0
        };
        optim::problem::Evaluation::constrained(
            vec![f1, f2],
            vec![f1 - LIMITS[0] + unsimulated, f2 - LIMITS[1]],
        )
    }
}

fn checkpoint_path(common: &Common, label: &str) -> PathBuf {
    common.path(&format!("{label}_checkpoint.json"))
}

/// Runs NSGA-II and writes the Pareto set, the summary, the responses of min f1, min f2 and the
/// compromise, and their figures.
pub fn run(e: &Evaluator, cfg: &TuneConfig, common: &Common) -> Result<TuneResult> {
    let h = ControllerHandles::new(e)?;
    let load = |a: &std::sync::atomic::AtomicUsize| a.load(std::sync::atomic::Ordering::Relaxed);
    let c = &e.counters;
    let before = (load(&c.early_stops), load(&c.failures), load(&c.steps));
    let bar = common.bar(
        (cfg.pop * cfg.generations) as u64,
        &format!("step 2: NSGA-II ({})", cfg.label),
    );
    let problem = TuneProblem {
        e,
        h,
        alpha: cfg.alpha,
        ku: cfg.ku,
        bar: &bar,
    };
    let config = optim::nsga2::Nsga2Config {
        pop_size: cfg.pop,
        n_gen: cfg.generations,
        seed: cfg.seed,
        hv_reference: Some(LIMITS.to_vec()),
        ..Default::default()
    };
    let checkpoint = checkpoint_path(common, &cfg.label);
    std::fs::create_dir_all(&common.out_dir).map_err(|err| Error::io(&common.out_dir, err))?;
    let identity = RunIdentity {
        alpha: cfg.alpha,
        ku: cfg.ku,
        pop: cfg.pop,
        seed: cfg.seed,
        early_stop_f1: e.early_stop_f1,
        system: toml::to_string(e.system().config()).unwrap_or_default(),
    };
    if cfg.resume {
        let saved = saved_identity(common, &cfg.label).ok_or_else(|| {
            Error::config(
                "tune --resume",
                format!(
                    "no {} beside the checkpoint",
                    identity_path(common, &cfg.label).display()
                ),
            )
        })?;
        let differs = |what: &str| {
            Error::config(
                "tune --resume",
                format!("the interrupted run had another {what}; resume with the same settings"),
            )
        };
        if saved.alpha != identity.alpha || saved.ku != identity.ku {
            return Err(differs(&format!(
                "alpha/Ku ({}, {})",
                saved.alpha, saved.ku
            )));
        }
        if saved.pop != identity.pop || saved.seed != identity.seed {
            return Err(differs("population or seed"));
        }
        if saved.early_stop_f1 != identity.early_stop_f1 {
            return Err(differs("early-stop setting"));
        }
        if saved.system != identity.system {
            return Err(differs("system (parameters, --set, --algorithm)"));
        }
    } else {
        output::write_json(&identity_path(common, &cfg.label), &identity)?;
    }
    let mut nsga = optim::nsga2::Nsga2::new(&problem, config)
        .map_err(|err| Error::config("tune", err.to_string()))?
        .with_checkpoint(&checkpoint)
        .with_cancel_flag(common.cancel.clone());
    let result = if cfg.resume {
        if !checkpoint.is_file() {
            return Err(Error::config(
                "tune --resume",
                format!("no checkpoint at {}", checkpoint.display()),
            ));
        }
        nsga.resume(&checkpoint)
    } else {
        nsga.run()
    }
    .map_err(|err| Error::config("tune", err.to_string()))?;
    bar.finish_and_clear();
    let cancelled = result.termination == optim::nsga2::Termination::Cancelled;
    if cancelled && result.state.generation == 0 {
        // Nothing to report, and the files of an earlier run stay as they are.
        return Err(Error::config(
            "tune",
            "cancelled (Ctrl-C) before the first generation",
        ));
    }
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
        .map(|p| e.evaluate(&h.fuzzy(cfg.alpha, cfg.ku, p.x())).max_abs_error)
        .collect();
    for (p, m) in pareto.iter_mut().zip(errors) {
        p.max_abs_error = Some(m);
    }
    let min_f1 = pareto.first().copied();
    let min_f2 = pareto.iter().copied().min_by(|a, b| a.f2.total_cmp(&b.f2));
    let usable: Vec<ParetoPoint> = pareto.iter().copied().filter(|p| p.usable()).collect();
    let compromise = compromise_of(&usable);
    let out = TuneResult {
        config: cfg.clone(),
        min_f1,
        min_f2,
        compromise,
        usable: usable.len(),
        hypervolume: result.state.hv_history.clone(),
        evaluations: result.state.evaluations,
        early_stops: load(&c.early_stops) - before.0,
        failures: load(&c.failures) - before.1,
        steps: load(&c.steps) - before.2,
        cancelled,
        pareto,
        responses: Vec::new(),
    };
    let mut out = out;
    write_files(e, &h, &mut out, common)?;
    if cancelled {
        let how = if cfg.label == "it2" {
            format!(
                "continue it with `master tune --resume` (checkpoint {})",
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
    let names = ["Kp", "Kd", "Ki", "Ka"];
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

fn write_files(
    e: &Evaluator,
    h: &ControllerHandles,
    r: &mut TuneResult,
    common: &Common,
) -> Result<()> {
    let label = r.config.label.clone();
    let cols: Vec<String> = ["Kp", "Kd", "Ki", "Ka", "f1", "f2"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let data: Vec<f64> = r
        .pareto
        .iter()
        .flat_map(|p| [p.kp, p.kd, p.ki, p.ka, p.f1, p.f2])
        .collect();
    output::write_csv(&common.path(&format!("{label}_pareto.csv")), &cols, &data)?;
    let gens: Vec<f64> = (1..=r.hypervolume.len()).map(|g| g as f64).collect();
    let hv_cols = vec!["generation".to_string(), "hypervolume".to_string()];
    let hv: Vec<f64> = gens
        .iter()
        .zip(&r.hypervolume)
        .flat_map(|(g, v)| [*g, *v])
        .collect();
    output::write_csv(
        &common.path(&format!("{label}_hypervolume.csv")),
        &hv_cols,
        &hv,
    )?;
    let hv_plot = Plot {
        title: format!(
            "Hypervolume of the feasible front per generation ({label}), reference (10, 20)"
        ),
        x_label: "generation".into(),
        y_label: "hypervolume".into(),
        series: vec![Series::line("ours", gens, r.hypervolume.clone())],
        log_y: false,
    };
    output::write_atomic(
        &common.path(&format!("{label}_hypervolume.svg")),
        hv_plot.to_svg().as_bytes(),
    )?;
    let mut front = Plot {
        title: format!(
            "Fig. 13: Pareto front ({label}, alpha = {}, Ku = {:.4})",
            r.config.alpha, r.config.ku
        ),
        x_label: "f1 = ITAE (rad s^2)".into(),
        y_label: "f2 = mean |tau| (N m)".into(),
        ..Default::default()
    };
    let (usable, unusable): (Vec<ParetoPoint>, Vec<ParetoPoint>) =
        r.pareto.iter().partition(|p| p.usable());
    front.series.push(Series::points(
        format!("ours, usable ({})", usable.len()),
        usable.iter().map(|p| p.f1).collect(),
        usable.iter().map(|p| p.f2).collect(),
    ));
    front.series.push(Series::points(
        format!("ours, max |e| > 1 deg ({})", unusable.len()),
        unusable.iter().map(|p| p.f1).collect(),
        unusable.iter().map(|p| p.f2).collect(),
    ));
    let paper = super::report::PAPER_TABLE1;
    front.series.push(Series::points(
        "paper (Table 1)",
        paper.iter().map(|p| p[4]).collect(),
        paper.iter().map(|p| p[5]).collect(),
    ));
    output::write_atomic(
        &common.path(&format!("{label}_fig13_pareto.svg")),
        front.to_svg().as_bytes(),
    )?;
    let mut runs = Vec::new();
    for (name, point) in [
        ("min_f1", r.min_f1),
        ("min_f2", r.min_f2),
        ("compromise", r.compromise),
    ] {
        let Some(p) = point else { continue };
        let run = e.simulate(&h.fuzzy(r.config.alpha, r.config.ku, p.x()))?;
        r.responses.push(summarize(name, p.x(), &run));
        let csv = common.path(&format!("{label}_response_{name}.csv"));
        write_response(&csv, &run)?;
        runs.push((name, run));
    }
    // Fig. 14, 15, 17: the three responses on shared axes.
    let sets: Vec<(String, String, &cosim::runner::RunResult)> = runs
        .iter()
        .map(|(name, run)| (format!("{label}_{name}"), format!("{label}, {name}"), run))
        .collect();
    super::report::response_figures_shared(common, &sets)?;
    output::write_json(&common.path(&format!("{label}_summary.json")), r)?;
    Ok(())
}
