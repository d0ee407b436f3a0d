//! Step 1 of the paper (Sec. 5, Fig. 9 and 11): for each blurring degree alpha, the output
//! scaling factor Ku that minimises the summed RMSE of the three joints, found by a bounded
//! 1-D search (a 13-point log grid, then Brent on ln Ku between the best point's neighbours,
//! Ku in [1, 1000]); Ki = 0, Ka = Kp = Kd = 1.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{Common, ControllerHandles, Evaluator};
use crate::error::{Error, Result};
use crate::output;
use crate::report::plot::{Plot, Series, heatmap_svg};

/// Points of the log-spaced Ku grid scanned before the Brent refinement (plus one).
const GRID: usize = 12;

/// Sweep settings.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepConfig {
    /// Step of alpha (0 to 1).
    pub alpha_step: f64,
    /// Ku search interval.
    pub ku_bounds: (f64, f64),
    /// Brent tolerance on ln Ku.
    pub ku_tolerance: f64,
}

impl Default for SweepConfig {
    fn default() -> Self {
        SweepConfig {
            alpha_step: 0.05,
            ku_bounds: (1.0, 1000.0),
            ku_tolerance: 1e-3,
        }
    }
}

/// One alpha of the sweep.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepPoint {
    /// Blurring degree.
    pub alpha: f64,
    /// Best Ku.
    pub ku: f64,
    /// RMSE per joint at that Ku (rad).
    pub rmse: [f64; 3],
    /// Summed RMSE (the minimised value).
    pub rmse_sum: f64,
    /// "lower"/"upper" if the optimum sits on a bound of the Ku interval.
    pub ku_on_bound: Option<String>,
    /// Closed loops simulated.
    pub evaluations: usize,
}

/// The sweep's result.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepResult {
    /// Settings.
    pub config: SweepConfig,
    /// All alphas.
    pub points: Vec<SweepPoint>,
    /// The alpha with the lowest summed RMSE.
    pub best_alpha: f64,
    /// Its Ku.
    pub best_ku: f64,
    /// Its summed RMSE.
    pub best_rmse_sum: f64,
    /// Whether the best alpha is on a bound of [0, 1].
    pub best_alpha_on_bound: bool,
}

impl SweepResult {
    /// The sweep point closest to `alpha`.
    pub fn at(&self, alpha: f64) -> Option<&SweepPoint> {
        self.points
            .iter()
            .min_by(|a, b| (a.alpha - alpha).abs().total_cmp(&(b.alpha - alpha).abs()))
    }
}

/// Runs the sweep (alphas in parallel) and writes sweep.csv, sweep.json, fig9 and the surfaces.
pub fn run(e: &Evaluator, cfg: &SweepConfig, common: &Common) -> Result<SweepResult> {
    if !(cfg.alpha_step > 0.0 && cfg.alpha_step <= 1.0) {
        return Err(Error::config(
            "sweep",
            format!("alpha step {} must be in (0, 1]", cfg.alpha_step),
        ));
    }
    let h = ControllerHandles::new(e)?;
    let n = (1.0 / cfg.alpha_step).round() as usize;
    if ((n as f64) * cfg.alpha_step - 1.0).abs() > 1e-9 {
        return Err(Error::config(
            "sweep",
            format!(
                "alpha step {} does not divide [0, 1] into equal steps",
                cfg.alpha_step
            ),
        ));
    }
    let alphas: Vec<f64> = (0..=n)
        .map(|i| (i as f64 * cfg.alpha_step).min(1.0))
        .collect();
    let bar = common.bar(alphas.len() as u64, "step 1: alpha sweep");
    let brent = optim::scalar::BrentConfig {
        xtol_abs: cfg.ku_tolerance,
        ..Default::default()
    };
    let points: Vec<Result<SweepPoint>> = alphas
        .par_iter()
        .map(|&alpha| {
            if common.cancel.load(std::sync::atomic::Ordering::Relaxed) {
                return Err(Error::config("sweep", "cancelled (Ctrl-C)"));
            }
            // Every evaluation is kept, so that the best one is not simulated again.
            let seen = std::cell::RefCell::new(Vec::<(f64, super::Outcome)>::new());
            let objective = |ku: f64| {
                let o = e.evaluate(&h.fuzzy(alpha, ku, [1.0, 1.0, 0.0, 1.0]));
                let value = if o.complete {
                    o.objectives.rmse_sum()
                } else {
                    f64::INFINITY
                };
                seen.borrow_mut().push((ku, o));
                value
            };
            // The summed RMSE over Ku can have several local minima: scan a log grid first,
            // then refine with Brent between the best grid point's neighbours.
            let (lo, hi) = cfg.ku_bounds;
            let grid: Vec<f64> = (0..=GRID)
                .map(|j| lo * (hi / lo).powf(j as f64 / GRID as f64))
                .collect();
            let values: Vec<f64> = grid.iter().map(|&k| objective(k)).collect();
            let j = (0..values.len())
                .min_by(|&a, &b| values[a].total_cmp(&values[b]))
                .unwrap_or(0);
            let (a, b) = (grid[j.saturating_sub(1)], grid[(j + 1).min(GRID)]);
            let mut r = optim::scalar::minimize_log(objective, a, b, &brent)
                .map_err(|err| Error::config("sweep", err.to_string()))?;
            r.evaluations += grid.len();
            // On a bound of the whole interval, not of the bracket.
            r.on_bound = if (r.x - lo).abs() <= 1e-9 * lo {
                Some(optim::problem::Side::Lower)
            } else if (r.x - hi).abs() <= 1e-9 * hi {
                Some(optim::problem::Side::Upper)
            } else {
                None
            };
            let known = seen
                .borrow()
                .iter()
                .find(|(ku, _)| ku.to_bits() == r.x.to_bits())
                .map(|(_, o)| o.clone());
            let best = match known {
                Some(o) => o,
                None => {
                    r.evaluations += 1;
                    e.evaluate(&h.fuzzy(alpha, r.x, [1.0, 1.0, 0.0, 1.0]))
                }
            };
            bar.inc(1);
            // An incomplete run (failed somewhere) is never a result.
            let rmse = if best.complete {
                best.objectives.rmse
            } else {
                [f64::INFINITY; 3]
            };
            Ok(SweepPoint {
                alpha,
                ku: r.x,
                rmse,
                rmse_sum: rmse.iter().sum(),
                ku_on_bound: r.on_bound.map(|s| format!("{s:?}").to_lowercase()),
                evaluations: r.evaluations,
            })
        })
        .collect();
    bar.finish_and_clear();
    let points = points.into_iter().collect::<Result<Vec<_>>>()?;
    let best = points
        .iter()
        .filter(|p| p.rmse_sum.is_finite())
        .min_by(|a, b| a.rmse_sum.total_cmp(&b.rmse_sum))
        .ok_or_else(|| Error::config("sweep", "no alpha gave a complete run"))?;
    let result = SweepResult {
        config: cfg.clone(),
        best_alpha: best.alpha,
        best_ku: best.ku,
        best_rmse_sum: best.rmse_sum,
        best_alpha_on_bound: best.alpha <= 0.0 || best.alpha >= 1.0,
        points: points.clone(),
    };
    // Files.
    let columns: Vec<String> = [
        "alpha",
        "Ku",
        "rmse_1",
        "rmse_2",
        "rmse_3",
        "rmse_sum",
        "Ku_on_bound",
        "evaluations",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let mut data = Vec::new();
    for p in &points {
        let bound = match p.ku_on_bound.as_deref() {
            Some("lower") => -1.0,
            Some(_) => 1.0,
            None => 0.0,
        };
        data.extend_from_slice(&[
            p.alpha,
            p.ku,
            p.rmse[0],
            p.rmse[1],
            p.rmse[2],
            p.rmse_sum,
            bound,
            p.evaluations as f64,
        ]);
    }
    output::write_csv(&common.path("sweep.csv"), &columns, &data)?;
    output::write_json(&common.path("sweep.json"), &result)?;
    let a: Vec<f64> = points.iter().map(|p| p.alpha).collect();
    let mut plot = Plot {
        title: "Fig. 9: RMSE of each joint against the blurring degree (Ku optimised per alpha)"
            .into(),
        x_label: "blurring degree alpha".into(),
        y_label: "RMSE (rad)".into(),
        ..Default::default()
    };
    for j in 0..3 {
        plot.series.push(Series::line(
            format!("joint {}", j + 1),
            a.clone(),
            points.iter().map(|p| p.rmse[j]).collect(),
        ));
    }
    output::write_atomic(
        &common.path("fig9_rmse_vs_alpha.svg"),
        plot.to_svg().as_bytes(),
    )?;
    let ku_plot = Plot {
        title: "Best output scaling factor Ku against alpha".into(),
        x_label: "blurring degree alpha".into(),
        y_label: "Ku (N m)".into(),
        series: vec![Series::line(
            "Ku*",
            a,
            points.iter().map(|p| p.ku).collect(),
        )],
        log_y: true,
    };
    output::write_atomic(
        &common.path("sweep_ku_vs_alpha.svg"),
        ku_plot.to_svg().as_bytes(),
    )?;
    for alpha in [0.0, 0.5, 1.0] {
        write_surface(common, alpha)?;
    }
    Ok(result)
}

/// The control surface U(E, Ed) of the fuzzy core at `alpha` (Fig. 11): CSV and SVG heat map.
pub fn write_surface(common: &Common, alpha: f64) -> Result<()> {
    let flc = it2_fuzzy::flc::It2Flc::new(it2_fuzzy::flc::FlcConfig {
        alpha,
        ..Default::default()
    })
    .map_err(|e| Error::config("surface", format!("{e:?}")))?;
    let n = 41;
    let grid: Vec<f64> = (0..n)
        .map(|i| -1.0 + 2.0 * i as f64 / (n - 1) as f64)
        .collect();
    let mut z = Vec::new();
    let mut data = Vec::new();
    for &ed in &grid {
        let mut row = Vec::new();
        for &e in &grid {
            let u = flc.output(e, ed);
            row.push(u);
            data.extend_from_slice(&[e, ed, u]);
        }
        z.push(row);
    }
    let tag = format!("{alpha:.1}").replace('.', "_");
    let cols: Vec<String> = ["E", "Ed", "U"].iter().map(|s| s.to_string()).collect();
    output::write_csv(
        &common.path(&format!("surface_alpha_{tag}.csv")),
        &cols,
        &data,
    )?;
    let svg = heatmap_svg(
        &format!("Fig. 11: control surface U(E, Ed), alpha = {alpha}"),
        "E",
        "Ed",
        &grid,
        &grid,
        &z,
    );
    output::write_atomic(
        &common.path(&format!("fig11_surface_alpha_{tag}.svg")),
        svg.as_bytes(),
    )
}
