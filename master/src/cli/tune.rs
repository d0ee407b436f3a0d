//! `master tune`: step 2 on the paper's problem (nominal or robust) or on a problem file.

use super::prelude::*;

/// Step 2: NSGA-II over [Kp, Kd, Ki, Ka] (bounds 10..70, 0..5) with f1 <= 10, f2 <= 20;
/// writes the Pareto set, min f1, min f2, a compromise and their responses. Resumable.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub run: RunArgs,
    #[command(flatten)]
    pub nsga: NsgaArgs,
    /// Blurring degree (default: the sweep's best in --out, else the paper's 0.5).
    #[arg(long, value_parser = crate::cli::alpha)]
    pub alpha: Option<f64>,
    /// Output scaling factor (default: the sweep's Ku for alpha, else the paper's 44).
    #[arg(long, value_parser = crate::cli::positive)]
    pub ku: Option<f64>,
    /// Continue an interrupted run from its checkpoint in --out (same settings).
    #[arg(long)]
    pub resume: bool,
    #[command(flatten)]
    pub robust: RobustArgs,
    /// Tune the problem of this file instead of the paper's (docs/problems.md): its
    /// variables, objectives, constraints and early stop, on its system (or --system, or
    /// the embedded loop). E.g. master/problems/paper.toml.
    #[arg(long = "problem", value_name = "FILE",
          conflicts_with_all = ["alpha", "ku", "scenarios"])]
    pub problem_file: Option<PathBuf>,
    /// File-name prefix of a problem's results (default: the problem file's name).
    #[arg(long, value_name = "NAME", requires = "problem_file", value_parser = crate::cli::label)]
    pub label: Option<String>,
}

/// `master tune`.
pub fn run(a: &Args) -> Result<bool> {
    if let Some(path) = &a.problem_file {
        return tune_problem(&a.run, &a.nsga, path, a.label.as_deref(), a.resume);
    }
    with_pool(&a.run, |e, c| {
        let set = scenario_set(&a.robust)?;
        tune_with(e, &a.nsga, a.alpha, a.ku, a.resume, set.as_ref(), c).map(|t| !t.cancelled)
    })
}

/// Prints a tuning's outcome; an error when every closed loop failed (the summary, written,
/// says why in `failure_reasons`): such a tuning has no result, whatever its files hold.
pub fn print_tune(t: &TuneResult, common: &Common) -> Result<()> {
    say!(
        "step 2 ({}): {} Pareto points from {} closed loops ({} stopped early, {} failed)",
        t.config.label,
        t.pareto.len(),
        t.evaluations,
        t.early_stops,
        t.failures
    );
    for (name, p) in [
        ("min f1", t.min_f1),
        ("min f2", t.min_f2),
        ("compromise", t.compromise),
    ] {
        if let Some(p) = p {
            say!(
                "  {name:<10} Kp {:.4} Kd {:.4} Ki {:.4} Ka {:.4}: f1 {:.4}, f2 {:.4}",
                p.kp,
                p.kd,
                p.ki,
                p.ka,
                p.f1,
                p.f2
            );
        }
    }
    say!(
        "  wrote {}",
        common
            .path(&format!("{}_pareto.csv", t.config.label))
            .display()
    );
    if t.evaluations > 0 && t.failures == t.evaluations {
        return Err(Error::config(
            &t.config.label,
            format!(
                "every one of the {} closed loops failed, so the tuning has no result; why is in \
                 failure_reasons of {}",
                t.evaluations,
                common
                    .path(&format!("{}_summary.json", t.config.label))
                    .display()
            ),
        ));
    }
    Ok(())
}

/// The scenario set of `--scenarios`/`--aggregate`, if given.
pub fn scenario_set(r: &RobustArgs) -> Result<Option<ScenarioSet>> {
    r.scenarios
        .as_deref()
        .map(|path| {
            Ok(ScenarioSet {
                scenarios: master::experiments::scenarios::load(path)?,
                aggregate: r.aggregate.into(),
            })
        })
        .transpose()
}

/// `tune`, robust over `scenarios` when given (label `it2_robust`).
pub fn tune_with(
    e: &Evaluators,
    nsga: &NsgaArgs,
    alpha: Option<f64>,
    ku: Option<f64>,
    resume: bool,
    scenarios: Option<&ScenarioSet>,
    common: &Common,
) -> Result<TuneResult> {
    let label = if scenarios.is_some() {
        master::paper::labels::IT2_ROBUST
    } else {
        master::paper::labels::IT2
    };
    // A resumed run takes alpha and Ku from the interrupted one (and checks the rest).
    let previous = resume
        .then(|| master::artifacts::tune::saved_identity(&common.layout(), label))
        .flatten();
    let (alpha_given, ku_given) = (alpha.is_some(), ku.is_some());
    let handles = master::experiments::ControllerHandles::new(&e.0)?;
    let no_alpha = handles.alpha.is_none();
    if alpha_given && no_alpha {
        return Err(Error::config(
            "--alpha",
            "the controller FMU has no parameter alpha (a .fis controller, docs/fis.md 9.5): \
             its sets are those of its file; tune it without --alpha",
        ));
    }
    let saved = if (alpha.is_some() || no_alpha) && ku.is_some() {
        None
    } else {
        saved_sweep(common, &e.0)?
    };
    let ku_at = |a: f64| {
        saved
            .as_ref()
            .and_then(|s| s.points.iter().find(|p| (p.alpha - a).abs() < 1e-9))
            .map(|p| p.ku)
    };
    let (alpha, ku) = master::paper::alpha_and_ku(&master::paper::AlphaKuSources {
        given: (alpha, ku),
        resumed: previous.as_ref().map(|p| (p.alpha, p.ku)),
        sweep: saved
            .as_ref()
            .map(|s| (s.best_alpha, &ku_at as master::paper::SweptKu)),
        no_alpha,
    });
    let ku = match ku {
        Some(k) => k,
        None => {
            return Err(Error::config(
                "tune",
                format!(
                    "no Ku for alpha = {}: give --ku, or run `master sweep` into --out first",
                    master::experiments::tune::alpha_text(alpha)
                ),
            ));
        }
    };
    if previous.is_none() && saved.is_some() {
        let from = |given: bool| if given { "given" } else { "from sweep.json" };
        say!(
            "tune: alpha {} ({}), Ku {ku} ({}) in {}",
            master::experiments::tune::alpha_text(alpha),
            from(alpha_given),
            from(ku_given),
            common.out_dir.display()
        );
    }
    let cfg = TuneConfig {
        resume,
        ..nsga.tune_config(label, alpha, ku)
    };
    let evaluator = nsga.evaluator(e);
    let t = match scenarios {
        None => tune_run(evaluator, &cfg, common)?,
        Some(set) => tune_in(&e.0, &cfg, Some((set, evaluator.early_stop_f1)), common)?,
    };
    print_tune(&t, common)?;
    Ok(t)
}

/// `tune --problem FILE`: the problem and its system are read and checked before anything
/// runs.
pub fn tune_problem(
    run: &RunArgs,
    nsga: &NsgaArgs,
    path: &Path,
    label: Option<&str>,
    resume: bool,
) -> Result<bool> {
    let prepared = tune_problem::load(path, &run.system)?;
    let settings = master::experiments::problem_tune::Settings {
        label: tune_problem::label_of(path, label),
        pop: nsga.pop,
        generations: nsga.generations,
        seed: nsga.seed,
    };
    in_pool(run, |common| {
        let bar = Bar::new(common.progress);
        tune_problem::run(
            &prepared,
            &settings,
            !nsga.no_early_stop,
            resume,
            &[],
            &common.out_dir,
            &bar,
            common.cancel.clone(),
        )
        .map(|t| !t.cancelled)
    })
}
