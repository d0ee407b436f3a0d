//! `master paper`: the whole paper in order, and its report.

use super::prelude::*;

/// The whole paper with its settings: sweep, step 2 at our alpha and Ku and at the paper's
/// (0.5, 44), baselines, the robustness study, and report.md with the paper's tables and
/// figures beside ours. With `--controller FMU` of a controller without a blurring degree (a
/// `.fis` controller, docs/fis.md 9.5), step 1 finds its Ku at the sets of its file, step 2
/// tunes it, and the baselines run on the project's controller beside it.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub run: RunArgs,
    #[command(flatten)]
    pub nsga: NsgaArgs,
    /// Step of alpha in the sweep.
    #[arg(long, default_value_t = 0.05, value_parser = crate::cli::alpha_step)]
    pub alpha_step: f64,
    /// PSO swarm size.
    #[arg(long, default_value_t = master::paper::PSO_SWARM, value_parser = crate::cli::count(1))]
    pub pid_swarm: usize,
    /// PSO iterations.
    #[arg(long, default_value_t = master::paper::PSO_ITERATIONS, value_parser = crate::cli::count(1))]
    pub pid_iterations: usize,
}

/// `master paper`.
pub fn run(a: &Args) -> Result<bool> {
    with_pool(&a.run, |e, c| {
        let handles = master::experiments::ControllerHandles::new(&e.0)?;
        let own = match (&a.run.system.controller, handles.alpha) {
            (Some(fmu), None) => {
                // The baselines are the paper's: they run on the system without --controller.
                let mut system = a.run.system.clone();
                system.controller = None;
                Some((Evaluators::new(load_system(&system)?)?, fmu.clone()))
            }
            _ => None,
        };
        let own = own.as_ref().map(|(e, fmu)| (e, fmu.as_path()));
        paper(
            e,
            own,
            &a.nsga,
            a.alpha_step,
            (a.pid_swarm, a.pid_iterations),
            c,
        )
    })
}

/// The whole paper on `e`. With `own_sets` = (the project's loop, the controller FMU), `e`'s
/// controller has no blurring degree: step 1 is the Ku rule at its own sets, and the baselines
/// and their robustness runs are on the project's loop.
pub fn paper(
    e: &Evaluators,
    own_sets: Option<(&Evaluators, &Path)>,
    nsga: &NsgaArgs,
    alpha_step: f64,
    (pid_swarm, pid_iterations): (usize, usize),
    common: &Common,
) -> Result<bool> {
    let start = std::time::Instant::now();
    // Step 1: the sweep over alpha, or Ku at the controller's own sets.
    let (s, own) = match own_sets {
        None => (Some(sweep(&e.0, alpha_step, common)?), None),
        Some(_) => (None, Some(own_sets_step1(&e.0, common)?)),
    };
    let (alpha, ku, paper_alpha) = match (&s, &own) {
        (Some(s), _) => (
            Some(s.best_alpha),
            s.best_ku,
            Some(master::paper::PAPER_ALPHA),
        ),
        (None, Some(o)) => (None, o.point.ku, None),
        (None, None) => unreachable!("step 1 gave one of them"),
    };
    // Step 2 at our step-1 alpha and Ku, then at the paper's (docs/model.md 3.4).
    let step2 = |label: &str, alpha: Option<f64>, ku: f64| -> Result<TuneResult> {
        let t = tune_run(
            nsga.evaluator(e),
            &nsga.tune_config(label, alpha, ku),
            common,
        )?;
        print_tune(&t, common)?;
        Ok(t)
    };
    let t = step2(master::paper::labels::IT2, alpha, ku)?;
    if t.cancelled {
        return Ok(false);
    }
    let t_paper = step2(
        master::paper::labels::IT2_PAPER,
        paper_alpha,
        master::paper::PAPER_KU,
    )?;
    if t_paper.cancelled {
        return Ok(false);
    }
    // Step 2 at the paper's alpha and Ku with the tracking constraint the paper lacks
    // (master/problems/paper_usable.toml): every point of its front tracks within 1 deg.
    let usable =
        master::problem::Problem::parse(master::problem::PAPER_USABLE, "paper_usable.toml")?;
    let usable = tune_problem::prepare(usable, e.0.system().config().clone())?;
    let parameter = |name: &str| format!("{}.{name}", master::paper::CONTROLLER);
    let (mode, alpha_name, ku_name) = (
        parameter(master::paper::CONTROLLER_MODE),
        parameter(master::paper::CONTROLLER_ALPHA),
        parameter(master::paper::CONTROLLER_KU),
    );
    let mut fixed = vec![(
        ku_name.as_str(),
        cosim::runner::ParamValue::Real(master::paper::PAPER_KU),
    )];
    if let Some(a) = paper_alpha {
        fixed.insert(0, (mode.as_str(), cosim::runner::ParamValue::Integer(0)));
        fixed.insert(1, (alpha_name.as_str(), cosim::runner::ParamValue::Real(a)));
    }
    let t_usable = tune_problem::run(
        &usable,
        &master::experiments::problem_tune::Settings {
            label: master::paper::labels::IT2_USABLE.into(),
            pop: nsga.pop,
            generations: nsga.generations,
            seed: nsga.seed,
        },
        !nsga.no_early_stop,
        false,
        &fixed,
        &common.out_dir,
        &Bar::new(common.progress),
        common.cancel.clone(),
    )?;
    if t_usable.cancelled {
        return Ok(false);
    }
    // The paper's baselines, on the project's controller.
    let (baselines, fmu) = match own_sets {
        Some((paper_loop, fmu)) => (paper_loop, Some(fmu)),
        None => (e, None),
    };
    let (pid, type1) = baseline(
        baselines,
        nsga,
        pid_swarm,
        pid_iterations,
        s.as_ref().and_then(|s| s.at(0.0)).map(|p| p.ku),
        common,
    )?;
    if type1.cancelled {
        eprintln!("master: paper interrupted; report.md not written");
        return Ok(false);
    }
    let mut controllers = robustness::controllers(Some(&t), Some(&type1), Some(&pid));
    for c in &mut controllers {
        if matches!(
            c.name.as_str(),
            robustness::IT2_MIN_F1 | robustness::IT2_COMPROMISE
        ) {
            c.fmu = fmu.map(Path::to_path_buf);
        }
    }
    let rob = robustness_study(baselines, &controllers, &[], common)?;
    let wall = start.elapsed().as_secs_f64();
    master::artifacts::report::write(
        &common.layout(),
        &master::artifacts::report::ReportInputs {
            sweep: s.as_ref(),
            own_sets: own.as_ref().zip(fmu),
            it2: Some(&t),
            it2_paper: Some(&t_paper),
            it2_usable: Some((&usable.problem, &t_usable, usable.system.config())),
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

/// Step 1 for a controller without a blurring degree: Ku_crit and Ku at its own sets
/// (`step1_own_sets.json`).
fn own_sets_step1(
    e: &Evaluator,
    common: &Common,
) -> Result<master::experiments::sweep::OwnSetsResult> {
    let r =
        master::experiments::sweep::run_own_sets(e, &SweepConfig::default(), &common.context())?;
    master::artifacts::sweep::write_own_sets(&common.layout(), &r)?;
    say!(
        "step 1 (margin rule at the controller's own sets): Ku = {:.4}, Ku_crit = {}, summed RMSE = {:.6} rad \
         ({} closed loops in {:.1} s)",
        r.point.ku,
        r.point
            .ku_crit
            .map_or("not found".to_string(), |k| format!("{k:.4}")),
        r.point.rmse_sum,
        r.point.evaluations,
        r.wall_seconds
    );
    Ok(r)
}
