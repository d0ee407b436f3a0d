//! The paper's core evaluates Karnik-Mendel unrolled for its four rules (docs/model.md 1.5):
//! bit for bit the general KM of `reduce` ([`It2Flc::type_reduced_iterative`]), and equal to
//! the closed form `yl = min over L of the switch-point averages` (and `yr` the max) to
//! rounding.

use it2_fuzzy::{FlcConfig, Interval, It2Flc, TNorm, TypeReducer};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const ALPHAS: [f64; 12] = [
    0.0, 0.05, 0.1, 0.25, 0.3, 0.49, 0.5, 0.55, 0.7, 0.95, 0.99, 1.0,
];

const CENTRES: [[f64; 4]; 5] = [
    it2_fuzzy::sets::DEFAULT_CENTRES,
    [0.7, -0.2, 0.9, -1.5],
    [0.0, 0.0, 0.5, 0.5],
    [0.25, 0.25, 0.25, 0.25],
    [1.0, 1.0 / 3.0, -1.0 / 3.0, -1.0],
];

/// Grid points beyond [-1, 1] (clamping), the break points of the blurred ramps and random
/// points.
fn inputs(rng: &mut ChaCha8Rng, alpha: f64) -> Vec<f64> {
    let mut xs: Vec<f64> = (0..=60).map(|i| -1.5 + 0.05 * f64::from(i)).collect();
    for a in [
        alpha,
        -alpha,
        1.0 - alpha,
        alpha - 1.0,
        0.0,
        1.0,
        -1.0,
        -0.0,
    ] {
        xs.push(a);
        xs.push(a + 1e-12);
        xs.push(a - 1e-12);
    }
    for _ in 0..60 {
        xs.push(rng.random_range(-1.0..1.0));
    }
    xs
}

/// The closed form of Eq. 13-14 for sorted centres: the least (largest) weighted average over
/// the switch points L = 1..N, upper firings left of L (right of R for yr).
fn switch_point_closed_form(centroids: &[Interval; 4], f: &[Interval; 4]) -> Interval {
    let mut order: Vec<usize> = (0..4).collect();
    order.sort_by(|&a, &b| centroids[a].lo.total_cmp(&centroids[b].lo));
    let avg = |k: usize, order: &[usize], y: &dyn Fn(usize) -> f64, up_first: bool| {
        let (mut n, mut d) = (0.0, 0.0);
        for (i, &r) in order.iter().enumerate() {
            let upper = (i < k) == up_first;
            let w = if upper { f[r].hi } else { f[r].lo };
            n += w * y(r);
            d += w;
        }
        (d > 0.0).then(|| n / d)
    };
    let yl = (1..=4)
        .filter_map(|k| avg(k, &order, &|r| centroids[r].lo, true))
        .fold(f64::INFINITY, f64::min);
    order.sort_by(|&a, &b| centroids[a].hi.total_cmp(&centroids[b].hi));
    let yr = (0..4)
        .filter_map(|k| avg(k, &order, &|r| centroids[r].hi, false))
        .fold(f64::NEG_INFINITY, f64::max);
    Interval::new(yl, yr)
}

#[test]
fn unrolled_km_is_the_general_km_bit_for_bit() {
    let mut rng = ChaCha8Rng::seed_from_u64(20);
    let mut count = 0usize;
    let mut worst = 0.0f64;
    for alpha in ALPHAS {
        for tnorm in [TNorm::Product, TNorm::Minimum] {
            for centres in CENTRES {
                let core = It2Flc::new(FlcConfig {
                    alpha,
                    centres,
                    reducer: TypeReducer::KarnikMendel,
                    tnorm,
                })
                .unwrap();
                let xs = inputs(&mut rng, alpha);
                for &e in &xs {
                    for &ed in &xs {
                        let fast = core.type_reduced(e, ed);
                        let reference = core.type_reduced_iterative(e, ed);
                        assert_eq!(
                            (fast.lo.to_bits(), fast.hi.to_bits()),
                            (reference.lo.to_bits(), reference.hi.to_bits()),
                            "alpha {alpha} {tnorm:?} {centres:?} ({e}, {ed}): {fast:?} vs {reference:?}"
                        );
                        assert_eq!(core.output(e, ed).to_bits(), reference.mid().to_bits());
                        let closed = switch_point_closed_form(
                            &core.consequent_centroids(),
                            &core.firing(e, ed),
                        );
                        worst = worst
                            .max((closed.lo - fast.lo).abs())
                            .max((closed.hi - fast.hi).abs());
                        count += 1;
                    }
                }
            }
        }
    }
    assert!(count > 1_000_000, "{count}");
    assert!(worst < 1e-15, "closed form vs KM: {worst:e}");
}

#[test]
fn nan_input_gives_nan() {
    let core = It2Flc::new(FlcConfig::default()).unwrap();
    assert!(core.output(f64::NAN, 0.2).is_nan());
    assert!(core.output(0.2, f64::NAN).is_nan());
    let iv = core.type_reduced(f64::NAN, f64::NAN);
    assert!(iv.lo.is_nan() && iv.hi.is_nan());
}

#[test]
fn other_reducers_keep_their_own_algorithm() {
    for reducer in [
        TypeReducer::EnhancedKarnikMendel,
        TypeReducer::Eiasc,
        TypeReducer::NieTan,
    ] {
        let core = It2Flc::new(FlcConfig {
            reducer,
            ..FlcConfig::default()
        })
        .unwrap();
        for (e, ed) in [(0.3, -0.7), (-1.0, 1.0), (0.05, 0.0)] {
            assert_eq!(core.type_reduced(e, ed), core.type_reduced_iterative(e, ed));
        }
    }
}
