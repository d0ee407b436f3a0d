//! Hypervolume (Zitzler & Thiele 1998, the "S metric"): the Lebesgue measure of the region
//! dominated by a point set and bounded by a reference point, all objectives minimised.
//!
//! [`hypervolume_2d`] is the exact `O(N log N)` staircase sweep. [`hypervolume`] handles any
//! dimension: the 2-D sweep for two objectives, otherwise exact slicing along the last
//! objective (HSO, While et al. 2006, IEEE TEVC 10(1)), fine for the small fronts of three or
//! four objectives. Points that do not strictly dominate the reference point add nothing.

use std::cmp::Ordering;

#[inline]
fn cmp(a: f64, b: f64) -> Ordering {
    a.partial_cmp(&b).unwrap_or(Ordering::Equal)
}

/// Exact 2-D hypervolume of `points` against `reference`.
pub fn hypervolume_2d(points: &[[f64; 2]], reference: [f64; 2]) -> f64 {
    let mut p: Vec<[f64; 2]> = points
        .iter()
        .copied()
        .filter(|q| q[0] < reference[0] && q[1] < reference[1])
        .collect();
    p.sort_by(|a, b| cmp(a[0], b[0]).then(cmp(a[1], b[1])));
    let mut hv = 0.0;
    let mut roof = reference[1];
    for q in p {
        if q[1] < roof {
            hv += (reference[0] - q[0]) * (roof - q[1]);
            roof = q[1];
        }
    }
    hv
}

/// Exact hypervolume of `points` (each of the reference's length) against `reference`.
/// Panics if a point's length differs from the reference's.
pub fn hypervolume<'a>(points: impl IntoIterator<Item = &'a [f64]>, reference: &[f64]) -> f64 {
    let d = reference.len();
    let pts: Vec<Vec<f64>> = points
        .into_iter()
        .inspect(|p| assert_eq!(p.len(), d, "point and reference differ in length"))
        .filter(|p| p.iter().zip(reference).all(|(a, r)| a < r))
        .map(<[f64]>::to_vec)
        .collect();
    if pts.is_empty() || d == 0 {
        return 0.0;
    }
    slice(pts, reference)
}

fn slice(mut pts: Vec<Vec<f64>>, reference: &[f64]) -> f64 {
    let d = reference.len();
    match d {
        1 => reference[0] - pts.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min),
        2 => {
            let p: Vec<[f64; 2]> = pts.iter().map(|p| [p[0], p[1]]).collect();
            hypervolume_2d(&p, [reference[0], reference[1]])
        }
        _ => {
            pts.sort_by(|a, b| cmp(a[d - 1], b[d - 1]));
            let mut hv = 0.0;
            for i in 0..pts.len() {
                let top = if i + 1 < pts.len() {
                    pts[i + 1][d - 1]
                } else {
                    reference[d - 1]
                };
                let depth = top - pts[i][d - 1];
                if depth > 0.0 {
                    let sub: Vec<Vec<f64>> =
                        pts[..=i].iter().map(|p| p[..d - 1].to_vec()).collect();
                    hv += depth * slice(sub, &reference[..d - 1]);
                }
            }
            hv
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_2d() {
        assert_eq!(hypervolume_2d(&[], [1.0, 1.0]), 0.0);
        assert_eq!(hypervolume_2d(&[[0.0, 0.0]], [1.0, 1.0]), 1.0);
        // two staircase steps: 1*0.5 + 0.5*0.5
        assert_eq!(hypervolume_2d(&[[0.0, 0.5], [0.5, 0.0]], [1.0, 1.0]), 0.75);
        // a dominated point, a duplicate and a point outside the box change nothing
        let p = [
            [0.0, 0.5],
            [0.5, 0.0],
            [0.6, 0.6],
            [0.5, 0.0],
            [2.0, -1.0],
            [1.0, 0.2],
        ];
        assert_eq!(hypervolume_2d(&p, [1.0, 1.0]), 0.75);
        // (1,3), (2,2), (3,1) against (4,4): 3*1 + 2*1 + 1*1 = 6
        assert_eq!(
            hypervolume_2d(&[[3.0, 1.0], [1.0, 3.0], [2.0, 2.0]], [4.0, 4.0]),
            6.0
        );
    }

    #[test]
    fn hand_computed_nd() {
        let r = [1.0, 1.0, 1.0];
        assert_eq!(hypervolume([[0.0, 0.0, 0.0].as_slice()], &r), 1.0);
        // two boxes: 0.5*1*1 + 1*0.5*1 - 0.5*0.5*1 = 0.75
        let p = [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0]];
        assert!((hypervolume(p.iter().map(|q| q.as_slice()), &r) - 0.75).abs() < 1e-15);
        // three boxes at 0.5 in one coordinate each: 1 - 0.5^3 = 0.875
        let p = [[0.5, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 0.5]];
        assert!((hypervolume(p.iter().map(|q| q.as_slice()), &r) - 0.875).abs() < 1e-15);
        // 2-D through the general entry point, and 1-D
        let p = [[0.0, 0.5], [0.5, 0.0]];
        assert_eq!(
            hypervolume(p.iter().map(|q| q.as_slice()), &[1.0, 1.0]),
            0.75
        );
        assert_eq!(hypervolume([[0.25].as_slice(), &[0.5]], &[1.0]), 0.75);
        // 4-D unit box minus nothing
        assert_eq!(hypervolume([[0.0; 4].as_slice()], &[2.0; 4]), 16.0);
    }
}
