//! The problem interface (pymoo's `Problem(n_var, n_obj, n_ieq_constr, xl, xu)`), evaluated
//! points, and batch evaluation.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{OptimError, Result};

/// Constraint violation given to a point whose objectives or constraints are not finite, or
/// that [`Evaluation::failed`] marks as failed (a diverged simulation, an FMU error).
pub const FAILED_VIOLATION: f64 = 1e12;

/// Objective value that replaces a non-finite one (finite, so crowding arithmetic stays finite).
pub const FAILED_OBJECTIVE: f64 = 1e300;

/// What a problem returns for one point: objectives `f` (minimised) and inequality constraints
/// `g` (`g <= 0` is feasible).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Objective values, length `n_obj`.
    pub f: Vec<f64>,
    /// Constraint values, length `n_constr`; `g[j] <= 0` means satisfied.
    pub g: Vec<f64>,
}

impl Evaluation {
    /// An unconstrained evaluation.
    pub fn new(f: Vec<f64>) -> Self {
        Self { f, g: Vec::new() }
    }

    /// A constrained evaluation.
    pub fn constrained(f: Vec<f64>, g: Vec<f64>) -> Self {
        Self { f, g }
    }

    /// A failed evaluation (NaN everywhere): it becomes an infeasible point with violation
    /// [`FAILED_VIOLATION`], never NaN in the population.
    pub fn failed(n_obj: usize, n_constr: usize) -> Self {
        Self {
            f: vec![f64::NAN; n_obj],
            g: vec![f64::NAN; n_constr],
        }
    }
}

/// A multi-objective problem. `Sync` so a batch is evaluated in parallel; `evaluate` must be a
/// pure function of `x` (results then do not depend on the thread count).
pub trait Problem: Sync {
    /// Number of decision variables.
    fn n_var(&self) -> usize;
    /// Lower and upper bounds `(xl, xu)`, each of length `n_var`.
    fn bounds(&self) -> (Vec<f64>, Vec<f64>);
    /// Number of objectives.
    fn n_obj(&self) -> usize;
    /// Number of inequality constraints (default 0).
    fn n_constr(&self) -> usize {
        0
    }
    /// Evaluate one point `x` (within the bounds).
    fn evaluate(&self, x: &[f64]) -> Evaluation;
}

impl<P: Problem + ?Sized> Problem for &P {
    fn n_var(&self) -> usize {
        (**self).n_var()
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (**self).bounds()
    }
    fn n_obj(&self) -> usize {
        (**self).n_obj()
    }
    fn n_constr(&self) -> usize {
        (**self).n_constr()
    }
    fn evaluate(&self, x: &[f64]) -> Evaluation {
        (**self).evaluate(x)
    }
}

impl<P: Problem + ?Sized> Problem for Box<P> {
    fn n_var(&self) -> usize {
        (**self).n_var()
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (**self).bounds()
    }
    fn n_obj(&self) -> usize {
        (**self).n_obj()
    }
    fn n_constr(&self) -> usize {
        (**self).n_constr()
    }
    fn evaluate(&self, x: &[f64]) -> Evaluation {
        (**self).evaluate(x)
    }
}

/// Checks the bounds of a problem with `n_var` variables: right lengths, finite, `xl <= xu`.
pub fn validate_bounds(n_var: usize, xl: &[f64], xu: &[f64]) -> Result<()> {
    if n_var == 0 {
        return Err(OptimError::Bounds("n_var must be positive".into()));
    }
    if xl.len() != n_var || xu.len() != n_var {
        return Err(OptimError::Bounds(format!(
            "expected {n_var} lower and upper bounds, got {} and {}",
            xl.len(),
            xu.len()
        )));
    }
    for (i, (&l, &u)) in xl.iter().zip(xu).enumerate() {
        if !l.is_finite() || !u.is_finite() || l > u {
            return Err(OptimError::Bounds(format!(
                "variable {i}: need finite xl <= xu, got [{l}, {u}]"
            )));
        }
    }
    Ok(())
}

/// One evaluated point of a population.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Individual {
    /// Decision variables.
    pub x: Vec<f64>,
    /// Objectives (finite).
    pub f: Vec<f64>,
    /// Constraints (finite).
    pub g: Vec<f64>,
    /// Constraint violation: `sum(max(0, g))`, plus [`FAILED_VIOLATION`] for a failed point.
    pub cv: f64,
    /// Non-domination rank (0 = first front) from the last survival.
    pub rank: usize,
    /// Crowding distance in its front from the last survival (`inf` at a front's boundary).
    #[serde(with = "crate::checkpoint::f64_or_inf")]
    pub crowding: f64,
}

impl Individual {
    /// Feasible means `cv == 0`.
    pub fn is_feasible(&self) -> bool {
        self.cv <= 0.0
    }
}

/// Turns a raw evaluation into an [`Individual`]: checks lengths, replaces non-finite objectives
/// by [`FAILED_OBJECTIVE`] and non-finite constraints by [`FAILED_VIOLATION`], and adds
/// [`FAILED_VIOLATION`] to the violation when anything was non-finite or of the wrong length.
pub fn sanitize(x: Vec<f64>, e: Evaluation, n_obj: usize, n_constr: usize) -> Individual {
    let mut failed = e.f.len() != n_obj || e.g.len() != n_constr;
    let mut f = e.f;
    f.resize(n_obj, f64::NAN);
    let mut g = e.g;
    g.resize(n_constr, f64::NAN);
    for v in &mut f {
        if !v.is_finite() {
            *v = FAILED_OBJECTIVE;
            failed = true;
        }
    }
    for v in &mut g {
        if !v.is_finite() {
            *v = FAILED_VIOLATION;
            failed = true;
        }
    }
    let mut cv: f64 = g.iter().map(|&v| v.max(0.0)).sum();
    if failed {
        cv += FAILED_VIOLATION;
    }
    if !cv.is_finite() {
        cv = f64::MAX;
    }
    Individual {
        x,
        f,
        g,
        cv,
        rank: usize::MAX,
        crowding: 0.0,
    }
}

/// Evaluates a batch in order: in parallel on the current rayon pool when `parallel`, else
/// sequentially. The output order is the input order, so the result never depends on the
/// number of threads.
pub fn evaluate_batch<P: Problem + ?Sized>(
    problem: &P,
    xs: Vec<Vec<f64>>,
    parallel: bool,
) -> Vec<Individual> {
    let (n_obj, n_constr) = (problem.n_obj(), problem.n_constr());
    let evals: Vec<Evaluation> = if parallel {
        xs.par_iter().map(|x| problem.evaluate(x)).collect()
    } else {
        xs.iter().map(|x| problem.evaluate(x)).collect()
    };
    xs.into_iter()
        .zip(evals)
        .map(|(x, e)| sanitize(x, e, n_obj, n_constr))
        .collect()
}

/// Which bound a variable sits on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Side {
    /// At (or within tolerance of) the lower bound.
    Lower,
    /// At (or within tolerance of) the upper bound.
    Upper,
}

/// For each variable, whether `x` sits on a bound: within `rel_tol * (xu - xl)` of it
/// (exactly equal when the range or `rel_tol` is zero). Callers report such optima.
pub fn on_bound(x: &[f64], xl: &[f64], xu: &[f64], rel_tol: f64) -> Vec<Option<Side>> {
    x.iter()
        .zip(xl.iter().zip(xu))
        .map(|(&v, (&l, &u))| {
            let tol = rel_tol * (u - l);
            if v - l <= tol {
                Some(Side::Lower)
            } else if u - v <= tol {
                Some(Side::Upper)
            } else {
                None
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sanitize_turns_nan_into_infeasible() {
        let i = sanitize(vec![0.0], Evaluation::failed(2, 1), 2, 1);
        assert!(i.f.iter().all(|v| v.is_finite()));
        assert!(i.g.iter().all(|v| v.is_finite()));
        assert!(i.cv >= FAILED_VIOLATION);
        let i = sanitize(vec![0.0], Evaluation::new(vec![f64::INFINITY, 1.0]), 2, 0);
        assert_eq!(i.f, vec![FAILED_OBJECTIVE, 1.0]);
        assert_eq!(i.cv, FAILED_VIOLATION);
        let i = sanitize(
            vec![0.0],
            Evaluation::constrained(vec![1.0], vec![-1.0, 2.0]),
            1,
            2,
        );
        assert_eq!(i.cv, 2.0);
        // wrong length is a failure too
        let i = sanitize(vec![0.0], Evaluation::new(vec![1.0]), 2, 0);
        assert!(i.cv >= FAILED_VIOLATION);
    }

    #[test]
    fn bounds_checked() {
        assert!(validate_bounds(2, &[0.0, 0.0], &[1.0, 1.0]).is_ok());
        assert!(validate_bounds(2, &[0.0], &[1.0, 1.0]).is_err());
        assert!(validate_bounds(1, &[2.0], &[1.0]).is_err());
        assert!(validate_bounds(1, &[f64::NAN], &[1.0]).is_err());
        assert!(validate_bounds(0, &[], &[]).is_err());
    }

    #[test]
    fn on_bound_flags() {
        let s = on_bound(&[0.0, 0.5, 1.0, 1e-9], &[0.0; 4], &[1.0; 4], 1e-6);
        assert_eq!(
            s,
            vec![
                Some(Side::Lower),
                None,
                Some(Side::Upper),
                Some(Side::Lower)
            ]
        );
    }
}
