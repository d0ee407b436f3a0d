//! What every command that runs closed loops sets up: the FMU folder (built and packed inside
//! the workspace), the system, the isolation policy, the evaluators, the thread pool and Ctrl-C.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use cosim::runner::System;
use cosim::system::SystemConfig;
use master::artifacts::Layout;
use master::experiments::tune::{TuneConfig, TuneResult};
use master::experiments::{Context, Evaluator};
use master::{Error, Result};

use super::args::{RunArgs, SystemArgs};

/// The source tree this binary was built from, if the master runs inside it: only there may it
/// build and pack missing FMUs itself (an installed binary has no sources to build from).
pub fn workspace() -> Option<PathBuf> {
    let root = fmu_pack::workspace_root().canonicalize().ok()?;
    let cwd = std::env::current_dir().ok()?.canonicalize().ok()?;
    (cwd.starts_with(&root) && root.join("fmu-pack").join("Cargo.toml").is_file()).then_some(root)
}

/// The FMU folder: `--fmu-dir`, else `target/fmu` of the workspace when run inside it, else the
/// folder `fmu` beside the executable (an installed layout).
pub fn fmu_dir(arg: &Option<PathBuf>) -> PathBuf {
    if let Some(d) = arg {
        return d.clone();
    }
    if workspace().is_some() {
        return fmu_pack::default_fmu_dir();
    }
    std::env::current_exe()
        .ok()
        .and_then(|e| e.parent().map(|p| p.join("fmu")))
        .unwrap_or_else(|| PathBuf::from("fmu"))
}

/// The command that makes the FMUs in `dir`, for messages.
pub fn pack_command(dir: &Path) -> String {
    format!(
        "`cargo run --release -p fmu-pack -- {}` in the project's workspace (or `master pack \
         --fmu-dir {0}` run from it)",
        dir.display()
    )
}

/// Builds and packs the project's FMUs into `dir`; only from inside the workspace.
pub fn pack_all(dir: &Path) -> Result<Vec<PathBuf>> {
    if workspace().is_none() {
        return Err(Error::Fmu {
            path: dir.to_path_buf(),
            message: format!(
                "packing needs the project's sources: run {}",
                pack_command(dir)
            ),
        });
    }
    fmu_pack::build_and_pack_all(dir).map_err(|e| Error::Fmu {
        path: dir.to_path_buf(),
        message: format!("packing the FMUs failed: {e}"),
    })
}

/// The system of the arguments. For the embedded one, missing FMUs are built and packed when
/// the master runs inside its workspace, and are an error naming the command otherwise.
pub fn load_system(args: &SystemArgs) -> Result<SystemConfig> {
    let mut config = match &args.system {
        Some(path) => SystemConfig::from_file(path)?,
        None => {
            let dir = fmu_dir(&args.fmu_dir);
            let config = master::paper_system::paper(&dir);
            let missing: Vec<PathBuf> = config
                .fmu
                .iter()
                .map(|f| config.fmu_path(f))
                .filter(|p| !p.is_file())
                .collect();
            if let Some(first) = missing.first() {
                if workspace().is_none() {
                    return Err(Error::Fmu {
                        path: first.clone(),
                        message: format!(
                            "no such FMU file; make the FMUs with {}, or pass --fmu-dir",
                            pack_command(&dir)
                        ),
                    });
                }
                eprintln!(
                    "master: building and packing the FMUs into {}",
                    dir.display()
                );
                pack_all(&dir)?;
            }
            config
        }
    };
    if let Some(path) = &args.controller {
        master::paper_system::replace_controller(&mut config, path)?;
    }
    config.apply(&args.overrides)?;
    if let Some(a) = args.algorithm {
        config.algorithm = a;
    }
    Ok(config)
}

/// Sets the isolation policy of `--isolate`, `--in-process` and `--run-timeout`.
pub fn set_isolation(args: &SystemArgs) -> Result<()> {
    use master::isolate::{Mode, Policy};
    let run_timeout = match args.run_timeout {
        None => None,
        Some(s) if s.is_finite() && s > 0.0 && s <= crate::cli::MAX_RUN_TIMEOUT => {
            Some(std::time::Duration::from_secs_f64(s))
        }
        Some(s) => {
            return Err(Error::config(
                "--run-timeout",
                format!("{s}: must be a positive number of seconds"),
            ));
        }
    };
    let mode = match (args.isolate, args.in_process) {
        (true, _) => Mode::Isolated,
        (_, true) => Mode::InProcess,
        _ => Mode::Auto,
    };
    master::isolate::set_policy(Policy {
        mode,
        run_timeout,
        verbose: args.verbose,
    });
    Ok(())
}

/// Where the command's results go, whether it draws progress bars, and the flag Ctrl-C sets.
#[derive(Clone, Debug)]
pub struct Common {
    /// The output folder.
    pub out_dir: PathBuf,
    /// Draw progress bars.
    pub progress: bool,
    /// Set by Ctrl-C: long runs stop at the next checkpoint.
    pub cancel: Arc<AtomicBool>,
}

impl Common {
    /// A file in the output folder.
    pub fn path(&self, name: &str) -> PathBuf {
        self.out_dir.join(name)
    }

    /// The output folder's layout.
    pub fn layout(&self) -> Layout {
        Layout::new(&self.out_dir)
    }

    /// What an experiment gets: a progress bar (drawn when `progress`) and the cancel flag.
    pub fn context(&self) -> Context {
        Context {
            progress: Arc::new(Bar::new(self.progress)),
            cancel: Arc::clone(&self.cancel),
        }
    }
}

/// One tuning of the paper's step 2, its files written; with `robust` = (scenarios, early
/// stop), over those scenarios, `e` running the front's full runs on the nominal system. The
/// failures of its runs, by kind, are in its summary as `failure_reasons`.
pub fn tune_in(
    e: &Evaluator,
    cfg: &TuneConfig,
    robust: Option<(&master::experiments::scenarios::ScenarioSet, Option<f64>)>,
    common: &Common,
) -> Result<TuneResult> {
    use master::artifacts;
    use master::experiments::tune::{self, Persistence, RunIdentity};
    let layout = common.layout();
    let saved = if cfg.resume {
        Some(artifacts::tune::read_identity(&layout, &cfg.label)?)
    } else {
        None
    };
    let started =
        |identity: &RunIdentity| artifacts::tune::write_identity(&layout, &cfg.label, identity);
    let files = Persistence {
        checkpoint: layout.checkpoint_json(&cfg.label),
        saved,
        started: &started,
    };
    let ctx = common.context();
    let t = match robust {
        None => tune::run(e, cfg, &files, &ctx)?,
        Some((set, early_stop)) => tune::run_robust(e, set, early_stop, cfg, &files, &ctx)?,
    };
    artifacts::tune::write(&layout, &t)?;
    Ok(t.result)
}

/// One nominal tuning (see [`tune_in`]).
pub fn tune_run(e: &Evaluator, cfg: &TuneConfig, common: &Common) -> Result<TuneResult> {
    tune_in(e, cfg, None, common)
}

/// The evaluators of an experiment: without (0) and with (1) the f1 early stop.
pub struct Evaluators(pub Evaluator, pub Evaluator);

pub fn with_pool(
    run: &RunArgs,
    f: impl FnOnce(&Evaluators, &Common) -> Result<bool> + Send,
) -> Result<bool> {
    master::logcapture::install();
    master::logcapture::set_echo(run.system.verbose);
    let config = load_system(&run.system)?;
    // The isolation settings first: an evaluator decides at its making whether its runs go
    // to worker processes, and with which run timeout.
    set_isolation(&run.system)?;
    let evaluators = Evaluators::new(config)?;
    in_pool(run, |common| f(&evaluators, common))
}

impl Evaluators {
    /// The two evaluators of a system.
    pub fn new(config: SystemConfig) -> Result<Self> {
        let system = Arc::new(System::new(config)?);
        Ok(Evaluators(
            Evaluator::new(Arc::clone(&system), None)?,
            Evaluator::new(system, Some(master::paper::LIMITS[0]))?,
        ))
    }
}

/// Runs `f` in the thread pool of `--threads`, with Ctrl-C setting the cancel flag and the
/// output folder made; the workers of isolated runs are stopped at the end.
pub fn in_pool(run: &RunArgs, f: impl FnOnce(&Common) -> Result<bool> + Send) -> Result<bool> {
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&cancel);
    let _ = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            cosim::unpack::remove_this_process_folder();
            std::process::exit(130);
        }
        eprintln!("\nmaster: stopping after this generation (Ctrl-C again to quit at once)");
    });
    let common = Common {
        out_dir: run.out.clone(),
        progress: !run.quiet,
        cancel,
    };
    std::fs::create_dir_all(&common.out_dir).map_err(|e| Error::io(&common.out_dir, e))?;
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = run.threads {
        builder = builder.num_threads(n.max(1));
    }
    let pool = builder
        .build()
        .map_err(|e| Error::config("--threads", e.to_string()))?;
    let result = pool.install(|| f(&common));
    pool.broadcast(|_| master::isolate::stop_this_threads_workers());
    result
}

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
        self.0.set_message(what.to_string());
    }
    fn inc(&self, n: u64) {
        self.0.inc(n);
    }
    fn finish(&self) {
        self.0.finish_and_clear();
    }
}
