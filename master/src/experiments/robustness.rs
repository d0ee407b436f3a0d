//! The robustness study (docs/model.md 3.7): without re-tuning, each reported controller (IT2
//! min f1, IT2 usable compromise, type-1 min f1, PSO PID) runs the trajectory in each scenario
//! (nominal, payload, friction, geometry, sensor noise, one-step delay, 2 ms sampling). The
//! table gives f1, f2, max |e| and f1 relative to the controller's nominal f1; a failed run is
//! marked failed and never scored. The verdict compares the median and the worst f1 ratio over
//! the perturbed scenarios, a failed run counting as an unbounded ratio.

use std::fmt::Write as _;
use std::sync::Arc;
use std::sync::atomic::Ordering;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::baseline::PidResult;
pub use super::scenarios::Scenario;
use super::tune::TuneResult;
use super::{Context, ControllerHandles, Evaluator};
use crate::error::{Error, Result};
use crate::experiments::median;
use cosim::runner::System;
use cosim::system::{Algorithm, SystemConfig};

/// The gains of a reported controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Gains {
    /// The PID-type fuzzy controller (IT2 for alpha > 0, type-1 for alpha = 0).
    Fuzzy {
        /// Blurring degree (`None`: the controller has none, a `.fis` controller).
        alpha: Option<f64>,
        /// Output scaling factor.
        ku: f64,
        /// [Kp, Kd, Ki, Ka].
        x: [f64; 4],
    },
    /// The plain PID, [Kp, Ki, Kd].
    Pid {
        /// [Kp, Ki, Kd].
        gains: [f64; 3],
    },
}

/// A controller of the study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    /// Its name in the report ("IT2 min f1", ...).
    pub name: String,
    /// Its gains.
    pub gains: Gains,
    /// The controller FMU it runs in, where not the system's own (a `.fis` controller beside
    /// the paper's baselines, `master paper --controller`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fmu: Option<std::path::PathBuf>,
}

/// Names of the controllers, in the order of docs/model.md 3.7.
pub const IT2_MIN_F1: &str = "IT2 min f1";
/// The IT2 usable compromise.
pub const IT2_COMPROMISE: &str = "IT2 usable compromise";
/// The type-1 FLC's min f1 point.
pub const TYPE1_MIN_F1: &str = "type-1 min f1";
/// The PSO-tuned PID.
pub const PSO_PID: &str = "PSO PID";

fn plant_value(base: &SystemConfig, name: &str, nominal: f64) -> f64 {
    base.fmu
        .iter()
        .find(|f| f.name == "plant")
        .and_then(|f| f.parameters.get(name))
        .and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)))
        .unwrap_or(nominal)
}

/// The scenarios of docs/model.md 3.7 on `base` (10: nominal, payload 0 / 2 / 3 kg, friction
/// x2 and x4, arms +5 % with rods -5 %, sensor noise, one-step delay, 2 ms sampling).
pub fn scenarios(base: &SystemConfig) -> Vec<Scenario> {
    let p = delta::RobotParams::default();
    let fv = plant_value(base, "Fv", p.fv);
    let fc = plant_value(base, "Fc", p.fc);
    let l_arm = plant_value(base, "l_arm", p.geometry.l_arm);
    let l_rod = plant_value(base, "l_rod", p.geometry.l_rod);
    let mut out = vec![Scenario::new("nominal", "nominal", Vec::new())];
    for m in [0, 2, 3] {
        out.push(Scenario::new(
            &format!("payload-{m}kg"),
            &format!("payload {m} kg"),
            vec![format!("plant.m_payload={m}.0")],
        ));
    }
    for k in [2, 4] {
        out.push(Scenario::new(
            &format!("friction-x{k}"),
            &format!("friction x{k}"),
            vec![
                format!("plant.Fv={:?}", fv * k as f64),
                format!("plant.Fc={:?}", fc * k as f64),
            ],
        ));
    }
    out.push(Scenario::new(
        "geometry",
        "arms +5 %, rods -5 %",
        vec![
            format!("plant.l_arm={:?}", l_arm * 1.05),
            format!("plant.l_rod={:?}", l_rod * 0.95),
        ],
    ));
    out.push(Scenario::new(
        "noise",
        "sensor noise",
        vec![
            "plant.q_noise=2e-4".into(),
            "plant.qd_noise=2e-2".into(),
            "plant.seed=1".into(),
        ],
    ));
    out.push(Scenario {
        algorithm: Some(Algorithm::Jacobi),
        ..Scenario::new("delay", "one-step delay (Jacobi)", Vec::new())
    });
    out.push(Scenario::new(
        "sampling-2ms",
        "2 ms sampling",
        vec!["master.step=0.002".into()],
    ));
    out
}

/// The scenarios named by `ids` (the nominal one always included, first, for the ratios).
pub fn select(all: &[Scenario], ids: &[String]) -> Result<Vec<Scenario>> {
    if ids.is_empty() {
        return Ok(all.to_vec());
    }
    let known: Vec<&str> = all.iter().map(|s| s.id.as_str()).collect();
    for id in ids {
        if !known.contains(&id.as_str()) {
            return Err(Error::config(
                "--scenarios",
                format!("unknown scenario \"{id}\" (one of {})", known.join(", ")),
            ));
        }
    }
    Ok(all
        .iter()
        .filter(|s| s.is_nominal() || ids.contains(&s.id))
        .cloned()
        .collect())
}

/// The reported controllers of a finished run (those present).
pub fn controllers(
    it2: Option<&TuneResult>,
    type1: Option<&TuneResult>,
    pid: Option<&PidResult>,
) -> Vec<Controller> {
    let fuzzy = |name: &str, t: &TuneResult, p: &super::tune::ParetoPoint| Controller {
        name: name.into(),
        gains: Gains::Fuzzy {
            alpha: t.config.alpha,
            ku: t.config.ku,
            x: p.x(),
        },
        fmu: None,
    };
    let mut out = Vec::new();
    if let Some(t) = it2 {
        if let Some(p) = &t.min_f1 {
            out.push(fuzzy(IT2_MIN_F1, t, p));
        }
        // Only a compromise chosen among usable points (older files chose among all).
        if let Some(p) = t.compromise.as_ref().filter(|p| p.usable()) {
            out.push(fuzzy(IT2_COMPROMISE, t, p));
        }
    }
    if let Some(t) = type1
        && let Some(p) = &t.min_f1
    {
        out.push(fuzzy(TYPE1_MIN_F1, t, p));
    }
    if let Some(p) = pid {
        out.push(Controller {
            name: PSO_PID.into(),
            gains: Gains::Pid { gains: p.gains },
            fmu: None,
        });
    }
    out
}

/// One controller in one scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Controller name.
    pub controller: String,
    /// Scenario id.
    pub scenario: String,
    /// The run reached the stop time with finite objectives.
    pub completed: bool,
    /// Why not.
    pub failure: Option<String>,
    /// ITAE (rad s^2), on the scenario's own samples; `None` when failed.
    pub f1: Option<f64>,
    /// Mean |tau| summed (N m); `None` when failed.
    pub f2: Option<f64>,
    /// Largest |e_i,k| (rad); `None` when failed.
    pub max_abs_error: Option<f64>,
    /// f1 / the controller's nominal f1; `None` when this or the nominal run failed.
    pub f1_ratio: Option<f64>,
}

/// How much one controller degrades over the perturbed scenarios.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Degradation {
    /// Controller name.
    pub controller: String,
    /// Median f1 ratio over the perturbed scenarios (a failed run counts as unbounded;
    /// `None` = unbounded).
    pub median_ratio: Option<f64>,
    /// Largest f1 ratio (`None` = unbounded: some run failed).
    pub worst_ratio: Option<f64>,
    /// Perturbed scenarios run.
    pub scenarios: usize,
    /// Of which failed.
    pub failed: usize,
}

/// The study's result (`robustness.json`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RobustnessResult {
    /// The controllers.
    pub controllers: Vec<Controller>,
    /// The scenarios, nominal first.
    pub scenarios: Vec<Scenario>,
    /// One row per controller and scenario (scenario-major).
    pub rows: Vec<Row>,
    /// Per controller, over the perturbed scenarios.
    pub degradation: Vec<Degradation>,
    /// The verdict on the paper's claim, in words, from `degradation`.
    pub verdict: String,
    /// Whether the claim holds (IT2 min f1 has a median ratio lower than type-1 min f1's and the
    /// PID's, by more than 1 %); `None` if a controller needed for the comparison is missing.
    pub claim_holds: Option<bool>,
}

impl RobustnessResult {
    /// The row of `controller` in `scenario`.
    pub fn row(&self, controller: &str, scenario: &str) -> Option<&Row> {
        self.rows
            .iter()
            .find(|r| r.controller == controller && r.scenario == scenario)
    }
}

fn settings(
    h: &ControllerHandles,
    g: &Gains,
) -> Result<Vec<(cosim::runner::ParamHandle, cosim::runner::ParamValue)>> {
    match g {
        Gains::Fuzzy { alpha, ku, x } => {
            h.check_alpha(*alpha)?;
            Ok(h.fuzzy(*alpha, *ku, *x))
        }
        Gains::Pid { gains } => h.pid(*gains),
    }
}

fn failed(controller: &str, scenario: &str, why: String) -> Row {
    Row {
        controller: controller.into(),
        scenario: scenario.into(),
        completed: false,
        failure: Some(why),
        f1: None,
        f2: None,
        max_abs_error: None,
        f1_ratio: None,
    }
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// Runs every controller in every scenario of `scenarios` on `base` and writes
/// robustness.json, robustness.csv and robustness_f1_ratio.svg.
pub fn run(
    base: &SystemConfig,
    controllers: &[Controller],
    scenarios: &[Scenario],
    ctx: &Context,
) -> Result<RobustnessResult> {
    if controllers.is_empty() {
        return Err(Error::config("robustness", "no controllers to run"));
    }
    let nominal = scenarios
        .iter()
        .find(|s| s.is_nominal())
        .map(|s| s.id.clone())
        .ok_or_else(|| Error::config("robustness", "the scenarios lack the nominal one"))?;
    // One evaluator per scenario and controller FMU; a scenario whose system cannot be made
    // (an unknown parameter, say) fails for every controller.
    let mut fmus: Vec<Option<&std::path::Path>> = Vec::new();
    for c in controllers {
        if !fmus.contains(&c.fmu.as_deref()) {
            fmus.push(c.fmu.as_deref());
        }
    }
    type Made = std::result::Result<(Evaluator, ControllerHandles), String>;
    let evaluators: Vec<Vec<Made>> = scenarios
        .iter()
        .map(|s| {
            fmus.iter()
                .map(|fmu| {
                    let make = || -> Result<(Evaluator, ControllerHandles)> {
                        let mut config = s.system(base)?;
                        if let Some(path) = fmu {
                            crate::paper_system::replace_controller(&mut config, path)?;
                        }
                        let e = Evaluator::new(Arc::new(System::new(config)?), None)?;
                        let h = ControllerHandles::new(&e)?;
                        Ok((e, h))
                    };
                    make().map_err(|e| e.to_string())
                })
                .collect()
        })
        .collect();
    let fmu_of = |c: &Controller| {
        fmus.iter()
            .position(|f| *f == c.fmu.as_deref())
            .unwrap_or_default()
    };
    let jobs: Vec<(usize, usize)> = (0..scenarios.len())
        .flat_map(|s| (0..controllers.len()).map(move |c| (s, c)))
        .collect();
    ctx.progress
        .start(jobs.len() as u64, "robustness scenarios");
    let rows: Vec<Result<Row>> = jobs
        .par_iter()
        .map(|&(si, ci)| {
            if ctx.cancel.load(Ordering::Relaxed) {
                return Err(Error::config("robustness", "cancelled (Ctrl-C)"));
            }
            let (s, c) = (&scenarios[si], &controllers[ci]);
            let row = match &evaluators[si][fmu_of(c)] {
                Err(why) => failed(&c.name, &s.id, why.clone()),
                Ok((e, h)) => {
                    let o = e.evaluate(&settings(h, &c.gains)?);
                    let (f1, f2) = (o.objectives.f1, o.objectives.f2);
                    if o.complete && o.failure.is_none() && f1.is_finite() && f2.is_finite() {
                        Row {
                            controller: c.name.clone(),
                            scenario: s.id.clone(),
                            completed: true,
                            failure: None,
                            f1: Some(f1),
                            f2: Some(f2),
                            max_abs_error: Some(o.max_abs_error),
                            f1_ratio: None,
                        }
                    } else {
                        let why = o.failure.unwrap_or_else(|| {
                            format!(
                                "stopped at {:.0} % of the run",
                                100.0 * o.fraction.clamp(0.0, 1.0)
                            )
                        });
                        failed(&c.name, &s.id, why)
                    }
                }
            };
            ctx.progress.inc(1);
            Ok(row)
        })
        .collect();
    ctx.progress.finish();
    let mut rows = rows.into_iter().collect::<Result<Vec<_>>>()?;
    let nominal_f1: Vec<Option<f64>> = controllers
        .iter()
        .map(|c| {
            rows.iter()
                .find(|r| r.controller == c.name && r.scenario == nominal)
                .and_then(|r| r.f1)
        })
        .collect();
    for r in &mut rows {
        let ci = controllers.iter().position(|c| c.name == r.controller);
        if let (Some(f1), Some(Some(n))) = (r.f1, ci.map(|i| nominal_f1[i])) {
            r.f1_ratio = finite(f1 / n);
        }
    }
    let degradation: Vec<Degradation> = controllers
        .iter()
        .map(|c| {
            let ratios: Vec<f64> = rows
                .iter()
                .filter(|r| r.controller == c.name && r.scenario != nominal)
                .map(|r| r.f1_ratio.unwrap_or(f64::INFINITY))
                .collect();
            Degradation {
                controller: c.name.clone(),
                median_ratio: finite(median(ratios.clone())),
                worst_ratio: finite(ratios.iter().copied().fold(f64::NAN, f64::max)),
                scenarios: ratios.len(),
                failed: ratios.iter().filter(|v| v.is_infinite()).count(),
            }
        })
        .collect();
    let (verdict, claim_holds) = verdict(&degradation);
    let result = RobustnessResult {
        controllers: controllers.to_vec(),
        scenarios: scenarios.to_vec(),
        rows,
        degradation,
        verdict,
        claim_holds,
    };
    Ok(result)
}

fn show_ratio(v: Option<f64>) -> String {
    v.map_or("unbounded (a run failed)".into(), |v| format!("{v:.4}"))
}

/// Medians closer than this (relative) count as equal in the verdict.
pub const VERDICT_TIE: f64 = 0.01;

/// -1, 0 or 1 as `a` is below, within [`VERDICT_TIE`] of, or above `b` (infinite: unbounded).
fn compare(a: f64, b: f64) -> i8 {
    if (a.is_infinite() && b.is_infinite()) || (a - b).abs() <= VERDICT_TIE * a.min(b) {
        0
    } else if a < b {
        -1
    } else {
        1
    }
}

/// The verdict on the paper's claim (the IT2 FLC degrades less than the type-1 FLC and the
/// PID), from the median f1 ratios over the perturbed scenarios (the worst ratio beside): it
/// holds when IT2 min f1's median is lower than both others' by more than [`VERDICT_TIE`].
fn verdict(d: &[Degradation]) -> (String, Option<bool>) {
    let get = |name: &str| d.iter().find(|x| x.controller == name);
    let key = |x: &Degradation| x.median_ratio.unwrap_or(f64::INFINITY);
    let (Some(it2), Some(t1), Some(pid)) = (get(IT2_MIN_F1), get(TYPE1_MIN_F1), get(PSO_PID))
    else {
        return (
            "Not judged: the study needs IT2 min f1, type-1 min f1 and the PSO PID.".into(),
            None,
        );
    };
    if it2.scenarios == 0 {
        return ("Not judged: no perturbed scenario was run.".into(), None);
    }
    let holds = compare(key(it2), key(t1)) < 0 && compare(key(it2), key(pid)) < 0;
    let mut s = format!(
        "Measure: the median, over the {} perturbed scenarios, of f1 / nominal f1 (a failed run \
         counts as unbounded). IT2 min f1: median {}, worst {}; type-1 min f1: median {}, worst {}; \
         PSO PID: median {}, worst {}. ",
        it2.scenarios,
        show_ratio(it2.median_ratio),
        show_ratio(it2.worst_ratio),
        show_ratio(t1.median_ratio),
        show_ratio(t1.worst_ratio),
        show_ratio(pid.median_ratio),
        show_ratio(pid.worst_ratio),
    );
    let against = |other: &Degradation, name: &str| match compare(key(it2), key(other)) {
        -1 => format!("less than the {name}"),
        0 => format!(
            "about as much as the {name} (medians within {:.0} %)",
            100.0 * VERDICT_TIE
        ),
        _ => format!("more than the {name}"),
    };
    let _ = write!(
        s,
        "By this measure the IT2 FLC degrades {} and {}: the paper's claim {}.",
        against(t1, "type-1 FLC"),
        against(pid, "PID"),
        if holds {
            "holds on our plant"
        } else {
            "does not hold on our plant"
        }
    );
    if let Some(c) = get(IT2_COMPROMISE) {
        let _ = write!(
            s,
            " The IT2 usable compromise: median {}, worst {}.",
            show_ratio(c.median_ratio),
            show_ratio(c.worst_ratio)
        );
    }
    (s, Some(holds))
}
