//! `master baseline`: the PSO-tuned PID and the type-1 FLC.

use super::prelude::*;

/// Baselines: the PSO-tuned PID on f1 and the type-1 FLC (alpha = 0) tuned by NSGA-II.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub run: RunArgs,
    #[command(flatten)]
    pub nsga: NsgaArgs,
    /// PSO swarm size.
    #[arg(long, default_value_t = master::paper::PSO_SWARM, value_parser = crate::cli::count(1))]
    pub pid_swarm: usize,
    /// PSO iterations.
    #[arg(long, default_value_t = master::paper::PSO_ITERATIONS, value_parser = crate::cli::count(1))]
    pub pid_iterations: usize,
    /// Ku of the type-1 FLC (default: the sweep's Ku at alpha = 0 in --out, else a 1-D search).
    #[arg(long, value_parser = crate::cli::positive)]
    ku_type1: Option<f64>,
}

/// `master baseline`.
pub fn run(a: &Args) -> Result<bool> {
    with_pool(&a.run, |e, c| {
        baseline(e, &a.nsga, a.pid_swarm, a.pid_iterations, a.ku_type1, c).map(|_| true)
    })
}

pub fn baseline(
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
    let (pid, run) = master::experiments::baseline::pid(&e.0, &cfg, &common.context())?;
    master::artifacts::baseline::write_pid(&common.layout(), &pid, &run)?;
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
            {
                let mut r = master::experiments::sweep::run(&e.0, &cfg, &scratch.context())?;
                master::artifacts::sweep::write(&scratch.layout(), &mut r)?;
                r
            }
            .at(0.0)
            .map(|p| p.ku)
            .unwrap_or(master::paper::PAPER_KU)
        }
    };
    let cfg = nsga.tune_config(master::paper::labels::TYPE1, Some(0.0), ku);
    let t = tune_run(nsga.evaluator(e), &cfg, common)?;
    print_tune(&t, common)?;
    Ok((pid, t))
}
