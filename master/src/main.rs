//! `master`: the command line of the co-simulation master. See `master --help`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use clap::{Args, Parser, Subcommand};
use master::cosim::{Runner, StepControl, System};
use master::objectives::{self, ObjectiveColumns};
use master::system::{Algorithm, Override, PAPER_SYSTEM, SystemConfig};
use master::{Error, Result, output};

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

#[derive(Args, Clone)]
struct SystemArgs {
    /// A system description (TOML); default: the paper's closed loop (see `master system`).
    #[arg(long, value_name = "FILE")]
    system: Option<PathBuf>,
    /// Where the embedded system finds its FMUs (built and packed there when missing).
    #[arg(long, value_name = "DIR")]
    fmu_dir: Option<PathBuf>,
    /// Override a parameter, e.g. --set controller.Kp=10.24 --set plant.m_payload=0.5;
    /// also master.step and master.stop_time. Repeatable.
    #[arg(long = "set", value_name = "FMU.VAR=VALUE")]
    overrides: Vec<Override>,
    /// Master algorithm (overrides the system's).
    #[arg(long, value_enum)]
    algorithm: Option<Algorithm>,
    /// Print every message the FMUs log.
    #[arg(long)]
    verbose: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Run one closed loop, write its CSV (time, q, qd, tau, U, x, y, z, q_ref) and print f1, f2.
    Simulate {
        #[command(flatten)]
        system: SystemArgs,
        /// Result CSV (a JSON summary is written beside it as <out>.json).
        #[arg(long, default_value = "run.csv")]
        out: PathBuf,
    },
    /// Write the reference trajectory (SPEC 3): time, q_ref_1..3, qd_ref_1..3.
    Reference {
        /// Output CSV.
        #[arg(long, default_value = "reference.csv")]
        out: PathBuf,
        /// Sample step (s).
        #[arg(long, default_value_t = 1e-3)]
        step: f64,
        /// End time (s).
        #[arg(long, default_value_t = 4.0)]
        stop_time: f64,
    },
    /// Print the embedded system description (the paper's closed loop) as TOML.
    System,
    /// Benchmark: the 4 s closed loop through FMI against direct library calls, interleaved in
    /// one run; prints medians, their ratio and closed loops per second on one core.
    Bench {
        #[command(flatten)]
        system: SystemArgs,
        /// Repetitions of each loop.
        #[arg(long, default_value_t = 21)]
        repeats: usize,
    },
    /// Build the FMU crates in release and pack the .fmu files.
    Pack {
        /// Output directory (default: target/fmu).
        #[arg(long, value_name = "DIR")]
        fmu_dir: Option<PathBuf>,
    },
}

fn fmu_dir(arg: &Option<PathBuf>) -> PathBuf {
    arg.clone().unwrap_or_else(fmu_pack::default_fmu_dir)
}

/// The system of the arguments; for the embedded one, packs the FMUs first if missing.
fn load_system(args: &SystemArgs) -> Result<SystemConfig> {
    let mut config = match &args.system {
        Some(path) => SystemConfig::from_file(path)?,
        None => {
            let dir = fmu_dir(&args.fmu_dir);
            let config = SystemConfig::paper(&dir);
            if config.fmu.iter().any(|f| !config.fmu_path(f).is_file()) {
                eprintln!(
                    "master: building and packing the FMUs into {}",
                    dir.display()
                );
                fmu_pack::build_and_pack_all(&dir)?;
            }
            config
        }
    };
    config.apply(&args.overrides)?;
    if let Some(a) = args.algorithm {
        config.algorithm = a;
    }
    Ok(config)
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
    let mut runner = Runner::new(Arc::clone(&system))?;
    let run = runner.run(&[], &mut |_, _| StepControl::Continue);
    output::write_csv(out, &run.columns, &run.data)?;
    let objectives = ObjectiveColumns::find(&run.columns).map(|c| objectives::compute(&run, &c));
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
        algorithm,
        system: &label,
    };
    let json = PathBuf::from(format!("{}.json", out.display()));
    output::write_json(&json, &summary)?;
    if let Some(e) = &run.error {
        eprintln!("master: the run stopped: {e}");
        eprintln!(
            "master: {} rows up to t = {} kept in {} (marked incomplete in {})",
            rows,
            summary.stop_time_reached,
            out.display(),
            json.display()
        );
    }
    if let Some(o) = objectives {
        let partial = if run.complete { "" } else { " (partial run)" };
        println!("f1 (ITAE)        = {:.6}{partial}", o.f1);
        println!("f2 (mean |tau|)  = {:.6} N m{partial}", o.f2);
        println!(
            "RMSE per joint   = {:.6e} {:.6e} {:.6e} rad",
            o.rmse[0], o.rmse[1], o.rmse[2]
        );
    }
    println!(
        "wrote {} ({rows} rows) and {}",
        out.display(),
        json.display()
    );
    Ok(run.complete)
}

fn bench(args: &SystemArgs, repeats: usize) -> Result<bool> {
    let config = load_system(args)?;
    let system = Arc::new(System::new(config)?);
    let b = master::bench::closed_loop(system, repeats.max(1))?;
    println!(
        "closed loop, 4,000 steps, {} repetitions each, interleaved:",
        b.repeats
    );
    println!(
        "  through FMI (2 FMUs, rust-fmi import): median {:.3} ms",
        b.fmi_median * 1e3
    );
    println!(
        "  direct library calls:                  median {:.3} ms",
        b.direct_median * 1e3
    );
    println!("  ratio FMI / direct:                    {:.3}", b.ratio);
    println!(
        "  closed loops per second on one core:   {:.1}",
        b.fmi_loops_per_second
    );
    Ok(true)
}

fn reference(out: &Path, step: f64, stop_time: f64) -> Result<()> {
    if !(step > 0.0 && stop_time > 0.0) {
        return Err(Error::config(
            "reference",
            "step and stop time must be positive",
        ));
    }
    let kin = delta::Kinematics::default();
    let traj = delta::PaperTrajectory::default();
    let n = (stop_time / step).round() as usize;
    let columns: Vec<String> = [
        "time", "q_ref_1", "q_ref_2", "q_ref_3", "qd_ref_1", "qd_ref_2", "qd_ref_3",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let mut data = Vec::with_capacity((n + 1) * 7);
    for k in 0..=n {
        let t = k as f64 * step;
        let r = traj
            .joint_reference(&kin, t)
            .map_err(|e| Error::Reference {
                time: t,
                message: e.to_string(),
            })?;
        data.extend_from_slice(&[t, r.q.x, r.q.y, r.q.z, r.qd.x, r.qd.y, r.qd.z]);
    }
    output::write_csv(out, &columns, &data)?;
    println!("wrote {} ({} rows)", out.display(), n + 1);
    Ok(())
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
        Command::Bench { system, repeats } => bench(system, *repeats),
        Command::System => {
            print!("{PAPER_SYSTEM}");
            Ok(true)
        }
        Command::Pack { fmu_dir: dir } => fmu_pack::build_and_pack_all(&fmu_dir(dir))
            .map(|paths| {
                for p in paths {
                    println!("{}", p.display());
                }
                true
            })
            .map_err(Error::from),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("master: {e}");
            ExitCode::FAILURE
        }
    }
}
