//! What the command modules use, in one place.

pub use cosim::runner::{Runner, StepControl, System};
pub use cosim::system::Algorithm;
pub use master::experiments::Evaluator;
pub use master::experiments::baseline::{PidConfig, PidResult};
pub use master::experiments::robustness::{self, RobustnessResult};
pub use master::experiments::scenarios::ScenarioSet;
pub use master::experiments::sweep::{KuRule, SweepConfig, SweepResult};
pub use master::experiments::tune::{TuneConfig, TuneResult};
pub use master::objectives::{self, ObjectiveColumns};
pub use master::paper_system::PAPER_SYSTEM;
pub use master::{Error, Result, output};
pub use std::path::{Path, PathBuf};
pub use std::sync::Arc;

pub use super::args::*;
pub use super::baseline::baseline;
pub use super::robustness::robustness_study;
pub use super::session::*;
pub use super::sweep::{saved_sweep, sweep};
pub use super::tune::{print_tune, scenario_set};
pub use super::tune_problem;
