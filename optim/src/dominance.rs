//! Constraint domination (Deb et al. 2002, Sec. IV-A), the only place where constraints and
//! objectives meet. A point `i` constraint-dominates `j` when
//! 1. `i` is feasible and `j` is not, or
//! 2. both are infeasible and `i` has the smaller violation `cv`, or
//! 3. both are feasible and `i` Pareto-dominates `j`.
//!
//! [`constrained_fronts`] sorts by this relation, [`tournament`] applies the same rules in the
//! binary tournament, and the tests check both against [`constrained_dominates`].

use std::cmp::Ordering;

use serde::{Deserialize, Serialize};

use crate::problem::Individual;
use crate::sorting;

/// Does `(fa, cva)` constraint-dominate `(fb, cvb)`? (`cv == 0` is feasible.)
pub fn constrained_dominates(fa: &[f64], cva: f64, fb: &[f64], cvb: f64) -> bool {
    match (cva <= 0.0, cvb <= 0.0) {
        (true, false) => true,
        (false, true) => false,
        (false, false) => cva < cvb,
        (true, true) => sorting::dominates(fa, fb),
    }
}

/// Fronts of `pop` under constraint domination (indices into `pop`), best first: the Pareto
/// fronts of the feasible points, then the infeasible points grouped by equal `cv` in
/// increasing order. Stops once the fronts hold at least `n_stop` points.
pub fn constrained_fronts(pop: &[Individual], n_stop: usize) -> Vec<Vec<usize>> {
    let feasible: Vec<usize> = (0..pop.len()).filter(|&i| pop[i].cv <= 0.0).collect();
    let mut infeasible: Vec<usize> = (0..pop.len()).filter(|&i| pop[i].cv > 0.0).collect();
    let f: Vec<&[f64]> = feasible.iter().map(|&i| pop[i].f.as_slice()).collect();
    let mut fronts: Vec<Vec<usize>> = sorting::pareto_fronts(&f, n_stop)
        .into_iter()
        .map(|fr| fr.into_iter().map(|k| feasible[k]).collect())
        .collect();
    let mut count: usize = fronts.iter().map(Vec::len).sum();
    if count >= n_stop || infeasible.is_empty() {
        return fronts;
    }
    infeasible.sort_by(|&a, &b| {
        pop[a]
            .cv
            .partial_cmp(&pop[b].cv)
            .unwrap_or(Ordering::Equal)
            .then(a.cmp(&b))
    });
    for group in infeasible.chunk_by(|&a, &b| pop[a].cv == pop[b].cv) {
        fronts.push(group.to_vec());
        count += group.len();
        if count >= n_stop {
            break;
        }
    }
    fronts
}

/// What the tournament compares once feasibility and violation have not decided.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum TournamentMode {
    /// Deb's crowded comparison: lower rank, then larger crowding distance (Deb et al. 2002).
    #[default]
    RankAndCrowding,
    /// pymoo's `comp_by_dom_and_crowding`: Pareto dominance, then larger crowding distance.
    DominanceAndCrowding,
}

/// The winner of a binary tournament between `a` and `b` by Deb's rules: a feasible point beats
/// an infeasible one, the lower violation wins between infeasible ones, then rank (or Pareto
/// dominance, by `mode`), then the larger crowding distance. `Equal` is a tie (the caller draws).
pub fn tournament(a: &Individual, b: &Individual, mode: TournamentMode) -> Ordering {
    // Less = a wins
    if (a.cv > 0.0 || b.cv > 0.0) && a.cv != b.cv {
        return if a.cv < b.cv {
            Ordering::Less
        } else {
            Ordering::Greater
        };
    }
    let by_front = match mode {
        TournamentMode::RankAndCrowding => a.rank.cmp(&b.rank),
        TournamentMode::DominanceAndCrowding if a.cv > 0.0 => Ordering::Equal,
        TournamentMode::DominanceAndCrowding => {
            if sorting::dominates(&a.f, &b.f) {
                Ordering::Less
            } else if sorting::dominates(&b.f, &a.f) {
                Ordering::Greater
            } else {
                Ordering::Equal
            }
        }
    };
    by_front.then_with(|| {
        b.crowding
            .partial_cmp(&a.crowding)
            .unwrap_or(Ordering::Equal)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ind(f: &[f64], cv: f64, rank: usize, crowding: f64) -> Individual {
        Individual {
            x: vec![],
            f: f.to_vec(),
            g: vec![],
            cv,
            rank,
            crowding,
        }
    }

    #[test]
    fn deb_rules() {
        let feas = ind(&[5.0, 5.0], 0.0, 3, 0.0);
        let inf1 = ind(&[0.0, 0.0], 1.0, 0, f64::INFINITY);
        let inf2 = ind(&[0.0, 0.0], 2.0, 0, f64::INFINITY);
        let m = TournamentMode::RankAndCrowding;
        assert_eq!(tournament(&feas, &inf1, m), Ordering::Less);
        assert_eq!(tournament(&inf2, &inf1, m), Ordering::Greater);
        let a = ind(&[1.0, 1.0], 0.0, 0, 0.1);
        let b = ind(&[1.0, 1.0], 0.0, 1, 9.0);
        assert_eq!(tournament(&a, &b, m), Ordering::Less);
        let c = ind(&[1.0, 1.0], 0.0, 0, 0.5);
        assert_eq!(tournament(&a, &c, m), Ordering::Greater);
        assert_eq!(tournament(&a, &a, m), Ordering::Equal);
        assert!(constrained_dominates(&[9.0], 0.0, &[0.0], 0.1));
        assert!(constrained_dominates(&[9.0], 0.1, &[0.0], 0.2));
        assert!(!constrained_dominates(&[0.0], 0.2, &[0.0], 0.2));
    }
}
