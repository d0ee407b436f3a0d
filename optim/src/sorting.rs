//! Pareto non-dominated sorting of objective vectors (no constraints here: constraint
//! domination lives in [`crate::dominance`], which calls these on the feasible points).
//!
//! * [`fast_non_dominated_sort`]: Deb et al. (2002), Sec. III-A, `O(M N^2)`, any `M`.
//! * [`sort_2d`]: two objectives in `O(N log N)`: lexicographic sort, then each point joins the
//!   first front whose last member does not dominate it, found by binary search (the 2-D case
//!   of ENS-BS, Zhang et al. 2015, "An efficient approach to nondominated sorting for
//!   evolutionary multiobjective optimization", IEEE TEVC 19(2)). Same fronts as Deb's.
//!
//! All values must be finite (the population is sanitised, [`crate::problem::sanitize`]).

use std::cmp::Ordering;

/// Does `a` Pareto-dominate `b` (no worse in every objective, better in at least one)?
#[inline]
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    let mut better = false;
    for (x, y) in a.iter().zip(b) {
        if x > y {
            return false;
        }
        if x < y {
            better = true;
        }
    }
    better
}

#[inline]
fn cmp(a: f64, b: f64) -> Ordering {
    a.partial_cmp(&b).unwrap_or(Ordering::Equal)
}

/// Fronts of `f` (indices into `f`), best first, by the fastest exact method for the number of
/// objectives. Stops once the fronts found hold at least `n_stop` points (`usize::MAX`: all).
pub fn pareto_fronts(f: &[&[f64]], n_stop: usize) -> Vec<Vec<usize>> {
    if f.is_empty() {
        return Vec::new();
    }
    if f.iter().all(|v| v.len() == 2) {
        sort_2d(f)
    } else {
        fast_non_dominated_sort(f, n_stop)
    }
}

/// Deb's fast non-dominated sort. Stops once the fronts hold at least `n_stop` points.
/// Indices within a front are in increasing order.
pub fn fast_non_dominated_sort(f: &[&[f64]], n_stop: usize) -> Vec<Vec<usize>> {
    let n = f.len();
    let mut dominated_by_me: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut n_dominating = vec![0usize; n];
    for i in 0..n {
        for j in (i + 1)..n {
            if dominates(f[i], f[j]) {
                dominated_by_me[i].push(j);
                n_dominating[j] += 1;
            } else if dominates(f[j], f[i]) {
                dominated_by_me[j].push(i);
                n_dominating[i] += 1;
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&i| n_dominating[i] == 0).collect();
    let mut count = 0;
    while !current.is_empty() {
        count += current.len();
        let mut next = Vec::new();
        for &i in &current {
            for &j in &dominated_by_me[i] {
                n_dominating[j] -= 1;
                if n_dominating[j] == 0 {
                    next.push(j);
                }
            }
        }
        next.sort_unstable();
        fronts.push(current);
        if count >= n_stop {
            break;
        }
        current = next;
    }
    fronts
}

/// Two-objective non-dominated sort in `O(N log N)`; all fronts. Indices within a front are in
/// increasing `(f1, f2, index)` order. Panics if a vector does not have two objectives.
pub fn sort_2d(f: &[&[f64]]) -> Vec<Vec<usize>> {
    let mut order: Vec<usize> = (0..f.len()).collect();
    order.sort_by(|&a, &b| {
        cmp(f[a][0], f[b][0])
            .then(cmp(f[a][1], f[b][1]))
            .then(a.cmp(&b))
    });
    let mut fronts: Vec<Vec<usize>> = Vec::new();
    // last member of each front: the one with the smallest f2 (fronts run down in f2)
    let mut last: Vec<(f64, f64)> = Vec::new();
    for &p in &order {
        let (p1, p2) = (f[p][0], f[p][1]);
        // q came earlier, so q1 <= p1: q dominates p iff (q2, q1) < (p2, p1)
        let k = last.partition_point(|&(q1, q2)| q2 < p2 || (q2 == p2 && q1 < p1));
        if k == fronts.len() {
            fronts.push(vec![p]);
            last.push((p1, p2));
        } else {
            fronts[k].push(p);
            last[k] = (p1, p2);
        }
    }
    fronts
}

/// Crowding distance (Deb et al. 2002, Sec. III-B) of the points `front` (indices into `f`):
/// per objective, the boundary points get `inf` and an interior point the normalised gap
/// between its neighbours. Returned in the order of `front`. Fronts of one or two points are
/// all `inf`; an objective with zero range adds nothing beyond its boundary points.
#[allow(clippy::needless_range_loop)] // m indexes the inner objective vectors
pub fn crowding_distance(front: &[usize], f: &[&[f64]]) -> Vec<f64> {
    let n = front.len();
    let mut d = vec![0.0; n];
    if n <= 2 {
        return vec![f64::INFINITY; n];
    }
    let n_obj = f[front[0]].len();
    let mut order: Vec<usize> = (0..n).collect();
    for m in 0..n_obj {
        // stable: ties keep their position in `front`, so the result is deterministic
        order.sort_by(|&a, &b| cmp(f[front[a]][m], f[front[b]][m]));
        let lo = f[front[order[0]]][m];
        let hi = f[front[order[n - 1]]][m];
        d[order[0]] = f64::INFINITY;
        d[order[n - 1]] = f64::INFINITY;
        let range = hi - lo;
        if !(range > 0.0) || !range.is_finite() {
            continue;
        }
        for w in order.windows(3) {
            let gap = (f[front[w[2]]][m] - f[front[w[0]]][m]) / range;
            d[w[1]] += gap;
        }
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_2d_example() {
        let pts = [
            [1.0, 4.0],
            [2.0, 2.0],
            [3.0, 3.0],
            [4.0, 1.0],
            [2.0, 2.0],
            [5.0, 5.0],
        ];
        let f: Vec<&[f64]> = pts.iter().map(|p| p.as_slice()).collect();
        let mut a = sort_2d(&f);
        let mut b = fast_non_dominated_sort(&f, usize::MAX);
        for fr in a.iter_mut().chain(b.iter_mut()) {
            fr.sort_unstable();
        }
        assert_eq!(a, vec![vec![0, 1, 3, 4], vec![2], vec![5]]);
        assert_eq!(a, b);
    }

    #[test]
    fn crowding_boundaries_infinite() {
        let pts = [[0.0, 1.0], [0.25, 0.5], [0.5, 0.25], [1.0, 0.0]];
        let f: Vec<&[f64]> = pts.iter().map(|p| p.as_slice()).collect();
        let d = crowding_distance(&[0, 1, 2, 3], &f);
        assert!(d[0].is_infinite() && d[3].is_infinite());
        assert!((d[1] - (0.5 + 0.75)).abs() < 1e-12);
        assert!((d[2] - (0.75 + 0.5)).abs() < 1e-12);
    }
}
