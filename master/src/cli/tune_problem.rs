//! `master tune --problem FILE`: NSGA-II over the variables of a problem file on its system
//! (docs/problems.md).

use std::path::Path;
use std::sync::Arc;

use cosim::runner::{ParamValue, System};
use cosim::system::SystemConfig;
use master::artifacts::{self, Layout};
use master::experiments::Evaluator;
use master::experiments::batch::Columns;
use master::experiments::problem_tune::{self, Fitness, Settings, Tuning};
use master::problem::Problem;
use master::{Error, Result};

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
}

/// Reads the problem at `path` and resolves it on the system `config` (with `--set` applied).
pub fn prepare(problem: Problem, config: SystemConfig) -> Result<Prepared> {
    let base = System::new(config)?;
    let config = problem.prepare(&base)?;
    let system = Arc::new(System::new(config)?);
    // Refuses criteria the system cannot score before anything runs (each evaluator resolves
    // them again on the columns its runs record).
    problem.resolve(&system)?;
    Ok(Prepared { problem, system })
}

/// Reads the problem file at `path` and prepares it on its system (the problem's own, else
/// `--system`, else the embedded loop; with `--set` and `--algorithm` applied); sets the
/// isolation policy of the arguments.
pub fn load(path: &Path, args: &super::args::SystemArgs) -> Result<Prepared> {
    master::logcapture::install();
    master::logcapture::set_echo(args.verbose);
    let problem = Problem::from_file(path)?;
    let mut config = system_config(&problem, args.system.as_deref(), || {
        super::session::load_system(args)
    })?;
    if problem.system.is_some() {
        if let Some(path) = &args.controller {
            master::paper_system::replace_controller(&mut config, path)?;
        }
        config.apply(&args.overrides)?;
        if let Some(a) = args.algorithm {
            config.algorithm = a;
        }
    }
    let prepared = prepare(problem, config)?;
    super::session::set_isolation(args)?;
    Ok(prepared)
}

/// How the candidates of a prepared problem are scored: the evaluators with and without the
/// early stop, the parameters set in every run before the candidate's, and the fingerprints.
pub struct Scoring {
    tuning: Evaluator,
    post: Evaluator,
    fixed: Vec<(cosim::runner::ParamHandle, ParamValue)>,
    early_stop: bool,
    fixed_text: Vec<String>,
    /// The problem's fingerprint on its system ([`Problem::fingerprint`]).
    pub fingerprint: String,
}

impl Scoring {
    /// The scoring of `p`, with the problem's early stop when `early_stop`, and the parameters
    /// `fixed` (by `fmu.variable`).
    pub fn new(p: &Prepared, early_stop: bool, fixed: &[(&str, ParamValue)]) -> Result<Self> {
        let tuning = Evaluator::for_problem(Arc::clone(&p.system), &p.problem, early_stop)?;
        let post = Evaluator::for_problem(Arc::clone(&p.system), &p.problem, false)?;
        let fixed_text = fixed.iter().map(|(v, x)| format!("{v}={x:?}")).collect();
        let fixed = fixed
            .iter()
            .map(|(path, v)| Ok((p.system.parameter(path)?, *v)))
            .collect::<Result<Vec<_>>>()?;
        let fingerprint = p.problem.fingerprint(&tuning.system_text());
        Ok(Scoring {
            tuning,
            post,
            fixed,
            early_stop,
            fixed_text,
            fingerprint,
        })
    }

    /// The fitness of the search (with the early stop).
    pub fn fitness<'a>(&'a self, p: &'a Prepared) -> Result<Fitness<'a>> {
        Fitness::new(&p.problem, &self.tuning, self.fixed.clone())
    }

    /// The fitness of the runs to the end after the search.
    pub fn post<'a>(&'a self, p: &'a Prepared) -> Result<Fitness<'a>> {
        Fitness::new(&p.problem, &self.post, self.fixed.clone())
    }

    /// What scores depend on: the problem on its system, the early stop and the fixed
    /// parameters.
    fn scored_on(&self) -> serde_json::Value {
        serde_json::json!({
            "problem": self.fingerprint,
            "early_stop": self.early_stop,
            "fixed": self.fixed_text,
        })
    }

    /// The fingerprint of every results row of `master evaluate`.
    pub fn rows_fingerprint(&self) -> String {
        master::problem::fingerprint_of(&self.scored_on().to_string())
    }

    /// What a tuning with `settings` depends on beyond --gen: a resume must find the same.
    pub fn identity(&self, settings: &Settings) -> serde_json::Value {
        let mut identity = self.scored_on();
        identity["pop"] = settings.pop.into();
        identity["seed"] = settings.seed.into();
        identity
    }

    /// The identity of an ask/tell run with `settings`.
    pub fn asktell_identity(
        &self,
        p: &Prepared,
        settings: &Settings,
    ) -> Result<master::experiments::asktell::ProblemIdentity> {
        let columns = Columns::of_problem(&p.problem)?;
        Ok(master::experiments::asktell::ProblemIdentity {
            problem: self.rows_fingerprint(),
            label: settings.label.clone(),
            pop: settings.pop,
            seed: settings.seed,
            variables: p.problem.variables.clone(),
            objectives: columns.objectives,
            constraints: columns.constraints,
            hv_reference: p.problem.objectives.iter().map(|o| o.upper).collect(),
        })
    }
}

/// The label of a problem's results: `--label`, else the problem file's name.
pub fn label_of(path: &Path, label: Option<&str>) -> String {
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    label
        .map(str::to_string)
        .or(stem)
        .unwrap_or_else(|| "problem".into())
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
    let scoring = Scoring::new(p, early_stop, fixed)?;
    let fitness = scoring.fitness(p)?;
    let post = scoring.post(p)?;
    let layout = Layout::new(out);
    let label = &settings.label;
    let identity = scoring.identity(settings);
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
    write_and_tell(p, &scoring, &layout, &tuning, &runs)?;
    if tuning.cancelled {
        eprintln!(
            "master: tuning ({label}) interrupted; its files hold the last generation; continue it \
             with the same command and --resume (checkpoint {})",
            layout.checkpoint_json(label).display()
        );
    }
    Ok(tuning)
}

/// Writes the files of `tuning` and prints what it found and where the files are.
pub fn write_and_tell(
    p: &Prepared,
    scoring: &Scoring,
    layout: &Layout,
    tuning: &Tuning,
    runs: &[(String, cosim::runner::RunResult)],
) -> Result<()> {
    let label = &tuning.settings.label;
    artifacts::problem_tune::write(
        layout,
        &p.problem,
        &scoring.fingerprint,
        p.system.config(),
        tuning,
        runs,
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
    Ok(())
}
