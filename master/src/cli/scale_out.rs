//! `master evaluate`, `ask` and `tell`: step 2 beyond one machine (docs/scale-out.md).

use super::prelude::*;

/// alpha and Ku of `evaluate` and `ask`: as given, else the paper's 0.5 and 44.
pub fn alpha_ku(p: &ProblemArgs) -> Result<(f64, f64)> {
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
pub fn ask(e: &Evaluators, nsga: &NsgaTellArgs, p: &ProblemArgs, common: &Common) -> Result<bool> {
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
pub fn tell(state: &Path, results: &[PathBuf]) -> Result<bool> {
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
