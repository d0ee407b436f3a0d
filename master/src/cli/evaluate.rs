//! `master evaluate`: candidates scored as `tune` scores them, whole or one slice
//! (docs/scale-out.md).

use super::prelude::*;

/// Score the gain vectors of a candidates file (header Kp,Kd,Ki,Ka) as `tune` does and write
/// them with f1, f2, violation, status (ok / stopped_early / failed) and the FMU's message;
/// `--slice I/N` scores the I-th of N contiguous parts (0-based). See docs/scale-out.md.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub system: SystemArgs,
    /// The candidates (CSV, header Kp,Kd,Ki,Ka).
    #[arg(long, value_name = "FILE")]
    pub candidates: PathBuf,
    /// The results file to write (CSV).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Only part I of N contiguous parts (I in 0..N: a Slurm array or indexed-job index).
    #[arg(long, value_name = "I/N")]
    pub slice: Option<master::experiments::batch::Slice>,
    #[command(flatten)]
    pub problem: ProblemArgs,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = crate::cli::threads)]
    pub threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// `master evaluate`.
pub fn run(a: &Args) -> Result<bool> {
    let run = RunArgs {
        system: a.system.clone(),
        out: folder_of(&a.out),
        threads: a.threads,
        quiet: a.quiet,
    };
    match &a.problem.problem_file {
        Some(path) => evaluate_problem(
            &run,
            path,
            &a.candidates,
            &a.out,
            a.slice,
            !a.problem.no_early_stop,
        ),
        None => with_pool(&run, |e, c| {
            evaluate(e, &a.candidates, &a.out, a.slice, &a.problem, c)
        }),
    }
}

/// The folder of a file argument (for `with_pool`).
pub fn folder_of(path: &Path) -> PathBuf {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// `master evaluate`.
pub fn evaluate(
    e: &Evaluators,
    candidates: &Path,
    out: &Path,
    slice: Option<master::experiments::batch::Slice>,
    p: &ProblemArgs,
    common: &Common,
) -> Result<bool> {
    use master::experiments::batch;
    use master::experiments::tune::Fitness;
    let (alpha, ku) = p.alpha_ku(&e.0)?;
    let set = scenario_set(&p.robust)?;
    let xs =
        master::artifacts::batch::read_candidates(candidates, &batch::Columns::paper().variables)?;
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
    evaluate_and_write(
        &fitness,
        &batch::Columns::paper(),
        &xs,
        slice,
        &problem,
        out,
        common,
    )
}

/// Scores the rows `slice` of `xs` with `fitness`, writes them to `out` and says what it did.
fn evaluate_and_write(
    fitness: &dyn master::experiments::score::Score,
    columns: &master::experiments::batch::Columns,
    xs: &[Vec<f64>],
    slice: master::experiments::batch::Slice,
    fingerprint: &str,
    out: &Path,
    common: &Common,
) -> Result<bool> {
    use master::experiments::batch;
    use master::experiments::score::Status;
    let start = std::time::Instant::now();
    let bar = Bar::new(common.progress);
    let rows = batch::evaluate(fitness, xs, slice, fingerprint, &bar, &common.cancel)?;
    master::artifacts::batch::write_results(out, columns, &rows)?;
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

/// `master evaluate --problem FILE`: the candidates (by the problem's variable names) scored
/// on the problem's system.
pub fn evaluate_problem(
    run: &RunArgs,
    path: &Path,
    candidates: &Path,
    out: &Path,
    slice: Option<master::experiments::batch::Slice>,
    early_stop: bool,
) -> Result<bool> {
    use master::experiments::batch;
    let p = tune_problem::load(path, &run.system)?;
    let columns = batch::Columns::of_problem(&p.problem)?;
    let xs = master::artifacts::batch::read_candidates(candidates, &columns.variables)?;
    let slice = slice.unwrap_or(batch::Slice::WHOLE);
    in_pool(run, |common| {
        let scoring = tune_problem::Scoring::new(&p, early_stop, &[])?;
        let fitness = scoring.fitness(&p)?;
        evaluate_and_write(
            &fitness,
            &columns,
            &xs,
            slice,
            &scoring.rows_fingerprint(),
            out,
            common,
        )
    })
}
