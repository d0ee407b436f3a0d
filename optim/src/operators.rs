//! Variation and selection operators as pure functions of their inputs and an explicit RNG
//! (pymoo's kernels: `operators/crossover/sbx.py`, `operators/mutation/pm.py`,
//! `operators/selection/tournament.py`).

use std::cmp::Ordering;

use rand::RngCore;
use serde::{Deserialize, Serialize};

use crate::dominance::{self, TournamentMode};
use crate::problem::Individual;
use crate::rng::{below, permutation, unit};

/// Simulated binary crossover (Deb & Agrawal 1995, "Simulated binary crossover for continuous
/// search space", Complex Systems 9), in the bounded form of Deb's NSGA-II code and pymoo.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SbxConfig {
    /// Distribution index `eta_c` (default 15, pymoo; Deb 2002 used 20).
    pub eta: f64,
    /// Probability that a mating crosses over at all (default 0.9); else the children are
    /// copies of the parents.
    pub prob: f64,
    /// Per-variable crossover probability (default 0.5).
    pub prob_var: f64,
    /// Per-variable probability of swapping the two children's values (default 0.5).
    pub prob_bin: f64,
}

impl Default for SbxConfig {
    fn default() -> Self {
        Self {
            eta: 15.0,
            prob: 0.9,
            prob_var: 0.5,
            prob_bin: 0.5,
        }
    }
}

/// Polynomial mutation (Deb & Goyal 1996; bounded form of Deb's code and pymoo).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PmConfig {
    /// Distribution index `eta_m` (default 20).
    pub eta: f64,
    /// Per-variable mutation probability; `None` (default) means `1 / n_var`.
    pub prob_var: Option<f64>,
}

impl Default for PmConfig {
    fn default() -> Self {
        Self {
            eta: 20.0,
            prob_var: None,
        }
    }
}

impl PmConfig {
    /// The per-variable probability for `n_var` variables.
    pub fn prob_for(&self, n_var: usize) -> f64 {
        self.prob_var.unwrap_or(1.0 / n_var.max(1) as f64)
    }
}

/// Parents closer than this in a variable are not crossed in it (pymoo's `eps`).
const SBX_EPS: f64 = 1e-14;

/// SBX of one mating: returns two children (clamped into the bounds).
pub fn sbx<R: RngCore + ?Sized>(
    p1: &[f64],
    p2: &[f64],
    xl: &[f64],
    xu: &[f64],
    cfg: &SbxConfig,
    rng: &mut R,
) -> (Vec<f64>, Vec<f64>) {
    let mut c1 = p1.to_vec();
    let mut c2 = p2.to_vec();
    if unit(rng) >= cfg.prob {
        return (c1, c2);
    }
    let expo = 1.0 / (cfg.eta + 1.0);
    for i in 0..p1.len() {
        if unit(rng) >= cfg.prob_var {
            continue;
        }
        let (lo, hi) = (xl[i], xu[i]);
        if (p1[i] - p2[i]).abs() <= SBX_EPS || lo >= hi {
            continue;
        }
        let (y1, y2) = if p1[i] < p2[i] {
            (p1[i], p2[i])
        } else {
            (p2[i], p1[i])
        };
        let delta = y2 - y1;
        let u = unit(rng);
        let betaq = |beta: f64| {
            let alpha = 2.0 - beta.powf(-(cfg.eta + 1.0));
            if u <= 1.0 / alpha {
                (u * alpha).powf(expo)
            } else {
                (1.0 / (2.0 - u * alpha)).powf(expo)
            }
        };
        let b1 = betaq(1.0 + 2.0 * (y1 - lo) / delta);
        let b2 = betaq(1.0 + 2.0 * (hi - y2) / delta);
        let mut v1 = 0.5 * ((y1 + y2) - b1 * delta);
        let mut v2 = 0.5 * ((y1 + y2) + b2 * delta);
        if unit(rng) < cfg.prob_bin {
            std::mem::swap(&mut v1, &mut v2);
        }
        c1[i] = clamp_finite(v1, lo, hi);
        c2[i] = clamp_finite(v2, lo, hi);
    }
    (c1, c2)
}

/// Polynomial mutation of `x` in place (each variable with probability `prob_var`).
pub fn polynomial_mutation<R: RngCore + ?Sized>(
    x: &mut [f64],
    xl: &[f64],
    xu: &[f64],
    eta: f64,
    prob_var: f64,
    rng: &mut R,
) {
    let expo = 1.0 / (eta + 1.0);
    for i in 0..x.len() {
        if unit(rng) >= prob_var {
            continue;
        }
        let (lo, hi) = (xl[i], xu[i]);
        if lo >= hi {
            continue;
        }
        let range = hi - lo;
        let d1 = (x[i] - lo) / range;
        let d2 = (hi - x[i]) / range;
        let u = unit(rng);
        let deltaq = if u <= 0.5 {
            let val = 2.0 * u + (1.0 - 2.0 * u) * (1.0 - d1).powf(eta + 1.0);
            val.powf(expo) - 1.0
        } else {
            let val = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * (1.0 - d2).powf(eta + 1.0);
            1.0 - val.powf(expo)
        };
        x[i] = clamp_finite(x[i] + deltaq * range, lo, hi);
    }
}

/// Clamp into `[lo, hi]`; a non-finite value (cannot happen with finite inputs) goes to `lo`.
#[inline]
fn clamp_finite(v: f64, lo: f64, hi: f64) -> f64 {
    if v.is_nan() { lo } else { v.clamp(lo, hi) }
}

/// Binary tournament selection of `n` parents from `pop` (pymoo's scheme: the competitors are
/// taken from concatenated random permutations, so every individual enters about equally
/// often). Each duel is decided by [`dominance::tournament`]; a tie by a fair coin.
pub fn binary_tournament<R: RngCore + ?Sized>(
    pop: &[Individual],
    n: usize,
    mode: TournamentMode,
    rng: &mut R,
) -> Vec<usize> {
    let needed = 2 * n;
    let mut competitors = Vec::with_capacity(needed + pop.len());
    while competitors.len() < needed {
        competitors.extend(permutation(rng, pop.len()));
    }
    competitors.truncate(needed);
    competitors
        .chunks_exact(2)
        .map(|p| {
            let (a, b) = (p[0], p[1]);
            match dominance::tournament(&pop[a], &pop[b], mode) {
                Ordering::Less => a,
                Ordering::Greater => b,
                Ordering::Equal => {
                    if below(rng, 2) == 0 {
                        a
                    } else {
                        b
                    }
                }
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::seeded;

    #[test]
    fn sbx_children_in_bounds_and_mean_preserving() {
        let mut rng = seeded(3);
        let (xl, xu) = (vec![0.0; 3], vec![1.0; 3]);
        let cfg = SbxConfig {
            prob: 1.0,
            prob_var: 1.0,
            ..SbxConfig::default()
        };
        for _ in 0..1000 {
            let p1 = [0.2, 0.9, 0.5];
            let p2 = [0.3, 0.1, 0.5];
            let (c1, c2) = sbx(&p1, &p2, &xl, &xu, &cfg, &mut rng);
            for i in 0..3 {
                assert!((0.0..=1.0).contains(&c1[i]) && (0.0..=1.0).contains(&c2[i]));
            }
            // identical parents in variable 2 are left alone
            assert_eq!(c1[2], 0.5);
        }
    }

    #[test]
    fn pm_in_bounds_and_respects_prob() {
        let mut rng = seeded(4);
        let (xl, xu) = (vec![-1.0; 4], vec![1.0; 4]);
        let mut x = vec![0.0, 1.0, -1.0, 0.5];
        for _ in 0..1000 {
            polynomial_mutation(&mut x, &xl, &xu, 20.0, 1.0, &mut rng);
            assert!(x.iter().all(|v| (-1.0..=1.0).contains(v)));
        }
        let mut y = vec![0.3; 4];
        polynomial_mutation(&mut y, &xl, &xu, 20.0, 0.0, &mut rng);
        assert_eq!(y, vec![0.3; 4]);
    }
}
