//! Particle swarm optimisation with inertia weight (Kennedy & Eberhart 1995; Shi & Eberhart
//! 1998), global-best topology, synchronous updates, for a bounded scalar objective. The
//! defaults `w = 0.7298`, `c1 = c2 = 1.49618` are the constriction-equivalent values of Clerc &
//! Kennedy 2002 (also argmin's).
//!
//! Per iteration: every particle's velocity
//! `v = w v + c1 r1 (p_best - x) + c2 r2 (g_best - x)` (fresh `r1, r2 ~ U[0,1)` per dimension)
//! is clamped to `±v_max_frac (xu - xl)`, the position `x + v` is clamped into the box (and the
//! velocity component zeroed where it hit a wall), then the whole swarm is evaluated as one
//! batch (parallel, in order) and the personal and global bests are updated. All random draws
//! come from one seeded ChaCha8 generator on the calling thread, so results do not depend on
//! the thread count. A non-finite objective counts as `+inf`.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering as AtomicOrdering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{OptimError, Result};
use crate::problem::{Side, on_bound, validate_bounds};
use crate::rng::{seeded, uniform, unit};

/// A bounded scalar objective (minimised). `Sync` for parallel batches.
pub trait ScalarProblem: Sync {
    /// Bounds `(xl, xu)`; their length is the dimension.
    fn bounds(&self) -> (Vec<f64>, Vec<f64>);
    /// The objective at `x`.
    fn evaluate(&self, x: &[f64]) -> f64;
}

/// PSO parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PsoConfig {
    /// Number of particles (default 40).
    pub swarm_size: usize,
    /// Iterations after the initial evaluation (default 200).
    pub max_iter: usize,
    /// Inertia weight `w` (default 0.7298).
    pub w: f64,
    /// Cognitive coefficient `c1` (default 1.49618).
    pub c1: f64,
    /// Social coefficient `c2` (default 1.49618).
    pub c2: f64,
    /// Velocity clamp as a fraction of each variable's range (default 0.2).
    pub v_max_frac: f64,
    /// Seed (default 1).
    pub seed: u64,
    /// Evaluate each swarm on the current rayon pool (default true). Does not change results.
    pub parallel: bool,
    /// Relative tolerance of [`PsoResult::on_bound`] (default 1e-6 of the range).
    pub bound_tol: f64,
}

impl Default for PsoConfig {
    fn default() -> Self {
        Self {
            swarm_size: 40,
            max_iter: 200,
            w: 0.7298,
            c1: 1.49618,
            c2: 1.49618,
            v_max_frac: 0.2,
            seed: 1,
            parallel: true,
            bound_tol: 1e-6,
        }
    }
}

/// Outcome of a PSO run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PsoResult {
    /// Best position found.
    pub x: Vec<f64>,
    /// Its objective value.
    pub f: f64,
    /// Objective evaluations.
    pub evaluations: usize,
    /// Completed iterations (after the initial one).
    pub iterations: usize,
    /// Best value after the initial evaluation and after each iteration.
    pub history: Vec<f64>,
    /// Per variable: the bound the best `x` sits on, if any (within `bound_tol`). An optimum on
    /// a bound usually means the search box should be widened; report it.
    pub on_bound: Vec<Option<Side>>,
    /// True if the cancellation flag stopped the run early.
    pub cancelled: bool,
}

impl PsoResult {
    /// True if any variable of the best point sits on a bound.
    pub fn any_on_bound(&self) -> bool {
        self.on_bound.iter().any(Option::is_some)
    }
}

/// Minimises `problem` by PSO. `cancel` is checked between iterations.
pub fn minimize<P: ScalarProblem + ?Sized>(
    problem: &P,
    config: &PsoConfig,
    cancel: Option<&Arc<AtomicBool>>,
) -> Result<PsoResult> {
    let (xl, xu) = problem.bounds();
    let n = xl.len();
    validate_bounds(n, &xl, &xu)?;
    let c = config;
    if c.swarm_size == 0 {
        return Err(OptimError::Config("swarm_size must be positive".into()));
    }
    for (name, v) in [("w", c.w), ("c1", c.c1), ("c2", c.c2)] {
        if !v.is_finite() {
            return Err(OptimError::Config(format!("{name} must be finite")));
        }
    }
    if !(c.v_max_frac > 0.0) || !c.v_max_frac.is_finite() {
        return Err(OptimError::Config("v_max_frac must be positive".into()));
    }
    let vmax: Vec<f64> = xl
        .iter()
        .zip(&xu)
        .map(|(l, u)| c.v_max_frac * (u - l))
        .collect();
    let mut rng = seeded(c.seed);
    let mut x: Vec<Vec<f64>> = (0..c.swarm_size)
        .map(|_| (0..n).map(|d| uniform(&mut rng, xl[d], xu[d])).collect())
        .collect();
    let mut v: Vec<Vec<f64>> = (0..c.swarm_size)
        .map(|_| {
            (0..n)
                .map(|d| uniform(&mut rng, -vmax[d], vmax[d]))
                .collect()
        })
        .collect();
    let eval = |xs: &[Vec<f64>]| -> Vec<f64> {
        let clean = |f: f64| if f.is_nan() { f64::INFINITY } else { f };
        if c.parallel {
            xs.par_iter().map(|x| clean(problem.evaluate(x))).collect()
        } else {
            xs.iter().map(|x| clean(problem.evaluate(x))).collect()
        }
    };
    let fx = eval(&x);
    let mut evaluations = fx.len();
    let mut pbest = x.clone();
    let mut pbest_f = fx;
    let mut g = argmin(&pbest_f);
    let mut gbest = pbest[g].clone();
    let mut gbest_f = pbest_f[g];
    let mut history = vec![gbest_f];
    let mut iterations = 0;
    let mut cancelled = false;
    for _ in 0..c.max_iter {
        if cancel.is_some_and(|f| f.load(AtomicOrdering::SeqCst)) {
            cancelled = true;
            break;
        }
        for p in 0..c.swarm_size {
            for d in 0..n {
                let (r1, r2) = (unit(&mut rng), unit(&mut rng));
                let mut vd = c.w * v[p][d]
                    + c.c1 * r1 * (pbest[p][d] - x[p][d])
                    + c.c2 * r2 * (gbest[d] - x[p][d]);
                vd = vd.clamp(-vmax[d], vmax[d]);
                let mut xd = x[p][d] + vd;
                if xd < xl[d] {
                    xd = xl[d];
                    vd = 0.0;
                } else if xd > xu[d] {
                    xd = xu[d];
                    vd = 0.0;
                }
                x[p][d] = xd;
                v[p][d] = vd;
            }
        }
        let fx = eval(&x);
        evaluations += fx.len();
        for p in 0..c.swarm_size {
            if fx[p] < pbest_f[p] {
                pbest_f[p] = fx[p];
                pbest[p].clone_from(&x[p]);
            }
        }
        g = argmin(&pbest_f);
        if pbest_f[g] < gbest_f {
            gbest_f = pbest_f[g];
            gbest.clone_from(&pbest[g]);
        }
        history.push(gbest_f);
        iterations += 1;
    }
    let on_bound = on_bound(&gbest, &xl, &xu, c.bound_tol);
    Ok(PsoResult {
        x: gbest,
        f: gbest_f,
        evaluations,
        iterations,
        history,
        on_bound,
        cancelled,
    })
}

/// Index of the smallest value (the first one on ties).
fn argmin(v: &[f64]) -> usize {
    let mut best = 0;
    for (i, &f) in v.iter().enumerate() {
        if f < v[best] {
            best = i;
        }
    }
    best
}
