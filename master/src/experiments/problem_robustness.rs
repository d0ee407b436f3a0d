//! The chosen points of a problem tuning (each objective's best, the compromise) run without
//! re-tuning in the scenarios of a scenarios file (docs/problems.md, "Robustness"): every
//! objective and constraint of the problem in every scenario, and how much the first objective
//! grows against the nominal run. Pure: it returns the table; `crate::artifacts` writes it.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::Progress;
use super::evaluator::Evaluator;
use super::problem_tune::Fitness;
use super::scenarios::Scenario;
use crate::error::{Error, Result};
use crate::problem::Problem;
use cosim::runner::{ParamHandle, ParamValue, System};
use cosim::system::SystemConfig;

/// One point in one scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The point's name (`min_<objective>`, `compromise`).
    pub point: String,
    /// The scenario's id.
    pub scenario: String,
    /// The objectives' values (empty if the run failed).
    pub objectives: Vec<f64>,
    /// The constraints' values (empty if the run failed).
    pub constraints: Vec<f64>,
    /// Every bound of the problem held (false for a failed run).
    pub feasible: bool,
    /// Why the run failed.
    pub failure: Option<String>,
}

/// How the first objective of a point grows in the perturbed scenarios.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Degradation {
    /// The point.
    pub point: String,
    /// Median of (objective in the scenario) / (nominal objective) over the perturbed
    /// scenarios; `None` if a run failed or the nominal value is 0 (unbounded).
    pub median_ratio: Option<f64>,
    /// The largest such ratio; `None` if unbounded.
    pub worst_ratio: Option<f64>,
    /// Perturbed scenarios run, and how many failed.
    pub scenarios: usize,
    /// Failed runs among them.
    pub failed: usize,
}

/// The study's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProblemRobustness {
    /// The points and their parameter values.
    pub points: Vec<(String, Vec<f64>)>,
    /// The scenarios, the nominal one first.
    pub scenarios: Vec<Scenario>,
    /// Point by scenario, in that order.
    pub rows: Vec<Row>,
    /// Per point.
    pub degradation: Vec<Degradation>,
}

/// Runs every point of `points` (parameter values in the order of the problem's variables) in
/// every scenario (`base` with the scenario's overrides; a nominal one is added first if the
/// list has none), with `fixed` set before the point's values in every run.
pub fn run(
    problem: &Problem,
    base: &SystemConfig,
    fixed: &[(&str, ParamValue)],
    points: &[(String, Vec<f64>)],
    scenarios: &[Scenario],
    progress: &dyn Progress,
    cancel: &AtomicBool,
) -> Result<ProblemRobustness> {
    let mut scenarios = scenarios.to_vec();
    if !scenarios.iter().any(Scenario::is_nominal) {
        scenarios.insert(
            0,
            Scenario {
                id: "nominal".into(),
                name: "nominal".into(),
                set: Vec::new(),
                algorithm: None,
            },
        );
    } else if let Some(i) = scenarios.iter().position(Scenario::is_nominal) {
        let nominal = scenarios.remove(i);
        scenarios.insert(0, nominal);
    }
    struct Case {
        evaluator: Evaluator,
        fixed: Vec<(ParamHandle, ParamValue)>,
    }
    let cases = scenarios
        .iter()
        .map(|s| {
            let make = || -> Result<Case> {
                let system = Arc::new(System::new(s.system(base)?)?);
                let fixed = fixed
                    .iter()
                    .map(|(path, v)| Ok((system.parameter(path)?, *v)))
                    .collect::<Result<Vec<_>>>()?;
                Ok(Case {
                    evaluator: Evaluator::for_problem(system, problem, false)?,
                    fixed,
                })
            };
            make().map_err(|e| Error::config(format!("scenario \"{}\"", s.id), e.to_string()))
        })
        .collect::<Result<Vec<_>>>()?;
    let jobs: Vec<(usize, usize)> = (0..points.len())
        .flat_map(|p| (0..scenarios.len()).map(move |s| (p, s)))
        .collect();
    progress.start(jobs.len() as u64, "robustness scenarios");
    let rows: Vec<Option<Row>> = jobs
        .par_iter()
        .map(|&(p, s)| {
            if cancel.load(Ordering::Relaxed) {
                return None;
            }
            let case = &cases[s];
            let fitness = Fitness::new(problem, &case.evaluator, case.fixed.clone()).ok()?;
            let (name, x) = &points[p];
            let o = case
                .evaluator
                .evaluate_problem(&fitness.settings_of_values(x));
            progress.inc(1);
            let measured = o.measured.filter(|m| m.is_finite() && o.failure.is_none());
            let failure = match (&o.failure, &measured) {
                (Some(why), _) => Some(why.clone()),
                (None, None) => Some("non-finite measures".into()),
                (None, Some(_)) => None,
            };
            let (objectives, constraints) = measured
                .map(|m| (m.objectives, m.constraints))
                .unwrap_or_default();
            let feasible = failure.is_none()
                && problem
                    .evaluation(
                        Some(&crate::problem::Measured {
                            objectives: objectives.clone(),
                            constraints: constraints.clone(),
                        }),
                        1.0,
                        false,
                    )
                    .g
                    .iter()
                    .all(|&g| g <= 0.0);
            Some(Row {
                point: name.clone(),
                scenario: scenarios[s].id.clone(),
                objectives,
                constraints,
                feasible,
                failure,
            })
        })
        .collect();
    progress.finish();
    let rows = rows
        .into_iter()
        .collect::<Option<Vec<_>>>()
        .ok_or_else(|| Error::config("robustness", "cancelled (Ctrl-C); nothing written"))?;
    let degradation = points
        .iter()
        .map(|(name, _)| degradation_of(name, &rows))
        .collect();
    Ok(ProblemRobustness {
        points: points.to_vec(),
        scenarios,
        rows,
        degradation,
    })
}

/// The growth of the first objective of `point` (its nominal row first among its rows).
fn degradation_of(point: &str, rows: &[Row]) -> Degradation {
    let mine: Vec<&Row> = rows.iter().filter(|r| r.point == point).collect();
    let nominal = mine.first().and_then(|r| r.objectives.first().copied());
    let perturbed = &mine[1.min(mine.len())..];
    let ratios: Vec<Option<f64>> = perturbed
        .iter()
        .map(|r| {
            let value = r.objectives.first().copied()?;
            let base = nominal.filter(|&n| n > 0.0)?;
            Some(value / base)
        })
        .collect();
    let failed = perturbed.iter().filter(|r| r.failure.is_some()).count();
    let bounded: Option<Vec<f64>> = ratios.iter().copied().collect();
    let (median_ratio, worst_ratio) = match bounded {
        Some(v) if !v.is_empty() => {
            let worst = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (Some(crate::experiments::median(v)), Some(worst))
        }
        _ => (None, None),
    };
    Degradation {
        point: point.to_string(),
        median_ratio,
        worst_ratio,
        scenarios: perturbed.len(),
        failed,
    }
}
