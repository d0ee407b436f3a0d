//! `master`: the command line of the co-simulation master. See `master --help`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use clap::{Parser, Subcommand};
use cosim::runner::{Runner, StepControl, System};
use cosim::system::Algorithm;
use master::experiments::Common;
use master::experiments::Evaluator;
use master::experiments::baseline::{PidConfig, PidResult};
use master::experiments::robustness::{self, RobustnessResult};
use master::experiments::scenarios::ScenarioSet;
use master::experiments::sweep::{KuRule, SweepConfig, SweepResult};
use master::experiments::tune::{TuneConfig, TuneResult};
use master::objectives::{self, ObjectiveColumns};
use master::paper_system::PAPER_SYSTEM;
use master::{Error, Result, output};

/// `println!` that ends the process quietly when its reader has gone (`master ... | head`), as
/// command-line tools do, instead of panicking on the broken pipe. Result files are written
/// before anything is printed, so nothing is lost.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let mut out = std::io::stdout().lock();
        if let Err(e) = writeln!(out, $($arg)*)
            && e.kind() == std::io::ErrorKind::BrokenPipe
        {
            cosim::unpack::remove_this_process_folder();
            std::process::exit(0);
        }
    }};
}

mod cli;

use cli::args::{NsgaArgs, NsgaTellArgs, ProblemArgs, RobustArgs, RunArgs, SystemArgs};
use cli::session::{
    Evaluators, fmu_dir, in_pool, load_system, pack_all, set_isolation, tune_run, with_pool,
};

/// FMI 2.0 co-simulation master for the PID-type IT2 fuzzy controller and the Delta robot
/// (Lu & Liu 2016). Without --system it runs the paper's closed loop: the controller FMU
/// (it2flc_controller.fmu) and the plant FMU (delta_robot.fmu), which it finds in the FMU
/// directory or builds and packs there on first use.
#[derive(Parser)]
#[command(name = "master", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Step 1 of the paper: blurring degree alpha from 0 to 1 (Ki = 0, Ka = Kp = Kd = 1) and
    /// Ku for each. By default Ku = Ku_crit / 2 (gain margin 2): Ku_crit, the smallest Ku at which
    /// the loop is not stable (the run fails or f2 jumps 1.5-fold), by a 33-point log scan over
    /// [1, 1e4] and bisection to 1 %. The chosen alpha has the least summed RMSE at its Ku.
    /// Writes sweep.csv/json, Fig. 9, Ku(alpha), control surfaces and input sets
    /// (docs/model.md section 3.3).
    Sweep {
        #[command(flatten)]
        run: RunArgs,
        /// Step of alpha.
        #[arg(long, default_value_t = 0.05, value_parser = cli::alpha_step)]
        alpha_step: f64,
        /// How Ku is chosen per alpha: `margin` (Ku_crit / 2) or `search` (the Ku minimising
        /// the summed RMSE in [1, 1000], the first reading; its margin Ku_crit / Ku is reported).
        #[arg(long, value_enum, default_value = "margin")]
        ku_rule: KuRule,
    },
    /// Step 2: NSGA-II over [Kp, Kd, Ki, Ka] (bounds 10..70, 0..5) with f1 <= 10, f2 <= 20;
    /// writes the Pareto set, min f1, min f2, a compromise and their responses. Resumable.
    Tune {
        #[command(flatten)]
        run: RunArgs,
        #[command(flatten)]
        nsga: NsgaArgs,
        /// Blurring degree (default: the sweep's best in --out, else the paper's 0.5).
        #[arg(long, value_parser = cli::alpha)]
        alpha: Option<f64>,
        /// Output scaling factor (default: the sweep's Ku for alpha, else the paper's 44).
        #[arg(long, value_parser = cli::positive)]
        ku: Option<f64>,
        /// Continue an interrupted run from its checkpoint in --out (same settings).
        #[arg(long)]
        resume: bool,
        #[command(flatten)]
        robust: RobustArgs,
        /// Tune the problem of this file instead of the paper's (docs/problems.md): its
        /// variables, objectives, constraints and early stop, on its system (or --system, or
        /// the embedded loop). E.g. master/problems/paper.toml.
        #[arg(long = "problem", value_name = "FILE",
              conflicts_with_all = ["alpha", "ku", "resume", "scenarios"])]
        problem_file: Option<PathBuf>,
        /// File-name prefix of a problem's results (default: the problem file's name).
        #[arg(long, value_name = "NAME", requires = "problem_file", value_parser = cli::label)]
        label: Option<String>,
    },
    /// Score the gain vectors of a candidates file (header Kp,Kd,Ki,Ka) as `tune` does and write
    /// them with f1, f2, violation, status (ok / stopped_early / failed) and the FMU's message;
    /// `--slice I/N` scores the I-th of N contiguous parts (0-based). See docs/scale-out.md.
    Evaluate {
        #[command(flatten)]
        system: SystemArgs,
        /// The candidates (CSV, header Kp,Kd,Ki,Ka).
        #[arg(long, value_name = "FILE")]
        candidates: PathBuf,
        /// The results file to write (CSV).
        #[arg(long, value_name = "FILE")]
        out: PathBuf,
        /// Only part I of N contiguous parts (I in 0..N: a Slurm array or indexed-job index).
        #[arg(long, value_name = "I/N")]
        slice: Option<master::experiments::batch::Slice>,
        #[command(flatten)]
        problem: ProblemArgs,
        /// Worker threads (default: all cores).
        #[arg(long, value_parser = cli::threads)]
        threads: Option<usize>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Ask/tell step 2: create or continue the state in --state and write the next
    /// generation's candidates (DIR/candidates.csv); after the last generation write the final
    /// front as `tune` does. Same options as `tune`; see docs/scale-out.md.
    Ask {
        #[command(flatten)]
        system: SystemArgs,
        /// The state folder (also where the final front goes).
        #[arg(long, value_name = "DIR")]
        state: PathBuf,
        #[command(flatten)]
        nsga: NsgaTellArgs,
        #[command(flatten)]
        problem: ProblemArgs,
        /// Worker threads for the front's full runs at the end (default: all cores).
        #[arg(long, value_parser = cli::threads)]
        threads: Option<usize>,
        /// No progress bars.
        #[arg(long)]
        quiet: bool,
    },
    /// Ask/tell step 2: merge the results of `evaluate` (every candidate of the generation
    /// exactly once) into the state in --state and advance one generation.
    Tell {
        /// The state folder.
        #[arg(long, value_name = "DIR")]
        state: PathBuf,
        /// Results files of `master evaluate`.
        #[arg(required = true, value_name = "RESULTS")]
        results: Vec<PathBuf>,
    },
    /// Baselines: the PSO-tuned PID on f1 and the type-1 FLC (alpha = 0) tuned by NSGA-II.
    Baseline {
        #[command(flatten)]
        run: RunArgs,
        #[command(flatten)]
        nsga: NsgaArgs,
        /// PSO swarm size.
        #[arg(long, default_value_t = 40, value_parser = cli::count(1))]
        pid_swarm: usize,
        /// PSO iterations.
        #[arg(long, default_value_t = 100, value_parser = cli::count(1))]
        pid_iterations: usize,
        /// Ku of the type-1 FLC (default: the sweep's Ku at alpha = 0 in --out, else a 1-D search).
        #[arg(long, value_parser = cli::positive)]
        ku_type1: Option<f64>,
    },
    /// The robustness study (docs/model.md 3.7): the reported controllers (IT2 min f1, IT2
    /// usable compromise, type-1 min f1, PSO PID) of a finished paper/tune/baseline folder, run
    /// without re-tuning in each scenario (nominal, payload 0/2/3 kg, friction x2/x4, arms +5 %
    /// and rods -5 %, sensor noise, one-step delay, 2 ms sampling).
    Robustness {
        #[command(flatten)]
        run: RunArgs,
        /// The folder with it2_summary.json, type1_summary.json, pid_summary.json (default:
        /// --out).
        #[arg(long, value_name = "DIR")]
        from: Option<PathBuf>,
        /// Only these scenarios (comma-separated ids: nominal, payload-0kg, payload-2kg,
        /// payload-3kg, friction-x2, friction-x4, geometry, noise, delay, sampling-2ms); the
        /// nominal one always runs.
        #[arg(long, value_delimiter = ',')]
        scenarios: Vec<String>,
    },
    /// The whole paper with its settings: sweep, step 2 at our alpha and Ku and at the paper's
    /// (0.5, 44), baselines, the robustness study, and report.md with the paper's tables and
    /// figures beside ours.
    Paper {
        #[command(flatten)]
        run: RunArgs,
        #[command(flatten)]
        nsga: NsgaArgs,
        /// Step of alpha in the sweep.
        #[arg(long, default_value_t = 0.05, value_parser = cli::alpha_step)]
        alpha_step: f64,
        /// PSO swarm size.
        #[arg(long, default_value_t = 40, value_parser = cli::count(1))]
        pid_swarm: usize,
        /// PSO iterations.
        #[arg(long, default_value_t = 100, value_parser = cli::count(1))]
        pid_iterations: usize,
    },
    /// Run one closed loop, write its CSV (time, q, qd, tau, U, x, y, z, q_ref) and print f1, f2.
    Simulate {
        #[command(flatten)]
        system: SystemArgs,
        /// Result CSV (a JSON summary is written beside it as <out>.json).
        #[arg(long, default_value = "run.csv")]
        out: PathBuf,
    },
    /// Write the reference trajectory (docs/model.md 3.1): time, q_ref_1..3, qd_ref_1..3.
    Reference {
        /// Output CSV.
        #[arg(long, default_value = "reference.csv")]
        out: PathBuf,
        /// Sample step (s).
        #[arg(long, default_value_t = 1e-3, value_parser = cli::positive)]
        step: f64,
        /// End time (s).
        #[arg(long, default_value_t = 4.0, value_parser = cli::positive)]
        stop_time: f64,
    },
    /// Print the embedded system description (the paper's closed loop) as TOML.
    System,
    /// Write the system (the embedded closed loop, or --system) as an SSP 1.0 archive:
    /// SystemStructure.ssd and the FMUs under resources/; a connection to a parameter is
    /// written as the parameter's value at the start time (see cosim/README.md).
    ExportSsp {
        #[command(flatten)]
        system: SystemArgs,
        /// The .ssp to write.
        #[arg(long, value_name = "FILE")]
        out: PathBuf,
    },
    /// Benchmark: the 4 s closed loop through FMI against direct library calls, interleaved in
    /// one run; prints medians, their ratio and closed loops per second on one core.
    Bench {
        #[command(flatten)]
        system: SystemArgs,
        /// Repetitions of each loop.
        #[arg(long, default_value_t = 21, value_parser = cli::count(1))]
        repeats: usize,
        /// Instead: tuning throughput, a batch of this many candidates on 1 and 2 threads, and
        /// with and without the f1 early stop.
        #[arg(long, value_name = "CANDIDATES", value_parser = cli::count(1))]
        tuning: Option<usize>,
    },
    /// Serve closed-loop runs to a master over stdin/stdout (started by isolation).
    #[command(hide = true)]
    Worker,
    /// Build the FMU crates and pack the .fmu files (from inside the project's workspace).
    Pack {
        /// Output directory (default: target/fmu).
        #[arg(long, value_name = "DIR")]
        fmu_dir: Option<PathBuf>,
    },
}

#[derive(serde::Serialize)]
struct Summary<'a> {
    complete: bool,
    error: Option<String>,
    rows: usize,
    stop_time_reached: f64,
    f1: Option<f64>,
    f2: Option<f64>,
    rmse: Option<[f64; 3]>,
    /// The FMU that ended the run by asking to terminate, and when.
    #[serde(skip_serializing_if = "Option::is_none")]
    terminated_by: Option<(String, f64)>,
    algorithm: Algorithm,
    system: &'a str,
}

fn simulate(args: &SystemArgs, out: &Path) -> Result<bool> {
    master::logcapture::install();
    master::logcapture::set_echo(args.verbose);
    let config = load_system(args)?;
    let label = config.origin.label.clone();
    let algorithm = config.algorithm;
    let system = Arc::new(System::new(config)?);
    set_isolation(args)?;
    let run = match master::isolate::for_system(&system)? {
        Some(isolation) => isolation.run(&[], None)?,
        None => Runner::new(Arc::clone(&system))?.run(&[], &mut |_, _| StepControl::Continue),
    };
    output::write_csv(out, &run.columns, &run.data)?;
    // A run that did not reach its stop time has no objectives: its partial sums are no score.
    let objectives = ObjectiveColumns::find(&run.columns)
        .filter(|_| run.complete)
        .map(|c| objectives::compute(&run, &c));
    let rows = run.n_rows();
    let summary = Summary {
        complete: run.complete,
        error: run.error.as_ref().map(|e| e.to_string()),
        rows,
        stop_time_reached: if rows > 0 {
            run.row(rows - 1)[0]
        } else {
            f64::NAN
        },
        f1: objectives.map(|o| o.f1),
        f2: objectives.map(|o| o.f2),
        rmse: objectives.map(|o| o.rmse),
        terminated_by: run.terminated_by.clone(),
        algorithm,
        system: &label,
    };
    let json = PathBuf::from(format!("{}.json", out.display()));
    output::write_json(&json, &summary)?;
    if let Some(e) = &run.error {
        eprintln!("master: the run stopped: {e}");
        if rows > 0 {
            eprintln!(
                "master: {} rows up to t = {} kept in {} (marked incomplete in {})",
                rows,
                summary.stop_time_reached,
                out.display(),
                json.display()
            );
        } else {
            eprintln!(
                "master: no row was recorded; {} has the header only (marked incomplete in {})",
                out.display(),
                json.display()
            );
        }
    }
    if let Some(o) = objectives {
        say!("f1 (ITAE)        = {:.6}", o.f1);
        say!("f2 (mean |tau|)  = {:.6} N m", o.f2);
        say!(
            "RMSE per joint   = {:.6e} {:.6e} {:.6e} rad",
            o.rmse[0],
            o.rmse[1],
            o.rmse[2]
        );
    }
    if let Some((fmu, t)) = &run.terminated_by {
        say!(
            "the FMU {fmu} asked to end the simulation at t = {t} s (fmi2Terminated): a clean end"
        );
    }
    say!(
        "wrote {} ({rows} rows) and {}",
        out.display(),
        json.display()
    );
    Ok(run.complete || (run.terminated_by.is_some() && run.error.is_none()))
}

fn sweep(e: &Evaluator, alpha_step: f64, common: &Common) -> Result<SweepResult> {
    sweep_with_rule(e, alpha_step, KuRule::Margin, common)
}

/// Step 1 with the given Ku rule; prints the chosen alpha, Ku and the margin.
fn sweep_with_rule(
    e: &Evaluator,
    alpha_step: f64,
    ku_rule: KuRule,
    common: &Common,
) -> Result<SweepResult> {
    let cfg = SweepConfig {
        alpha_step,
        ku_rule,
        ..Default::default()
    };
    let r = master::experiments::sweep::run(e, &cfg, common)?;
    let best = r.best();
    say!(
        "step 1 ({} rule): best alpha = {:.2}, Ku = {:.4}, Ku_crit = {}, summed RMSE = {:.6} rad \
         (paper: alpha 0.5, Ku 44){}",
        match ku_rule {
            KuRule::Margin => "margin",
            KuRule::Search => "search",
        },
        r.best_alpha,
        r.best_ku,
        best.and_then(|p| p.ku_crit)
            .map_or("not found".to_string(), |k| format!("{k:.4}")),
        r.best_rmse_sum,
        if r.best_alpha_on_bound {
            "; alpha on a bound of [0, 1]"
        } else {
            ""
        }
    );
    // Over the alphas whose Ku is not on a bound.
    let margins: Vec<f64> = r
        .points
        .iter()
        .filter(|p| p.ku_on_bound.is_none())
        .filter_map(|p| p.margin)
        .collect();
    if let (Some(lo), Some(hi)) = (
        margins.iter().copied().reduce(f64::min),
        margins.iter().copied().reduce(f64::max),
    ) {
        say!(
            "  margin Ku_crit / Ku: {lo:.3} to {hi:.3} over {} alphas",
            margins.len()
        );
    }
    for p in r.points.iter().filter(|p| !p.ku_crit_found) {
        say!(
            "  note: at alpha {:.2} no Ku_crit below {} (Ku = {:.1})",
            p.alpha,
            cfg.scan_bounds.1,
            p.ku
        );
    }
    for p in r
        .points
        .iter()
        .filter(|p| ku_rule == KuRule::Search && p.ku_on_bound.is_some())
    {
        say!(
            "  note: at alpha {:.2} the best Ku sits on the {} bound",
            p.alpha,
            p.ku_on_bound.as_deref().unwrap_or("?")
        );
    }
    say!(
        "  {} closed loops in {:.1} s; wrote {}",
        r.evaluations(),
        r.wall_seconds,
        common.path("sweep.csv").display()
    );
    Ok(r)
}

/// The sweep in the output folder, if any, for taking alpha and Ku from: an error if it was
/// made for another system than `e`'s (its Ku would belong to another loop).
fn saved_sweep(common: &Common, e: &Evaluator) -> Result<Option<SweepResult>> {
    let path = common.path("sweep.json");
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(None);
    };
    let sweep: SweepResult = serde_json::from_str(&text).map_err(|err| {
        Error::config(
            path.display().to_string(),
            format!("cannot be read ({err}); give --alpha and --ku, or sweep again"),
        )
    })?;
    let system = e.system_text();
    if !sweep.system.is_empty() && sweep.system != system {
        return Err(Error::config(
            path.display().to_string(),
            "this sweep was made for another system (FMUs, parameters, --set or algorithm), so \
             its alpha and Ku are not this loop's: give --alpha and --ku, or sweep this system \
             into another --out",
        ));
    }
    Ok(Some(sweep))
}

/// Prints a tuning's outcome; an error when every closed loop failed (the summary, written,
/// says why in `failure_reasons`): such a tuning has no result, whatever its files hold.
fn print_tune(t: &TuneResult, common: &Common) -> Result<()> {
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

fn tune(
    e: &Evaluators,
    nsga: &NsgaArgs,
    alpha: Option<f64>,
    ku: Option<f64>,
    resume: bool,
    common: &Common,
) -> Result<TuneResult> {
    tune_with(e, nsga, alpha, ku, resume, None, common)
}

/// The scenario set of `--scenarios`/`--aggregate`, if given.
fn scenario_set(r: &RobustArgs) -> Result<Option<ScenarioSet>> {
    r.scenarios
        .as_deref()
        .map(|path| {
            Ok(ScenarioSet {
                scenarios: master::experiments::scenarios::load(path)?,
                aggregate: r.aggregate,
            })
        })
        .transpose()
}

/// `tune`, robust over `scenarios` when given (label `it2_robust`).
fn tune_with(
    e: &Evaluators,
    nsga: &NsgaArgs,
    alpha: Option<f64>,
    ku: Option<f64>,
    resume: bool,
    scenarios: Option<&ScenarioSet>,
    common: &Common,
) -> Result<TuneResult> {
    let label = if scenarios.is_some() {
        "it2_robust"
    } else {
        "it2"
    };
    // A resumed run takes alpha and Ku from the interrupted one (and checks the rest).
    let previous = resume
        .then(|| master::experiments::tune::saved_identity(common, label))
        .flatten();
    let (alpha_given, ku_given) = (alpha.is_some(), ku.is_some());
    let saved = if alpha.is_some() && ku.is_some() {
        None
    } else {
        saved_sweep(common, &e.0)?
    };
    let alpha = alpha
        .or(previous.as_ref().map(|p| p.alpha))
        .or(saved.as_ref().map(|s| s.best_alpha))
        .unwrap_or(master::paper::PAPER_ALPHA);
    let swept_ku = saved
        .as_ref()
        .and_then(|s| s.points.iter().find(|p| (p.alpha - alpha).abs() < 1e-9))
        .map(|p| p.ku);
    let ku = match ku
        .or(previous.as_ref().map(|p| p.ku))
        .or(swept_ku)
        .or(master::paper::paper_ku(alpha))
    {
        Some(k) => k,
        None => {
            return Err(Error::config(
                "tune",
                format!(
                    "no Ku for alpha = {alpha}: give --ku, or run `master sweep` into --out first"
                ),
            ));
        }
    };
    if previous.is_none() && saved.is_some() {
        let from = |given: bool| if given { "given" } else { "from sweep.json" };
        say!(
            "tune: alpha {alpha} ({}), Ku {ku} ({}) in {}",
            from(alpha_given),
            from(ku_given),
            common.out_dir.display()
        );
    }
    let cfg = TuneConfig {
        label: label.into(),
        alpha,
        ku,
        pop: nsga.pop,
        generations: nsga.generations,
        seed: nsga.seed,
        resume,
    };
    let evaluator = if nsga.no_early_stop { &e.0 } else { &e.1 };
    let t = match scenarios {
        None => tune_run(evaluator, &cfg, common)?,
        Some(set) => {
            master::experiments::tune::run_robust(&e.0, set, evaluator.early_stop_f1, &cfg, common)?
        }
    };
    print_tune(&t, common)?;
    Ok(t)
}

/// `tune --problem FILE`: the problem and its system are read and checked before anything
/// runs.
fn tune_problem(run: &RunArgs, nsga: &NsgaArgs, path: &Path, label: Option<&str>) -> Result<bool> {
    master::logcapture::install();
    master::logcapture::set_echo(run.system.verbose);
    let problem = master::problem::Problem::from_file(path)?;
    let mut config =
        cli::tune_problem::system_config(&problem, run.system.system.as_deref(), || {
            load_system(&run.system)
        })?;
    if problem.system.is_some() {
        config.apply(&run.system.overrides)?;
        if let Some(a) = run.system.algorithm {
            config.algorithm = a;
        }
    }
    let prepared = cli::tune_problem::prepare(problem, config)?;
    set_isolation(&run.system)?;
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    let settings = master::experiments::problem_tune::Settings {
        label: label
            .map(str::to_string)
            .or(stem)
            .unwrap_or_else(|| "problem".into()),
        pop: nsga.pop,
        generations: nsga.generations,
        seed: nsga.seed,
    };
    in_pool(run, |common| {
        let bar = cli::tune_problem::Bar::new(common.progress);
        cli::tune_problem::run(
            &prepared,
            &settings,
            !nsga.no_early_stop,
            &[],
            &common.out_dir,
            &bar,
            common.cancel.clone(),
        )
        .map(|t| !t.cancelled)
    })
}

/// alpha and Ku of `evaluate` and `ask`: as given, else the paper's 0.5 and 44.
fn alpha_ku(p: &ProblemArgs) -> Result<(f64, f64)> {
    let alpha = p.alpha.unwrap_or(master::paper::PAPER_ALPHA);
    let ku = match p.ku.or(master::paper::paper_ku(alpha)) {
        Some(k) => k,
        None => {
            return Err(Error::config(
                "--ku",
                format!("no Ku for alpha = {alpha}: give --ku"),
            ));
        }
    };
    Ok((alpha, ku))
}

/// The folder of a file argument (for `with_pool`).
fn folder_of(path: &Path) -> PathBuf {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// `master evaluate`.
fn evaluate(
    e: &Evaluators,
    candidates: &Path,
    out: &Path,
    slice: Option<master::experiments::batch::Slice>,
    p: &ProblemArgs,
    common: &Common,
) -> Result<bool> {
    use master::experiments::batch;
    use master::experiments::tune::{Fitness, Status};
    let (alpha, ku) = alpha_ku(p)?;
    let set = scenario_set(&p.robust)?;
    let xs = batch::read_candidates(candidates)?;
    let slice = slice.unwrap_or(batch::Slice::WHOLE);
    let evaluator = if p.no_early_stop { &e.0 } else { &e.1 };
    let owned;
    let fitness = match &set {
        None => Fitness::nominal(evaluator, alpha, ku)?,
        Some(set) => {
            owned = master::experiments::scenarios::evaluators(
                e.0.system().config(),
                set,
                evaluator.early_stop_f1,
            )?;
            Fitness::robust(&owned, set, alpha, ku)?
        }
    };
    let problem = master::experiments::tune::problem_fingerprint(
        alpha,
        ku,
        evaluator.early_stop_f1,
        &e.0.system_text(),
        set.as_ref(),
    );
    let start = std::time::Instant::now();
    let rows = batch::evaluate(&fitness, &xs, slice, &problem, common)?;
    batch::write_results(out, &rows)?;
    let count = |s: Status| rows.iter().filter(|r| r.status == s).count();
    say!(
        "evaluate: slice {slice}, rows {:?} of {}: {} candidates x {} closed loops in {:.2} s \
         ({} ok, {} stopped early, {} failed); wrote {}",
        slice.rows(xs.len()),
        xs.len(),
        rows.len(),
        fitness.runs(),
        start.elapsed().as_secs_f64(),
        count(Status::Ok),
        count(Status::StoppedEarly),
        count(Status::Failed),
        out.display()
    );
    Ok(true)
}

/// `master ask`.
fn ask(e: &Evaluators, nsga: &NsgaTellArgs, p: &ProblemArgs, common: &Common) -> Result<bool> {
    use master::experiments::asktell::{self, Asked};
    let (alpha, ku) = alpha_ku(p)?;
    let set = scenario_set(&p.robust)?;
    let cfg = TuneConfig {
        label: if set.is_some() { "it2_robust" } else { "it2" }.into(),
        alpha,
        ku,
        pop: nsga.pop,
        generations: nsga.generations,
        seed: nsga.seed,
        resume: false,
    };
    let evaluator = if p.no_early_stop { &e.0 } else { &e.1 };
    // The front's full runs afterwards on the evaluator `tune` uses for them.
    let post = if set.is_some() { &e.0 } else { evaluator };
    match asktell::ask(post, &cfg, evaluator.early_stop_f1, set.as_ref(), common)? {
        Asked::Candidates {
            generation,
            count,
            path,
        } => say!(
            "ask: generation {generation} of {}: {count} candidates in {}",
            nsga.generations,
            path.display()
        ),
        Asked::Finished(t) => {
            say!(
                "ask: finished ({} generations); the final front is written as `tune` writes it",
                nsga.generations
            );
            print_tune(&t, common)?;
        }
    }
    Ok(true)
}

/// `master tell`.
fn tell(state: &Path, results: &[PathBuf]) -> Result<bool> {
    let generation = master::experiments::asktell::tell(state, results)?;
    let s = master::experiments::asktell::load(state)?;
    say!(
        "tell: generation {generation} of {} done ({} evaluations); next: master ask --state {}",
        s.generations,
        s.checkpoint.state.evaluations,
        state.display()
    );
    Ok(true)
}

fn baseline(
    e: &Evaluators,
    nsga: &NsgaArgs,
    pid_swarm: usize,
    pid_iterations: usize,
    ku_type1: Option<f64>,
    common: &Common,
) -> Result<(PidResult, TuneResult)> {
    let cfg = PidConfig {
        swarm: pid_swarm,
        iterations: pid_iterations,
        seed: nsga.seed,
        ..Default::default()
    };
    let pid = master::experiments::baseline::pid(&e.0, &cfg, common)?;
    say!(
        "baseline PID (PSO on f1): Kp {:.3} Ki {:.3} Kd {:.4}: f1 {:.4}, f2 {:.4}{}",
        pid.gains[0],
        pid.gains[1],
        pid.gains[2],
        pid.f1,
        pid.f2,
        if pid.on_bound.is_empty() {
            String::new()
        } else {
            format!(" (on a bound: {})", pid.on_bound.join(", "))
        }
    );
    let swept = match ku_type1 {
        Some(_) => None,
        None => saved_sweep(common, &e.0)?.and_then(|s| s.at(0.0).map(|p| p.ku)),
    };
    let ku = match ku_type1.or(swept) {
        Some(k) => k,
        None => {
            let cfg = SweepConfig {
                alpha_step: 1.0,
                ..Default::default()
            };
            let scratch = Common {
                out_dir: common.path("type1_step1"),
                ..common.clone()
            };
            master::experiments::sweep::run(&e.0, &cfg, &scratch)?
                .at(0.0)
                .map(|p| p.ku)
                .unwrap_or(master::paper::PAPER_KU)
        }
    };
    let cfg = TuneConfig {
        label: "type1".into(),
        alpha: 0.0,
        ku,
        pop: nsga.pop,
        generations: nsga.generations,
        seed: nsga.seed,
        resume: false,
    };
    let evaluator = if nsga.no_early_stop { &e.0 } else { &e.1 };
    let t = tune_run(evaluator, &cfg, common)?;
    print_tune(&t, common)?;
    Ok((pid, t))
}

/// `master robustness`: the controllers of `from` in the chosen scenarios.
fn robustness_study(
    e: &Evaluators,
    controllers: &[robustness::Controller],
    ids: &[String],
    common: &Common,
) -> Result<RobustnessResult> {
    let base = e.0.system().config();
    let scenarios = robustness::select(&robustness::scenarios(base), ids)?;
    let r = robustness::run(base, controllers, &scenarios, common)?;
    say!(
        "robustness: {} controllers x {} scenarios, {} runs failed",
        r.controllers.len(),
        r.scenarios.len(),
        r.rows.iter().filter(|x| !x.completed).count()
    );
    for d in &r.degradation {
        let show = |v: Option<f64>| v.map_or("unbounded".to_string(), |v| format!("{v:.3}"));
        if d.scenarios == 0 {
            say!(
                "  {:<22} no perturbed scenario was run: no ratio",
                d.controller
            );
            continue;
        }
        say!(
            "  {:<22} median f1 ratio {}, worst {} ({} of {} perturbed scenarios failed)",
            d.controller,
            show(d.median_ratio),
            show(d.worst_ratio),
            d.failed,
            d.scenarios
        );
    }
    say!("  verdict: {}", r.verdict);
    say!("  wrote {}", common.path("robustness.csv").display());
    Ok(r)
}

fn robustness_command(
    e: &Evaluators,
    from: Option<&Path>,
    ids: &[String],
    common: &Common,
) -> Result<bool> {
    let dir = from.unwrap_or(&common.out_dir);
    let controllers = robustness::controllers_from(dir)?;
    let r = robustness_study(e, &controllers, ids, common)?;
    output::write_atomic(
        &common.path("robustness.md"),
        robustness::report_section(&r, "").as_bytes(),
    )?;
    Ok(true)
}

fn paper(
    e: &Evaluators,
    nsga: &NsgaArgs,
    alpha_step: f64,
    pid_swarm: usize,
    pid_iterations: usize,
    common: &Common,
) -> Result<bool> {
    let start = std::time::Instant::now();
    let s = sweep(&e.0, alpha_step, common)?;
    // Step 2 at our step-1 alpha and Ku, then at the paper's (docs/model.md 3.4).
    let t = tune(e, nsga, Some(s.best_alpha), Some(s.best_ku), false, common)?;
    if t.cancelled {
        return Ok(false);
    }
    let cfg = TuneConfig {
        label: "it2_paper".into(),
        alpha: master::paper::PAPER_ALPHA,
        ku: master::paper::PAPER_KU,
        pop: nsga.pop,
        generations: nsga.generations,
        seed: nsga.seed,
        resume: false,
    };
    let evaluator = if nsga.no_early_stop { &e.0 } else { &e.1 };
    let t_paper = tune_run(evaluator, &cfg, common)?;
    print_tune(&t_paper, common)?;
    if t_paper.cancelled {
        return Ok(false);
    }
    // Step 2 at the paper's alpha and Ku with the tracking constraint the paper lacks
    // (master/problems/paper_usable.toml): every point of its front tracks within 1 deg.
    let usable =
        master::problem::Problem::parse(master::problem::PAPER_USABLE, "paper_usable.toml")?;
    let usable = cli::tune_problem::prepare(usable, e.0.system().config().clone())?;
    let t_usable = cli::tune_problem::run(
        &usable,
        &master::experiments::problem_tune::Settings {
            label: "it2_usable".into(),
            pop: nsga.pop,
            generations: nsga.generations,
            seed: nsga.seed,
        },
        !nsga.no_early_stop,
        &[
            ("controller.mode", cosim::runner::ParamValue::Integer(0)),
            (
                "controller.alpha",
                cosim::runner::ParamValue::Real(cfg.alpha),
            ),
            ("controller.Ku", cosim::runner::ParamValue::Real(cfg.ku)),
        ],
        &common.out_dir,
        &cli::tune_problem::Bar::new(common.progress),
        common.cancel.clone(),
    )?;
    if t_usable.cancelled {
        return Ok(false);
    }
    let (pid, type1) = baseline(
        e,
        nsga,
        pid_swarm,
        pid_iterations,
        s.at(0.0).map(|p| p.ku),
        common,
    )?;
    if type1.cancelled {
        eprintln!("master: paper interrupted; report.md not written");
        return Ok(false);
    }
    let controllers = robustness::controllers(Some(&t), Some(&type1), Some(&pid));
    let rob = robustness_study(e, &controllers, &[], common)?;
    let wall = start.elapsed().as_secs_f64();
    master::experiments::report::write(
        common,
        &master::experiments::report::ReportInputs {
            sweep: Some(&s),
            it2: Some(&t),
            it2_paper: Some(&t_paper),
            it2_usable: Some((&usable.problem, &t_usable)),
            type1: Some(&type1),
            pid: Some(&pid),
            robustness: Some(&rob),
            wall_seconds: wall,
        },
    )?;
    say!(
        "paper: done in {wall:.1} s; see {}",
        common.path("report.md").display()
    );
    Ok(true)
}

fn bench_tuning(args: &SystemArgs, candidates: usize) -> Result<bool> {
    master::logcapture::install();
    let config = load_system(args)?;
    let system = Arc::new(System::new(config)?);
    // Throughput at the paper's step-2 setting (alpha 0.5, Ku 44), then the early stop's
    // saving where many candidates violate f1 <= 10 (a weak Ku).
    for ku in [master::paper::PAPER_KU, 4.0] {
        let b = master::bench::tuning(
            Arc::clone(&system),
            candidates.max(2),
            master::paper::PAPER_ALPHA,
            ku,
        )?;
        say!(
            "tuning evaluations (alpha 0.5, Ku {ku}, {} candidates over the box of docs/model.md 3.4):",
            b.candidates
        );
        say!("  1 thread:  {:.1} evaluations/s", b.evals_per_second_1);
        say!(
            "  2 threads: {:.1} evaluations/s (scaling {:.2})",
            b.evals_per_second_2,
            b.scaling
        );
        say!(
            "  early stop at running ITAE > 10: {:.3} s vs {:.3} s without ({:.1} % saved; {} of {} runs stopped; {} vs {} steps)",
            b.with_early_stop,
            b.without_early_stop,
            100.0 * (1.0 - b.with_early_stop / b.without_early_stop),
            b.early_stops,
            b.candidates,
            b.steps.0,
            b.steps.1
        );
    }
    Ok(true)
}

fn bench(args: &SystemArgs, repeats: usize) -> Result<bool> {
    let config = load_system(args)?;
    let system_size = config.fmu.len();
    let system = Arc::new(System::new(config)?);
    let b = master::bench::closed_loop(system, repeats.max(1))?;
    say!(
        "closed loop, 4,000 steps, {} repetitions each, interleaved:",
        b.repeats
    );
    say!(
        "  through FMI ({} FMUs, rust-fmi import): median {:.3} ms",
        system_size,
        b.fmi_median * 1e3
    );
    say!(
        "  direct library calls:                  median {:.3} ms",
        b.direct_median * 1e3
    );
    say!("  ratio FMI / direct:                    {:.3}", b.ratio);
    say!(
        "  closed loops per second on one core:   {:.1}",
        b.fmi_loops_per_second
    );
    Ok(true)
}

fn reference(out: &Path, step: f64, stop_time: f64) -> Result<()> {
    let n = cosim::system::step_count(0.0, stop_time, step)
        .map_err(|why| Error::config("reference", why))?;
    let columns: Vec<String> = [
        "time", "q_ref_1", "q_ref_2", "q_ref_3", "qd_ref_1", "qd_ref_2", "qd_ref_3",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let samples = master::reference::samples(&delta::RobotParams::default(), 0.0, step, n)?;
    let mut data = Vec::with_capacity((n + 1) * 7);
    for (k, r) in samples.iter().enumerate() {
        data.push(k as f64 * step);
        data.extend_from_slice(r);
    }
    output::write_csv(out, &columns, &data)?;
    say!("wrote {} ({} rows)", out.display(), n + 1);
    Ok(())
}

/// `master export-ssp`: the system of the arguments as an SSP 1.0 archive.
fn export_ssp(args: &SystemArgs, out: &Path) -> Result<bool> {
    master::logcapture::install();
    master::logcapture::set_echo(args.verbose);
    let config = load_system(args)?;
    let e = cosim::ssp::export(&config, out)?;
    for (to, from, value) in &e.parameter_values {
        say!("{to} = {value:?} (the value of {from} at the start time)");
    }
    say!(
        "wrote {} ({} components, {} connections)",
        e.path.display(),
        e.components,
        e.connections
    );
    Ok(true)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Simulate { system, out } => simulate(system, out),
        Command::Reference {
            out,
            step,
            stop_time,
        } => reference(out, *step, *stop_time).map(|()| true),
        Command::Bench {
            system,
            repeats,
            tuning: None,
        } => bench(system, *repeats),
        Command::Bench {
            system,
            tuning: Some(n),
            ..
        } => bench_tuning(system, *n),
        Command::Sweep {
            run,
            alpha_step,
            ku_rule,
        } => with_pool(run, |e, c| {
            sweep_with_rule(&e.0, *alpha_step, *ku_rule, c).map(|_| true)
        }),
        Command::Tune {
            run,
            nsga,
            problem_file: Some(path),
            label,
            ..
        } => tune_problem(run, nsga, path, label.as_deref()),
        Command::Tune {
            run,
            nsga,
            alpha,
            ku,
            resume,
            robust,
            ..
        } => with_pool(run, |e, c| {
            let set = scenario_set(robust)?;
            tune_with(e, nsga, *alpha, *ku, *resume, set.as_ref(), c).map(|t| !t.cancelled)
        }),
        Command::Evaluate {
            system,
            candidates,
            out,
            slice,
            problem,
            threads,
            quiet,
        } => {
            let run = RunArgs {
                system: system.clone(),
                out: folder_of(out),
                threads: *threads,
                quiet: *quiet,
            };
            with_pool(&run, |e, c| {
                evaluate(e, candidates, out, *slice, problem, c)
            })
        }
        Command::Ask {
            system,
            state,
            nsga,
            problem,
            threads,
            quiet,
        } => {
            let run = RunArgs {
                system: system.clone(),
                out: state.clone(),
                threads: *threads,
                quiet: *quiet,
            };
            with_pool(&run, |e, c| ask(e, nsga, problem, c))
        }
        Command::Tell { state, results } => tell(state, results),
        Command::Baseline {
            run,
            nsga,
            pid_swarm,
            pid_iterations,
            ku_type1,
        } => with_pool(run, |e, c| {
            baseline(e, nsga, *pid_swarm, *pid_iterations, *ku_type1, c).map(|_| true)
        }),
        Command::Robustness {
            run,
            from,
            scenarios,
        } => with_pool(run, |e, c| {
            robustness_command(e, from.as_deref(), scenarios, c)
        }),
        Command::Paper {
            run,
            nsga,
            alpha_step,
            pid_swarm,
            pid_iterations,
        } => with_pool(run, |e, c| {
            paper(e, nsga, *alpha_step, *pid_swarm, *pid_iterations, c)
        }),
        Command::System => {
            say!("{}", PAPER_SYSTEM.trim_end_matches('\n'));
            Ok(true)
        }
        Command::ExportSsp { system, out } => export_ssp(system, out),
        Command::Worker => master::isolate::worker_main().map(|()| true),
        Command::Pack { fmu_dir: dir } => pack_all(&fmu_dir(dir)).map(|paths| {
            for p in paths {
                say!("{}", p.display());
            }
            true
        }),
    };
    // The workers of this thread, and the FMUs unpacked for this command (thread-local
    // runners are never dropped).
    master::isolate::stop_this_threads_workers();
    cosim::unpack::remove_this_process_folder();
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("master: {e}");
            ExitCode::FAILURE
        }
    }
}
