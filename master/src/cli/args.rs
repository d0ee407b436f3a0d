//! The argument groups that several commands share.

use std::path::PathBuf;

use clap::Args;
use cosim::system::{Algorithm, Override};
use master::experiments::Evaluator;
use master::experiments::scenarios::Aggregate;
use master::experiments::sweep::KuRule;
use master::experiments::tune::TuneConfig;

#[derive(Args, Clone)]
pub struct SystemArgs {
    /// A system description (TOML); default: the paper's closed loop (see `master system`).
    #[arg(long, value_name = "FILE")]
    pub system: Option<PathBuf>,
    /// Where the embedded system finds its FMUs (default: target/fmu when run inside the
    /// project's workspace, where missing FMUs are built and packed; else `fmu` beside the
    /// executable).
    #[arg(long, value_name = "DIR")]
    pub fmu_dir: Option<PathBuf>,
    /// Override a parameter, e.g. --set controller.Kp=10.24 --set plant.m_payload=0.5;
    /// also master.step and master.stop_time. Repeatable.
    #[arg(long = "set", value_name = "FMU.VAR=VALUE")]
    pub overrides: Vec<Override>,
    /// Use this controller FMU in place of the system's FMU `controller` (e.g. one written by
    /// `master fis --fis FILE --pid-type`, docs/fis.md); relative to the working directory.
    #[arg(long, value_name = "FMU")]
    pub controller: Option<PathBuf>,
    /// Master algorithm (overrides the system's).
    #[arg(long, value_enum)]
    pub algorithm: Option<Algorithm>,
    /// Print every message the FMUs log.
    #[arg(long)]
    pub verbose: bool,
    /// Run closed loops in worker processes, so that an FMU that crashes or hangs fails only
    /// its run; the default when the system holds an FMU that is not one of this project's
    /// three (told by modelIdentifier and GUID).
    #[arg(long, conflicts_with = "in_process")]
    pub isolate: bool,
    /// Run closed loops in this process even with FMUs that are not ours (no crash protection).
    #[arg(long, conflicts_with = "run_timeout")]
    pub in_process: bool,
    /// Wall-clock limit of one closed-loop run; a run past it is killed and fails. Implies
    /// isolation. Isolated runs without it have a limit of 600 s.
    #[arg(long, value_name = "SECONDS", value_parser = crate::cli::run_timeout)]
    pub run_timeout: Option<f64>,
}

#[derive(Args, Clone)]
pub struct RunArgs {
    #[command(flatten)]
    pub system: SystemArgs,
    /// Output folder for CSV/JSON results and SVG figures.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Worker threads for parallel closed-loop evaluations (default: all cores).
    #[arg(long, value_parser = crate::cli::threads)]
    pub threads: Option<usize>,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Args, Clone)]
pub struct NsgaArgs {
    /// NSGA-II population (paper: 200).
    #[arg(long, default_value_t = master::paper::NSGA_POP, value_parser = crate::cli::count(2))]
    pub pop: usize,
    /// NSGA-II generations (paper: 200).
    #[arg(long = "gen", default_value_t = master::paper::NSGA_GENERATIONS, value_parser = crate::cli::count(1))]
    pub generations: usize,
    /// Random seed (NSGA-II and PSO).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Simulate every candidate to the end instead of stopping once its running ITAE passes 10
    /// (the paper's f1 <= 10 "to improve the computational efficiency").
    #[arg(long)]
    pub no_early_stop: bool,
}

impl NsgaArgs {
    /// A tuning with these NSGA-II settings (not a resume).
    pub fn tune_config(&self, label: &str, alpha: Option<f64>, ku: f64) -> TuneConfig {
        TuneConfig {
            label: label.into(),
            alpha,
            ku,
            pop: self.pop,
            generations: self.generations,
            seed: self.seed,
            resume: false,
        }
    }

    /// The evaluator of a tuning among `e`: with the f1 early stop unless `--no-early-stop`.
    pub fn evaluator<'a>(&self, e: &'a super::session::Evaluators) -> &'a Evaluator {
        if self.no_early_stop { &e.0 } else { &e.1 }
    }
}

/// Robust tuning: the scenarios each candidate runs and how their objectives combine.
#[derive(Args, Clone)]
pub struct RobustArgs {
    /// Run each candidate in the scenarios of this TOML file (e.g.
    /// master/scenarios/robustness.toml) and tune on their aggregated f1, f2 (files
    /// it2_robust_*); see docs/scale-out.md.
    #[arg(long, value_name = "FILE")]
    pub scenarios: Option<PathBuf>,
    /// How the scenarios' f1, f2 combine.
    #[arg(long, value_enum, default_value = "mean")]
    pub aggregate: AggregateArg,
}

/// `--aggregate`: the command line's names of [`Aggregate`].
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum AggregateArg {
    /// The mean over the scenarios.
    Mean,
    /// The largest value over the scenarios (worst case).
    Max,
}

impl From<AggregateArg> for Aggregate {
    fn from(a: AggregateArg) -> Self {
        match a {
            AggregateArg::Mean => Aggregate::Mean,
            AggregateArg::Max => Aggregate::Max,
        }
    }
}

/// `--ku-rule`: the command line's names of [`KuRule`].
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum KuRuleArg {
    /// Ku = Ku_crit / 2: the ultimate-gain rule with a gain margin of 2.
    Margin,
    /// The Ku that minimises the summed RMSE in [1, 1000] (no margin).
    Search,
}

impl From<KuRuleArg> for KuRule {
    fn from(a: KuRuleArg) -> Self {
        match a {
            KuRuleArg::Margin => KuRule::Margin,
            KuRuleArg::Search => KuRule::Search,
        }
    }
}

/// The problem `evaluate` and `ask` score candidates of (as `tune` takes it).
#[derive(Args, Clone)]
pub struct ProblemArgs {
    /// Blurring degree (default: the paper's 0.5).
    #[arg(long, value_parser = crate::cli::alpha)]
    pub alpha: Option<f64>,
    /// Output scaling factor (default: the paper's 44 at alpha 0.5).
    #[arg(long, value_parser = crate::cli::positive)]
    pub ku: Option<f64>,
    /// The problem of this file instead of the paper's (docs/problems.md); candidates and
    /// results carry its variables' and objectives' names.
    #[arg(long = "problem", value_name = "FILE", conflicts_with_all = ["alpha", "ku", "scenarios"])]
    pub problem_file: Option<PathBuf>,
    /// File-name prefix of a problem's final results (default: the problem file's name).
    #[arg(long, value_name = "NAME", requires = "problem_file", value_parser = crate::cli::label)]
    pub label: Option<String>,
    /// Simulate every candidate to the end (no f1 early stop).
    #[arg(long)]
    pub no_early_stop: bool,
    #[command(flatten)]
    pub robust: RobustArgs,
}

impl ProblemArgs {
    /// alpha and Ku of `evaluate` and `ask` on the controller of `e`: as given, else the
    /// paper's 0.5 and 44 (no alpha for a controller without one).
    pub fn alpha_ku(
        &self,
        e: &master::experiments::Evaluator,
    ) -> master::Result<(Option<f64>, f64)> {
        let p = self;
        let handles = master::experiments::ControllerHandles::new(e)?;
        let (alpha, ku) = master::paper::alpha_and_ku(&master::paper::AlphaKuSources {
            given: (p.alpha, p.ku),
            no_alpha: handles.alpha.is_none(),
            ..Default::default()
        });
        handles.check_alpha(alpha)?;
        let ku = match ku {
            Some(k) => k,
            None => {
                return Err(master::Error::config(
                    "--ku",
                    format!(
                        "no Ku for alpha = {}: give --ku",
                        master::experiments::tune::alpha_text(alpha)
                    ),
                ));
            }
        };
        Ok((alpha, ku))
    }
}

/// The NSGA-II settings of `ask` (as `tune` takes them).
#[derive(Args, Clone)]
pub struct NsgaTellArgs {
    /// NSGA-II population (paper: 200).
    #[arg(long, default_value_t = master::paper::NSGA_POP, value_parser = crate::cli::count(2))]
    pub pop: usize,
    /// NSGA-II generations (paper: 200).
    #[arg(long = "gen", default_value_t = master::paper::NSGA_GENERATIONS, value_parser = crate::cli::count(1))]
    pub generations: usize,
    /// Random seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}
