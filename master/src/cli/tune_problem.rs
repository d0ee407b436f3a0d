//! `master tune --problem FILE`: NSGA-II over the variables of a problem file on its system
//! (docs/problems.md).

use std::path::Path;
use std::sync::Arc;

use cosim::runner::{ParamValue, System};
use cosim::system::SystemConfig;
use master::artifacts::{self, Layout};
use master::experiments::Evaluator;
use master::experiments::problem_tune::{self, Fitness, Settings, Tuning};
use master::problem::Problem;
use master::{Error, Result};

/// A progress bar for the experiments (hidden when `show` is off).
pub struct Bar(indicatif::ProgressBar, bool);

impl Bar {
    /// A bar that draws when `show`.
    pub fn new(show: bool) -> Self {
        Bar(indicatif::ProgressBar::hidden(), show)
    }
}

impl master::experiments::Progress for Bar {
    fn start(&self, len: u64, what: &str) {
        if self.1 {
            self.0
                .set_draw_target(indicatif::ProgressDrawTarget::stderr());
        }
        self.0.set_length(len);
        self.0.set_position(0);
        self.0.set_style(
            indicatif::ProgressStyle::with_template(
                "{msg:<28} [{bar:40}] {pos}/{len} {elapsed_precise} eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        self.0.set_message(format!("NSGA-II ({what})"));
    }
    fn inc(&self, n: u64) {
        self.0.inc(n);
    }
    fn finish(&self) {
        self.0.finish_and_clear();
    }
}

/// The system a problem is tuned on: the problem's own `system`, else `given` (the command
/// line's `--system` or the embedded loop). Both at once is refused.
pub fn system_config(
    problem: &Problem,
    given_system: Option<&Path>,
    given: impl FnOnce() -> Result<SystemConfig>,
) -> Result<SystemConfig> {
    match (&problem.system, given_system) {
        (Some(own), Some(other)) => Err(Error::config(
            &problem.origin,
            format!(
                "the problem names its system ({}) and --system gives another ({}): give one",
                own.display(),
                other.display()
            ),
        )),
        (Some(own), None) => SystemConfig::from_file(own),
        (None, _) => given(),
    }
}

/// What a tuning through a problem needs, resolved before anything runs.
pub struct Prepared {
    /// The problem.
    pub problem: Problem,
    /// Its system, with the problem's signals recorded.
    pub system: Arc<System>,
    /// Its criteria on that system's columns.
    pub resolved: master::problem::Resolved,
}

/// Reads the problem at `path` and resolves it on the system `config` (with `--set` applied).
pub fn prepare(problem: Problem, config: SystemConfig) -> Result<Prepared> {
    let base = System::new(config)?;
    let config = problem.prepare(&base)?;
    let system = Arc::new(System::new(config)?);
    let resolved = problem.resolve(&system)?;
    Ok(Prepared {
        problem,
        system,
        resolved,
    })
}

/// Runs the tuning with the parameters `fixed` (by `fmu.variable`) set in every run before
/// the candidate's, writes its files and prints where they are.
#[allow(clippy::too_many_arguments)]
pub fn run(
    p: &Prepared,
    settings: &Settings,
    early_stop: bool,
    resume: bool,
    fixed: &[(&str, ParamValue)],
    out: &Path,
    progress: &dyn master::experiments::Progress,
    cancel: Arc<std::sync::atomic::AtomicBool>,
) -> Result<Tuning> {
    let stop = if early_stop {
        p.resolved.stop_rule(&p.problem)
    } else {
        None
    };
    let tuning_evaluator = Evaluator::for_problem(Arc::clone(&p.system), stop)?;
    let post_evaluator = Evaluator::for_problem(Arc::clone(&p.system), None)?;
    let fixed_text: Vec<String> = fixed.iter().map(|(v, x)| format!("{v}={x:?}")).collect();
    let fixed = fixed
        .iter()
        .map(|(path, v)| Ok((p.system.parameter(path)?, *v)))
        .collect::<Result<Vec<_>>>()?;
    let fitness = Fitness::new(&p.problem, &p.resolved, &tuning_evaluator, fixed.clone())?;
    let post = Fitness::new(&p.problem, &p.resolved, &post_evaluator, fixed)?;
    let system_text = tuning_evaluator.system_text();
    let fingerprint = p.problem.fingerprint(&system_text);
    let layout = Layout::new(out);
    let label = &settings.label;
    // What the run depends on beyond --gen: a resume must find the same.
    let identity = serde_json::json!({
        "problem": fingerprint,
        "pop": settings.pop,
        "seed": settings.seed,
        "early_stop": early_stop,
        "fixed": fixed_text,
    });
    let checkpoint = problem_tune::Checkpoint {
        path: layout.checkpoint_json(label),
        resume,
    };
    if resume {
        let path = layout.run_json(label);
        let text = std::fs::read_to_string(&path).map_err(|e| {
            Error::config(
                "tune --resume",
                format!("{}: {e} (it belongs beside the checkpoint)", path.display()),
            )
        })?;
        let saved: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
            Error::config(
                "tune --resume",
                format!("{} cannot be read: {e}", path.display()),
            )
        })?;
        if let Some(key) = ["problem", "pop", "seed", "early_stop", "fixed"]
            .into_iter()
            .find(|k| saved[*k] != identity[*k])
        {
            return Err(Error::config(
                "tune --resume",
                format!(
                    "the interrupted run had another {key} ({} here, {} there); resume with the \
                     same problem, system and settings",
                    identity[key], saved[key]
                ),
            ));
        }
        if !checkpoint.path.is_file() {
            return Err(Error::config(
                "tune --resume",
                format!("no checkpoint at {}", checkpoint.path.display()),
            ));
        }
    } else {
        std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
        master::output::write_json(&layout.run_json(label), &identity)?;
    }
    let (tuning, runs) = problem_tune::run(
        &fitness,
        &post,
        settings,
        Some(&checkpoint),
        progress,
        cancel,
    )?;
    artifacts::problem_tune::write(
        &layout,
        &p.problem,
        &fingerprint,
        p.system.config(),
        &tuning,
        &runs,
    )?;
    say!(
        "tune ({label}): {} feasible Pareto points of {} candidates ({} stopped early, {} failed)",
        tuning.pareto.len(),
        tuning.evaluations,
        tuning.statistics.early_stops,
        tuning.statistics.failures
    );
    for (name, point) in &tuning.best {
        say!("  {name}: x = {:?}, objectives = {:?}", point.x, point.f);
    }
    if tuning.pareto.is_empty() {
        say!("  no candidate met every constraint");
    }
    say!("  wrote {}", layout.pareto_csv(label).display());
    say!("  wrote {}", layout.summary_json(label).display());
    if tuning.cancelled {
        eprintln!(
            "master: tuning ({label}) interrupted; its files hold the last generation; continue it \
             with the same command and --resume (checkpoint {})",
            layout.checkpoint_json(label).display()
        );
    }
    Ok(tuning)
}
