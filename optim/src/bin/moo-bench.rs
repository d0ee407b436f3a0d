//! `moo-bench`: NSGA-II on a standard problem; writes the final feasible non-dominated front
//! as CSV (header `f1,f2`, one row a point) and prints its hypervolume.
//!
//! ```text
//! moo-bench --problem zdt1 --pop 100 --gen 250 --seed 1 --out front.csv
//! ```
//! Ctrl-C stops between generations; with `--checkpoint FILE` the run can be continued with
//! `--resume` (same arguments), and ends with the same front as an uninterrupted run.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::Parser;
use optim::nsga2::{Nsga2, Nsga2Config, Termination};
use optim::problems;

#[derive(Parser, Debug)]
#[command(version, about = "NSGA-II on a standard test problem")]
struct Args {
    /// zdt1 | zdt2 | zdt3 | dtlz2 | bnh | tnk | srn | osy
    #[arg(long)]
    problem: String,
    /// Population size.
    #[arg(long, default_value_t = 100)]
    pop: usize,
    /// Generations (the initial population counts as generation 1, as in pymoo).
    #[arg(long = "gen", default_value_t = 250)]
    generations: usize,
    /// Seed of the run.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output CSV of the final feasible front.
    #[arg(long)]
    out: PathBuf,
    /// Hypervolume reference point, comma-separated (default: the problem's, see
    /// optim::problems::reference_point).
    #[arg(long, value_delimiter = ',')]
    reference: Option<Vec<f64>>,
    /// Worker threads for evaluation (default: rayon's choice). Results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Write a checkpoint here after every generation.
    #[arg(long)]
    checkpoint: Option<PathBuf>,
    /// Continue from --checkpoint instead of starting afresh.
    #[arg(long, requires = "checkpoint")]
    resume: bool,
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("moo-bench: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &Args) -> Result<ExitCode, Box<dyn std::error::Error>> {
    let problem = problems::by_name(&args.problem).ok_or_else(|| {
        format!(
            "unknown problem {:?}; one of {}",
            args.problem,
            problems::NAMES.join(", ")
        )
    })?;
    let reference = match &args.reference {
        Some(r) => r.clone(),
        None => problems::reference_point(&args.problem)
            .map(|r| r.to_vec())
            .ok_or("no default reference point")?,
    };
    let config = Nsga2Config {
        pop_size: args.pop,
        n_gen: args.generations,
        seed: args.seed,
        hv_reference: Some(reference.clone()),
        ..Nsga2Config::default()
    };
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let c = Arc::clone(&cancel);
        ctrlc::set_handler(move || c.store(true, Ordering::SeqCst))?;
    }
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(t) = args.threads {
            b = b.num_threads(t);
        }
        b.build()?
    };
    let mut algo = Nsga2::new(&problem, config)?.with_cancel_flag(Arc::clone(&cancel));
    if let Some(p) = &args.checkpoint {
        algo = algo.with_checkpoint(p.clone());
    }
    let result = pool.install(|| match (&args.checkpoint, args.resume) {
        (Some(p), true) => algo.resume(p),
        _ => algo.run(),
    })?;
    let mut out = std::io::BufWriter::new(std::fs::File::create(&args.out)?);
    let n_obj = problem.n_obj();
    let header: Vec<String> = (1..=n_obj).map(|i| format!("f{i}")).collect();
    writeln!(out, "{}", header.join(","))?;
    for ind in &result.front {
        let row: Vec<String> = ind.f.iter().map(|v| format!("{v:?}")).collect();
        writeln!(out, "{}", row.join(","))?;
    }
    out.flush()?;
    let hv = optim::nsga2::front_hypervolume(&result.state.population, &reference);
    println!("problem {}", args.problem);
    println!(
        "generations {} evaluations {} front {} feasible",
        result.state.generation,
        result.state.evaluations,
        result.front.len()
    );
    println!("reference {reference:?}");
    println!("hypervolume {hv:.10}");
    if let Some(li) = &result.least_infeasible {
        println!("no feasible point; least violation {}", li.cv);
    }
    if result.termination == Termination::Cancelled {
        eprintln!(
            "moo-bench: cancelled after generation {}{}",
            result.state.generation,
            if args.checkpoint.is_some() {
                "; continue with --resume"
            } else {
                ""
            }
        );
        return Ok(ExitCode::from(130));
    }
    Ok(ExitCode::SUCCESS)
}
