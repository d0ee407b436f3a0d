//! Elitist survival by rank and crowding (Deb et al. 2002, Sec. III-C, Fig. 2).

use std::cmp::Ordering;

use crate::dominance;
use crate::problem::Individual;
use crate::sorting::crowding_distance;

/// Assigns rank and crowding distance to `pool` (parents and offspring) and keeps the best
/// `n_survive`: whole fronts while they fit, then the most crowding-distant points of the
/// front that does not fit (crowding computed on that whole front, as in the paper). Ties in
/// crowding keep their order in the pool, so survival is deterministic. The survivors come
/// out front by front.
pub fn rank_and_crowding(pool: Vec<Individual>, n_survive: usize) -> Vec<Individual> {
    let fronts = dominance::constrained_fronts(&pool, n_survive);
    let mut chosen: Vec<(usize, usize, f64)> = Vec::with_capacity(n_survive);
    {
        let f: Vec<&[f64]> = pool.iter().map(|i| i.f.as_slice()).collect();
        for (rank, front) in fronts.iter().enumerate() {
            let room = n_survive - chosen.len();
            if room == 0 {
                break;
            }
            let d = crowding_distance(front, &f);
            let mut order: Vec<usize> = (0..front.len()).collect();
            if front.len() > room {
                order.sort_by(|&a, &b| d[b].partial_cmp(&d[a]).unwrap_or(Ordering::Equal));
                order.truncate(room);
            }
            chosen.extend(order.into_iter().map(|k| (front[k], rank, d[k])));
        }
    }
    let mut slots: Vec<Option<Individual>> = pool.into_iter().map(Some).collect();
    chosen
        .into_iter()
        .filter_map(|(i, rank, crowding)| {
            slots[i].take().map(|mut ind| {
                ind.rank = rank;
                ind.crowding = crowding;
                ind
            })
        })
        .collect()
}
