//! Step 1 of the paper (Sec. 5, Fig. 8-11; docs/model.md section 3.3): for each blurring degree
//! alpha, the output scaling factor Ku, with Ki = 0, Ka = Kp = Kd = 1.
//!
//! - [`KuRule::Margin`] (default): the ultimate-gain rule. A log scan of Ku over [1, 1e4] and a
//!   bisection in ln Ku find Ku_crit, the smallest Ku at which the loop is not stable; then
//!   Ku = Ku_crit / 2, a gain margin of 2 (6 dB).
//! - [`KuRule::Search`]: the first reading, the Ku minimising the summed RMSE (a 13-point log
//!   grid, then Brent on ln Ku between the best point's neighbours, Ku in [1, 1000]). Its
//!   margin Ku_crit / Ku is reported too.
//!
//! The chosen alpha has the least summed RMSE at its Ku.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Deserializer, Serialize};

use super::{Context, ControllerHandles, Evaluator, Outcome};
use crate::error::{Error, Result};

/// Points of the log-spaced Ku grid of the free search (plus one).
pub const GRID: usize = 12;

/// The gain margin of the revised rule: Ku = Ku_crit / 2 (6 dB).
pub const GAIN_MARGIN: f64 = 2.0;

pub use crate::paper::{PAPER_ALPHA, PAPER_KU};

/// Step-1 gains other than Ku: `[Kp, Kd, Ki, Ka] = [1, 1, 0, 1]`.
const STEP1_GAINS: [f64; 4] = [1.0, 1.0, 0.0, 1.0];

/// How Ku is chosen for each alpha.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum KuRule {
    /// Ku = Ku_crit / 2: the ultimate-gain rule with a gain margin of 2 (docs/model.md 3.3).
    #[default]
    Margin,
    /// The Ku that minimises the summed RMSE (the first reading; no margin).
    Search,
}

/// Sweep settings.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct SweepConfig {
    /// Step of alpha (0 to 1).
    pub alpha_step: f64,
    /// How Ku is chosen.
    pub ku_rule: KuRule,
    /// Ku interval of the free search (`--ku-rule search`).
    pub ku_bounds: (f64, f64),
    /// Brent tolerance on ln Ku of the free search.
    pub ku_tolerance: f64,
    /// Ku interval of the stability scan.
    pub scan_bounds: (f64, f64),
    /// Points of the log-spaced stability scan, both ends included.
    pub scan_points: usize,
    /// Bisection stops when Ku_crit's bracket [stable, unstable] is this narrow (relative).
    pub bisection_tolerance: f64,
    /// Not stable: f2 above this times the reference f2 (or the run failed).
    pub instability_ratio: f64,
}

impl Default for SweepConfig {
    fn default() -> Self {
        SweepConfig {
            alpha_step: 0.05,
            ku_rule: KuRule::Margin,
            ku_bounds: (1.0, 1000.0),
            ku_tolerance: 1e-3,
            scan_bounds: (1.0, 1e4),
            scan_points: 33,
            bisection_tolerance: 0.01,
            instability_ratio: 1.5,
        }
    }
}

/// Reads `null` (how JSON writes a non-finite number) as +inf.
fn inf_if_null<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
}

/// [`inf_if_null`] for the three joints.
fn inf_if_null3<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<[f64; 3], D::Error> {
    let v = <[Option<f64>; 3]>::deserialize(d)?;
    Ok(v.map(|x| x.unwrap_or(f64::INFINITY)))
}

/// One alpha of the sweep: the alpha and step 1's choice of Ku there (its fields are read
/// through the point, `p.ku`; in JSON they follow alpha, in one object).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepPoint {
    /// Blurring degree.
    pub alpha: f64,
    /// Ku and its runs at this alpha.
    #[serde(flatten)]
    pub choice: KuChoice,
}

impl std::ops::Deref for SweepPoint {
    type Target = KuChoice;
    fn deref(&self) -> &KuChoice {
        &self.choice
    }
}

/// Step 1's choice of Ku at one setting of the input sets (an alpha of the sweep, or the sets
/// of a controller without a blurring degree), with Ku_crit and the runs at Ku and 2 Ku.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KuChoice {
    /// The chosen Ku (Ku_crit / 2, or the free search's optimum).
    pub ku: f64,
    /// RMSE per joint at that Ku (rad).
    #[serde(deserialize_with = "inf_if_null3")]
    pub rmse: [f64; 3],
    /// Summed RMSE at that Ku (rad).
    #[serde(deserialize_with = "inf_if_null")]
    pub rmse_sum: f64,
    /// "lower"/"upper" if Ku sits on a bound: of the search interval, or for the margin rule
    /// "upper" when no Ku_crit was found in the scan, "lower" when the scan's first Ku was
    /// already not stable.
    pub ku_on_bound: Option<String>,
    /// Closed loops simulated for this alpha (these sets).
    pub evaluations: usize,
    /// The smallest Ku found not stable (the bisection bracket's unstable end); `None` when
    /// the whole scan was stable.
    #[serde(default)]
    pub ku_crit: Option<f64>,
    /// Whether a Ku_crit was found in the scan interval (else Ku = upper scan bound / 2).
    #[serde(default)]
    pub ku_crit_found: bool,
    /// Ku_crit / Ku: 2 for the margin rule, about 1 for the free search.
    #[serde(default)]
    pub margin: Option<f64>,
    /// The reference f2 of the stability test (N m): f2 of the last scan run before the
    /// first jump.
    #[serde(default)]
    pub f2_ref: f64,
    /// ITAE at Ku (rad s^2).
    #[serde(default, deserialize_with = "inf_if_null")]
    pub f1: f64,
    /// Mean |torque| summed over the joints at Ku (N m).
    #[serde(default, deserialize_with = "inf_if_null")]
    pub f2: f64,
    /// The run at Ku is stable by the rule's test.
    #[serde(default)]
    pub stable: bool,
    /// f2 of the run at 2 Ku (N m; of the rows simulated if it failed).
    #[serde(default, deserialize_with = "inf_if_null")]
    pub f2_at_2ku: f64,
    /// The run at 2 Ku reached the stop time.
    #[serde(default)]
    pub complete_at_2ku: bool,
    /// The run at 2 Ku is stable by the rule's test (false where Ku_crit = 2 Ku).
    #[serde(default)]
    pub stable_at_2ku: bool,
}

/// A figure written by the sweep.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepFigure {
    /// File name in the output folder.
    pub file: String,
    /// Caption.
    pub caption: String,
}

/// The sweep's result.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepResult {
    /// Settings.
    pub config: SweepConfig,
    /// All alphas.
    pub points: Vec<SweepPoint>,
    /// The chosen alpha: the lowest summed RMSE at its Ku.
    pub best_alpha: f64,
    /// Its Ku.
    pub best_ku: f64,
    /// Its summed RMSE.
    #[serde(deserialize_with = "inf_if_null")]
    pub best_rmse_sum: f64,
    /// Whether the best alpha is on a bound of [0, 1].
    pub best_alpha_on_bound: bool,
    /// The gain margin of the margin rule.
    #[serde(default)]
    pub gain_margin: f64,
    /// Figures written (SVG), in report order.
    #[serde(default)]
    pub figures: Vec<SweepFigure>,
    /// Wall time of the sweep (s).
    #[serde(default)]
    pub wall_seconds: f64,
    /// The system swept (TOML, with every `--set` and `--algorithm`): `tune` and `baseline`
    /// take alpha and Ku from this file only for the same system. Empty in older files.
    #[serde(default)]
    pub system: String,
}

impl SweepResult {
    /// The sweep point closest to `alpha`.
    pub fn at(&self, alpha: f64) -> Option<&SweepPoint> {
        self.points
            .iter()
            .min_by(|a, b| (a.alpha - alpha).abs().total_cmp(&(b.alpha - alpha).abs()))
    }

    /// The chosen alpha's point.
    pub fn best(&self) -> Option<&SweepPoint> {
        self.at(self.best_alpha)
    }

    /// Total closed loops simulated.
    pub fn evaluations(&self) -> usize {
        self.points.iter().map(|p| p.evaluations).sum()
    }
}

/// The rule's stability test: the run completed and its f2 is at most `ratio * f2_ref`.
pub fn is_stable(o: &Outcome, f2_ref: f64, ratio: f64) -> bool {
    o.complete && o.objectives.f2.is_finite() && o.objectives.f2 <= ratio * f2_ref
}

/// The runs of one alpha, kept by Ku so that none is simulated twice.
struct Runs<'a> {
    e: &'a Evaluator,
    h: &'a ControllerHandles,
    alpha: Option<f64>,
    seen: Vec<(f64, Outcome)>,
}

impl<'a> Runs<'a> {
    fn new(e: &'a Evaluator, h: &'a ControllerHandles, alpha: Option<f64>) -> Self {
        Runs {
            e,
            h,
            alpha,
            seen: Vec::new(),
        }
    }

    fn run(&mut self, ku: f64) -> Outcome {
        if let Some((_, o)) = self.seen.iter().find(|(k, _)| k.to_bits() == ku.to_bits()) {
            return o.clone();
        }
        let o = self.e.evaluate(&self.h.fuzzy(self.alpha, ku, STEP1_GAINS));
        self.seen.push((ku, o.clone()));
        o
    }
}

/// Ku_crit of one alpha (docs/model.md section 3.3).
#[derive(Clone, Debug, PartialEq)]
pub struct CriticalGain {
    /// The smallest Ku found not stable; `None` if the whole scan was stable.
    pub ku_crit: Option<f64>,
    /// The scan's first Ku was already not stable (Ku_crit is then that Ku).
    pub unstable_at_lowest: bool,
    /// The reference f2 of the test (N m).
    pub f2_ref: f64,
}

/// The log-spaced scan grid over `bounds`, both ends exact.
fn scan_grid(bounds: (f64, f64), points: usize) -> Vec<f64> {
    let (lo, hi) = bounds;
    let n = points.max(2);
    (0..n)
        .map(|j| {
            if j + 1 == n {
                hi
            } else {
                lo * (hi / lo).powf(j as f64 / (n - 1) as f64)
            }
        })
        .collect()
}

/// Scan and bisection for Ku_crit. The reference f2 is that of the last scan run before the
/// first jump (a failed run, or f2 above `instability_ratio` times the previous run's): at low
/// Ku the torque, and f2 with it, grows with Ku, so a fixed smallest f2 would not do.
fn critical_gain(runs: &mut Runs, cfg: &SweepConfig, cancel: &AtomicBool) -> Result<CriticalGain> {
    let grid = scan_grid(cfg.scan_bounds, cfg.scan_points);
    let ratio = cfg.instability_ratio;
    let mut outcomes: Vec<Outcome> = Vec::new();
    let mut f2_ref: Option<f64> = None;
    for &ku in &grid {
        if cancel.load(Ordering::Relaxed) {
            return Err(Error::config("sweep", "cancelled (Ctrl-C)"));
        }
        let o = runs.run(ku);
        let f2 = o.objectives.f2;
        let jump = !o.complete
            || !f2.is_finite()
            || f2_ref.is_some_and(|prev| prev > 0.0 && f2 > ratio * prev);
        outcomes.push(o);
        if jump {
            break;
        }
        f2_ref = Some(f2);
    }
    let Some(f2_ref) = f2_ref else {
        return Ok(CriticalGain {
            ku_crit: Some(grid[0]),
            unstable_at_lowest: true,
            f2_ref: 0.0,
        });
    };
    let Some(j) = outcomes.iter().position(|o| !is_stable(o, f2_ref, ratio)) else {
        return Ok(CriticalGain {
            ku_crit: None,
            unstable_at_lowest: false,
            f2_ref,
        });
    };
    if j == 0 {
        return Ok(CriticalGain {
            ku_crit: Some(grid[0]),
            unstable_at_lowest: true,
            f2_ref,
        });
    }
    let (mut lo, mut hi) = (grid[j - 1], grid[j]);
    while hi / lo > 1.0 + cfg.bisection_tolerance {
        if cancel.load(Ordering::Relaxed) {
            return Err(Error::config("sweep", "cancelled (Ctrl-C)"));
        }
        let mid = (lo * hi).sqrt();
        if is_stable(&runs.run(mid), f2_ref, ratio) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(CriticalGain {
        ku_crit: Some(hi),
        unstable_at_lowest: false,
        f2_ref,
    })
}

/// The free search: the Ku minimising the summed RMSE, and on which bound it sits.
fn search_ku(runs: &mut Runs, cfg: &SweepConfig) -> Result<(f64, Option<String>)> {
    let brent = optim::scalar::BrentConfig {
        xtol_abs: cfg.ku_tolerance,
        ..Default::default()
    };
    let mut objective = |ku: f64| {
        let o = runs.run(ku);
        if o.complete {
            o.objectives.rmse_sum()
        } else {
            f64::INFINITY
        }
    };
    // The summed RMSE over Ku can have several local minima: scan a log grid first,
    // then refine with Brent between the best grid point's neighbours.
    let (lo, hi) = cfg.ku_bounds;
    let grid = scan_grid((lo, hi), GRID + 1);
    let values: Vec<f64> = grid.iter().map(|&k| objective(k)).collect();
    let j = (0..values.len())
        .min_by(|&a, &b| values[a].total_cmp(&values[b]))
        .unwrap_or(0);
    let (a, b) = (grid[j.saturating_sub(1)], grid[(j + 1).min(GRID)]);
    let r = optim::scalar::minimize_log(objective, a, b, &brent)
        .map_err(|err| Error::config("sweep", err.to_string()))?;
    // On a bound of the whole interval, not of the bracket.
    let on_bound = if (r.x - lo).abs() <= 1e-9 * lo {
        Some("lower".to_string())
    } else if (r.x - hi).abs() <= 1e-9 * hi {
        Some("upper".to_string())
    } else {
        None
    };
    Ok((r.x, on_bound))
}

/// One setting of the sets (an alpha, or none for a controller without one): Ku_crit, the
/// chosen Ku, and the runs at Ku and 2 Ku.
fn choose_ku(
    e: &Evaluator,
    h: &ControllerHandles,
    alpha: Option<f64>,
    cfg: &SweepConfig,
    cancel: &AtomicBool,
) -> Result<KuChoice> {
    if cancel.load(Ordering::Relaxed) {
        return Err(Error::config("sweep", "cancelled (Ctrl-C)"));
    }
    let mut runs = Runs::new(e, h, alpha);
    let crit = critical_gain(&mut runs, cfg, cancel)?;
    let (ku, ku_on_bound) = match cfg.ku_rule {
        KuRule::Margin => match crit.ku_crit {
            Some(k) if crit.unstable_at_lowest => (k / GAIN_MARGIN, Some("lower".to_string())),
            Some(k) => (k / GAIN_MARGIN, None),
            None => (cfg.scan_bounds.1 / GAIN_MARGIN, Some("upper".to_string())),
        },
        KuRule::Search => search_ku(&mut runs, cfg)?,
    };
    let at_ku = runs.run(ku);
    let at_2ku = runs.run(GAIN_MARGIN * ku);
    let ratio = cfg.instability_ratio;
    let rmse = if at_ku.complete {
        at_ku.objectives.rmse
    } else {
        [f64::INFINITY; 3]
    };
    let finite = |x: f64| if x.is_finite() { x } else { f64::INFINITY };
    Ok(KuChoice {
        ku,
        rmse,
        rmse_sum: rmse.iter().sum(),
        ku_on_bound,
        evaluations: runs.seen.len(),
        ku_crit: crit.ku_crit,
        ku_crit_found: crit.ku_crit.is_some(),
        margin: crit.ku_crit.map(|k| k / ku),
        f2_ref: crit.f2_ref,
        f1: if at_ku.complete {
            finite(at_ku.objectives.f1)
        } else {
            f64::INFINITY
        },
        f2: if at_ku.complete {
            finite(at_ku.objectives.f2)
        } else {
            f64::INFINITY
        },
        stable: is_stable(&at_ku, crit.f2_ref, ratio),
        f2_at_2ku: finite(at_2ku.objectives.f2),
        complete_at_2ku: at_2ku.complete,
        stable_at_2ku: is_stable(&at_2ku, crit.f2_ref, ratio),
    })
}

/// The alphas of the sweep, 0 to 1 in equal steps.
fn alphas(step: f64) -> Result<Vec<f64>> {
    if !(step > 0.0 && step <= 1.0) {
        return Err(Error::config(
            "sweep",
            format!("alpha step {step} must be in (0, 1]"),
        ));
    }
    let n = (1.0 / step).round() as usize;
    if ((n as f64) * step - 1.0).abs() > 1e-9 {
        return Err(Error::config(
            "sweep",
            format!("alpha step {step} does not divide [0, 1] into equal steps"),
        ));
    }
    Ok((0..=n).map(|i| (i as f64 * step).min(1.0)).collect())
}

/// Checks the scan settings.
fn check(cfg: &SweepConfig) -> Result<()> {
    let (lo, hi) = cfg.scan_bounds;
    let (slo, shi) = cfg.ku_bounds;
    let bad = if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        Some(format!("scan bounds [{lo}, {hi}] must satisfy 0 < lo < hi"))
    } else if !(slo > 0.0 && shi > slo && shi.is_finite()) {
        Some(format!(
            "search bounds [{slo}, {shi}] must satisfy 0 < lo < hi"
        ))
    } else if cfg.scan_points < 2 {
        Some("the scan needs at least 2 points".into())
    } else if !(cfg.bisection_tolerance > 0.0 && cfg.bisection_tolerance.is_finite()) {
        Some(format!(
            "bisection tolerance {} must be positive",
            cfg.bisection_tolerance
        ))
    } else if !(cfg.instability_ratio > 1.0 && cfg.instability_ratio.is_finite()) {
        Some(format!(
            "instability ratio {} must exceed 1",
            cfg.instability_ratio
        ))
    } else {
        None
    };
    match bad {
        Some(m) => Err(Error::config("sweep", m)),
        None => Ok(()),
    }
}

/// Runs the sweep (alphas in parallel, each alpha's runs in order, so the result does not
/// depend on the number of threads) and writes sweep.csv, sweep.json and the figures. `e`
/// should simulate every run to the end (no ITAE early stop): a stopped run counts as failed.
pub fn run(e: &Evaluator, cfg: &SweepConfig, ctx: &Context) -> Result<SweepResult> {
    let start = std::time::Instant::now();
    check(cfg)?;
    let alphas = alphas(cfg.alpha_step)?;
    let h = ControllerHandles::with_alpha(e)?;
    let label = match cfg.ku_rule {
        KuRule::Margin => "step 1: Ku_crit per alpha",
        KuRule::Search => "step 1: Ku search per alpha",
    };
    ctx.progress.start(alphas.len() as u64, label);
    let points: Vec<Result<SweepPoint>> = alphas
        .par_iter()
        .map(|&alpha| {
            let p = choose_ku(e, &h, Some(alpha), cfg, &ctx.cancel)
                .map(|choice| SweepPoint { alpha, choice });
            ctx.progress.inc(1);
            p
        })
        .collect();
    ctx.progress.finish();
    let points = points.into_iter().collect::<Result<Vec<_>>>()?;
    let best = points
        .iter()
        .filter(|p| p.rmse_sum.is_finite() && (cfg.ku_rule == KuRule::Search || p.stable))
        .min_by(|a, b| a.rmse_sum.total_cmp(&b.rmse_sum))
        .ok_or_else(|| Error::config("sweep", "no alpha gave a stable, complete run at its Ku"))?;
    let mut result = SweepResult {
        config: cfg.clone(),
        best_alpha: best.alpha,
        best_ku: best.ku,
        best_rmse_sum: best.rmse_sum,
        best_alpha_on_bound: best.alpha <= 0.0 || best.alpha >= 1.0,
        points: points.clone(),
        gain_margin: GAIN_MARGIN,
        figures: Vec::new(),
        wall_seconds: 0.0,
        system: e.system_text(),
    };
    result.wall_seconds = start.elapsed().as_secs_f64();
    Ok(result)
}

/// Step 1 for a controller without a blurring degree (a `.fis` controller, docs/fis.md 9.5):
/// the same rule at the sets of its file, one Ku instead of one per alpha.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OwnSetsResult {
    /// Settings (`alpha_step` unused).
    pub config: SweepConfig,
    /// Ku_crit, Ku and the runs at Ku and 2 Ku.
    pub point: KuChoice,
    /// Wall time (s).
    pub wall_seconds: f64,
    /// The system (TOML, with every `--set` and `--algorithm`).
    pub system: String,
}

/// Runs step 1 at the sets of a controller without a blurring degree; an error for one that
/// has it (sweep it with [`run`]) or when the run at the chosen Ku is not stable.
pub fn run_own_sets(e: &Evaluator, cfg: &SweepConfig, ctx: &Context) -> Result<OwnSetsResult> {
    let start = std::time::Instant::now();
    check(cfg)?;
    let h = ControllerHandles::new(e)?;
    if h.alpha.is_some() {
        return Err(Error::config(
            "sweep",
            "the controller has a blurring degree: step 1 sweeps it (`master sweep`)",
        ));
    }
    ctx.progress.start(1, "step 1: Ku_crit at the file's sets");
    let point = choose_ku(e, &h, None, cfg, &ctx.cancel);
    ctx.progress.finish();
    let point = point?;
    if !(point.rmse_sum.is_finite() && (cfg.ku_rule == KuRule::Search || point.stable)) {
        return Err(Error::config(
            "sweep",
            format!(
                "the controller's run at its Ku {} is not stable and complete",
                point.ku
            ),
        ));
    }
    Ok(OwnSetsResult {
        config: cfg.clone(),
        point,
        wall_seconds: start.elapsed().as_secs_f64(),
        system: e.system_text(),
    })
}
