//! `master ask`: the next generation's candidates of an ask/tell run, or its final front
//! (docs/scale-out.md).

use super::prelude::*;

/// Ask/tell step 2: create or continue the state in --state and write the next
/// generation's candidates (DIR/candidates.csv); after the last generation write the final
/// front as `tune` does. Same options as `tune`; see docs/scale-out.md.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub system: SystemArgs,
    /// The state folder (also where the final front goes).
    #[arg(long, value_name = "DIR")]
    pub state: PathBuf,
    #[command(flatten)]
    pub nsga: NsgaTellArgs,
    #[command(flatten)]
    pub problem: ProblemArgs,
    /// Worker threads for the front's full runs at the end (default: all cores).
    #[arg(long, value_parser = crate::cli::threads)]
    pub threads: Option<usize>,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
}

/// `master ask`.
pub fn run(a: &Args) -> Result<bool> {
    let run = RunArgs {
        system: a.system.clone(),
        out: a.state.clone(),
        threads: a.threads,
        quiet: a.quiet,
    };
    match &a.problem.problem_file {
        Some(path) => ask_problem(
            &run,
            path,
            &a.nsga,
            !a.problem.no_early_stop,
            a.problem.label.as_deref(),
        ),
        None => with_pool(&run, |e, c| ask(e, &a.nsga, &a.problem, c)),
    }
}

/// `master ask --problem FILE`: the next generation's candidates of the problem, or after the
/// last generation its final front, written as `master tune --problem` writes it.
pub fn ask_problem(
    run: &RunArgs,
    path: &Path,
    nsga: &NsgaTellArgs,
    early_stop: bool,
    label: Option<&str>,
) -> Result<bool> {
    use master::experiments::asktell::Identity;
    use master::experiments::problem_tune::{self, Settings};
    let p = tune_problem::load(path, &run.system)?;
    let settings = Settings {
        label: tune_problem::label_of(path, label),
        pop: nsga.pop,
        generations: nsga.generations,
        seed: nsga.seed,
    };
    in_pool(run, |common| {
        let scoring = tune_problem::Scoring::new(&p, early_stop, &[])?;
        let identity = Identity::Problem(scoring.asktell_identity(&p, &settings)?);
        if let Some((result, progress)) = asked(&common.out_dir, identity, nsga.generations)? {
            say!(
                "ask: finished ({} generations); the final front is written as `tune \
                     --problem` writes it",
                nsga.generations
            );
            let (tuning, runs) = problem_tune::finish(
                &scoring.fitness(&p)?,
                &scoring.post(&p)?,
                &settings,
                &result,
                progress.statistics,
                false,
                progress.failure_reasons,
            )?;
            let layout = master::artifacts::Layout::new(&common.out_dir);
            tune_problem::write_and_tell(&p, &scoring, &layout, &tuning, &runs)?;
        }
        Ok(true)
    })
}

/// NSGA-II's result of a finished ask/tell run, with the statistics and failures told.
type Finished = (
    Box<optim::nsga2::Nsga2Result>,
    master::experiments::asktell::Progress,
);

/// An ask in the state folder `dir`: creates the state on the first call, refuses settings
/// that differ from it, writes the next generation's candidates (by the variables' names) and
/// says so, or after the last generation removes them and returns NSGA-II's result.
fn asked(
    dir: &Path,
    identity: master::experiments::asktell::Identity,
    generations: usize,
) -> Result<Option<Finished>> {
    use master::artifacts::asktell as files;
    use master::experiments::asktell::{self, Step};
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let in_dir = |e: Error| Error::config(dir.display().to_string(), e.to_string());
    let state = if files::state_path(dir).is_file() {
        let s = files::load(dir)?;
        asktell::check_same(&s, &identity, generations).map_err(in_dir)?;
        s
    } else {
        let s = asktell::new_state(identity, generations)?;
        files::save(dir, &s)?;
        s
    };
    let path = files::candidates_path(dir);
    match asktell::ask(&state).map_err(in_dir)? {
        Step::Candidates { generation, values } => {
            let variables = state.identity.columns().variables;
            master::output::write_atomic(
                &path,
                master::artifacts::batch::candidates_text(&variables, &values).as_bytes(),
            )?;
            say!(
                "ask: generation {generation} of {generations}: {} candidates in {}",
                values.len(),
                path.display()
            );
            Ok(None)
        }
        Step::Finished(result, progress) => {
            let _ = std::fs::remove_file(&path);
            Ok(Some((result, progress)))
        }
    }
}

/// `master ask`.
pub fn ask(e: &Evaluators, nsga: &NsgaTellArgs, p: &ProblemArgs, common: &Common) -> Result<bool> {
    use master::experiments::asktell::Identity;
    let (alpha, ku) = p.alpha_ku(&e.0)?;
    let set = scenario_set(&p.robust)?;
    let cfg = TuneConfig {
        label: if set.is_some() {
            master::paper::labels::IT2_ROBUST
        } else {
            master::paper::labels::IT2
        }
        .into(),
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
    let identity =
        master::experiments::tune::identity(post, &cfg, evaluator.early_stop_f1, set.as_ref());
    if let Some((result, progress)) =
        asked(&common.out_dir, Identity::Paper(identity), cfg.generations)?
    {
        say!(
            "ask: finished ({} generations); the final front is written as `tune` writes it",
            nsga.generations
        );
        let t = master::experiments::tune::finish(
            post,
            &cfg,
            &result,
            progress.statistics,
            false,
            set.as_ref(),
            &[post],
            progress.failure_reasons,
        )?;
        master::artifacts::tune::write(&common.layout(), &t)?;
        print_tune(&t.result, common)?;
    }
    Ok(true)
}
