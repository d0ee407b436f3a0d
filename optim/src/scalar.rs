//! Bounded 1-D minimisation by Brent's method (Brent 1973, "Algorithms for Minimization without
//! Derivatives", ch. 5; the `fmin` of Forsythe, Malcolm & Moler 1977, which SciPy's
//! `fminbound` also follows): golden-section steps safeguarding parabolic interpolation, never
//! evaluating at the interval's ends. Afterwards both ends are evaluated too (unless
//! `check_bounds` is off), so a minimum sitting on a bound is found and flagged.
//!
//! [`minimize_log`] searches `x in [lo, hi]` on a log scale (in `ln x`), as the Ku search does
//! (docs/model.md 3.3, step 1: Ku in [1, 1000]).

use serde::{Deserialize, Serialize};

use crate::error::{OptimError, Result};
use crate::problem::Side;

/// Brent parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BrentConfig {
    /// Absolute tolerance in the search variable (default 1e-5, SciPy's `xatol`; in `ln x` for
    /// [`minimize_log`], i.e. a relative 1e-5 in `x`).
    pub xtol_abs: f64,
    /// Relative tolerance (default `sqrt(f64::EPSILON)`).
    pub xtol_rel: f64,
    /// Maximum evaluations of the interior search (default 500).
    pub max_evals: usize,
    /// Evaluate both ends after the search and take one if no worse (default true).
    pub check_bounds: bool,
    /// `x*` within this fraction of the interval of an end counts as on that bound even when
    /// the end itself was not better (default 1e-4).
    pub bound_tol: f64,
}

impl Default for BrentConfig {
    fn default() -> Self {
        Self {
            xtol_abs: 1e-5,
            xtol_rel: f64::EPSILON.sqrt(),
            max_evals: 500,
            check_bounds: true,
            bound_tol: 1e-4,
        }
    }
}

/// Outcome of a bounded 1-D minimisation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ScalarResult {
    /// Minimiser (in the caller's variable: `x`, not `ln x`, for [`minimize_log`]).
    pub x: f64,
    /// `f(x)` (non-finite values are treated as `+inf`).
    pub f: f64,
    /// Evaluations of `f`.
    pub evaluations: usize,
    /// The bound the minimiser sits on, if any: report such an optimum.
    pub on_bound: Option<Side>,
    /// False if `max_evals` stopped the search before the tolerance was met.
    pub converged: bool,
}

/// Minimises `f` over `[a, b]`.
pub fn minimize_bounded<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    config: &BrentConfig,
) -> Result<ScalarResult> {
    if !a.is_finite() || !b.is_finite() || a > b {
        return Err(OptimError::Bounds(format!(
            "need finite a <= b, got [{a}, {b}]"
        )));
    }
    if !(config.xtol_abs > 0.0) || !(config.xtol_rel >= 0.0) || config.max_evals == 0 {
        return Err(OptimError::Config(
            "need xtol_abs > 0, xtol_rel >= 0, max_evals > 0".into(),
        ));
    }
    let mut evals = 0usize;
    let mut eval = |x: f64| {
        evals += 1;
        let v = f(x);
        if v.is_nan() { f64::INFINITY } else { v }
    };
    if a == b {
        let fx = eval(a);
        return Ok(ScalarResult {
            x: a,
            f: fx,
            evaluations: 1,
            on_bound: Some(Side::Lower),
            converged: true,
        });
    }
    const GOLD: f64 = 0.381_966_011_250_105_1; // (3 - sqrt 5) / 2
    let (lo0, hi0) = (a, b);
    let (mut a, mut b) = (a, b);
    let mut x = a + GOLD * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = eval(x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    let mut converged = false;
    let mut n_interior = 1;
    loop {
        let xm = 0.5 * (a + b);
        let tol1 = config.xtol_rel * x.abs() + config.xtol_abs / 3.0;
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            converged = true;
            break;
        }
        if n_interior >= config.max_evals {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            // parabola through x, w, v
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let e_old = e;
            if p.abs() < (0.5 * q * e_old).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = GOLD * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = eval(u);
        n_interior += 1;
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv) = (w, fw);
            (w, fw) = (x, fx);
            (x, fx) = (u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv) = (w, fw);
                (w, fw) = (u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    let span = hi0 - lo0;
    let mut on_bound = if x - lo0 <= config.bound_tol * span {
        Some(Side::Lower)
    } else if hi0 - x <= config.bound_tol * span {
        Some(Side::Upper)
    } else {
        None
    };
    if config.check_bounds {
        for (end, side) in [(lo0, Side::Lower), (hi0, Side::Upper)] {
            let fe = eval(end);
            if fe <= fx {
                (x, fx) = (end, fe);
                on_bound = Some(side);
            }
        }
    }
    Ok(ScalarResult {
        x,
        f: fx,
        evaluations: evals,
        on_bound,
        converged,
    })
}

/// Minimises `f(x)` over `[lo, hi]` (`0 < lo <= hi`) by searching `ln x` with
/// [`minimize_bounded`]; the tolerances apply to `ln x`. The result's `x` is `exp(u*)`, exactly
/// `lo` or `hi` when on a bound.
pub fn minimize_log<F: FnMut(f64) -> f64>(
    mut f: F,
    lo: f64,
    hi: f64,
    config: &BrentConfig,
) -> Result<ScalarResult> {
    if !(lo > 0.0) || !hi.is_finite() || lo > hi {
        return Err(OptimError::Bounds(format!(
            "log-scale search needs 0 < lo <= hi, got [{lo}, {hi}]"
        )));
    }
    let (ulo, uhi) = (lo.ln(), hi.ln());
    let to_x = |u: f64| {
        if u <= ulo {
            lo
        } else if u >= uhi {
            hi
        } else {
            u.exp()
        }
    };
    let r = minimize_bounded(|u| f(to_x(u)), ulo, uhi, config)?;
    Ok(ScalarResult { x: to_x(r.x), ..r })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parabola_interior() {
        let r = minimize_bounded(
            |x| (x - 0.3).powi(2) + 1.0,
            -2.0,
            5.0,
            &BrentConfig::default(),
        )
        .unwrap();
        assert!((r.x - 0.3).abs() < 1e-5, "{r:?}");
        assert!((r.f - 1.0).abs() < 1e-9);
        assert!(r.converged);
        assert_eq!(r.on_bound, None);
        assert!(r.evaluations < 30, "{r:?}");
    }
}
