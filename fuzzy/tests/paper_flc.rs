//! Properties of the paper's IT2 fuzzy PD core (docs/model.md 1.2-1.5).

use it2_fuzzy::sets::{DEFAULT_CENTRES, paper_negative, paper_output_set, paper_positive};
use it2_fuzzy::{FlcConfig, It2Flc, It2Fls, Rule, TNorm, Type1Flc, TypeReducer};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const ALPHAS: [f64; 8] = [0.0, 0.05, 0.25, 0.5, 0.7, 0.9, 0.99, 1.0];

fn flc(alpha: f64, reducer: TypeReducer) -> It2Flc {
    It2Flc::new(FlcConfig {
        alpha,
        reducer,
        ..FlcConfig::default()
    })
    .unwrap()
}

fn grid(n: usize) -> impl Iterator<Item = f64> + Clone {
    (0..=n).map(move |i| -1.0 + 2.0 * i as f64 / n as f64)
}

#[test]
fn alpha_zero_equals_type1() {
    for tnorm in [TNorm::Product, TNorm::Minimum] {
        let t1 = Type1Flc {
            centres: DEFAULT_CENTRES,
            tnorm,
        };
        for r in TypeReducer::ALL {
            let it2 = It2Flc::new(FlcConfig {
                alpha: 0.0,
                reducer: r,
                tnorm,
                ..FlcConfig::default()
            })
            .unwrap();
            for e in grid(40) {
                for ed in grid(40) {
                    let (a, b) = (it2.output(e, ed), t1.output(e, ed));
                    assert!(
                        (a - b).abs() < 1e-12,
                        "{r} {tnorm:?} ({e}, {ed}): {a} vs {b}"
                    );
                }
            }
        }
    }
}

#[test]
fn alpha_zero_is_linear() {
    for r in TypeReducer::ALL {
        let f = flc(0.0, r);
        for e in grid(50) {
            for ed in grid(50) {
                let u = f.output(e, ed);
                let lin = e / 3.0 + 2.0 * ed / 3.0;
                assert!((u - lin).abs() < 1e-12, "{r} ({e}, {ed}): {u} vs {lin}");
            }
        }
        // the interval keeps the consequent width 2d even at alpha = 0
        let y = f.type_reduced(0.2, 0.1);
        assert!((y.width() - 2.0 * 0.06670081969902577).abs() < 1e-9 || r == TypeReducer::NieTan);
    }
}

#[test]
fn odd_symmetry() {
    for tnorm in [TNorm::Product, TNorm::Minimum] {
        for alpha in ALPHAS {
            for r in TypeReducer::ALL {
                let f = It2Flc::new(FlcConfig {
                    alpha,
                    reducer: r,
                    tnorm,
                    ..FlcConfig::default()
                })
                .unwrap();
                for e in grid(30) {
                    for ed in grid(30) {
                        let (a, b) = (f.output(e, ed), f.output(-e, -ed));
                        assert!(
                            (a + b).abs() < 1e-12,
                            "{r} alpha {alpha}: U({e},{ed}) = {a}, U(-) = {b}"
                        );
                    }
                }
                assert!(f.output(0.0, 0.0).abs() < 1e-15);
            }
        }
    }
}

/// Largest decrease of `U` along a grid line: max over the line of
/// `(max of U before x) - U(x)`, i.e. how far `U` falls back below an earlier value.
fn non_monotone_amplitude(f: &It2Flc, n: usize, along_e: bool) -> f64 {
    let xs: Vec<f64> = grid(n).collect();
    let mut amp = 0.0f64;
    for &a in &xs {
        let mut running_max = f64::NEG_INFINITY;
        for &b in &xs {
            let u = if along_e {
                f.output(b, a)
            } else {
                f.output(a, b)
            };
            running_max = running_max.max(u);
            amp = amp.max(running_max - u);
        }
    }
    amp
}

#[test]
fn monotone_in_ed_for_all_alphas() {
    for alpha in ALPHAS {
        for r in TypeReducer::ALL {
            let amp = non_monotone_amplitude(&flc(alpha, r), 80, false);
            assert!(
                amp <= 1e-12,
                "{r} alpha {alpha}: U decreases in Ed by {amp}"
            );
        }
    }
}

#[test]
fn monotone_in_e_below_alpha_0_48() {
    for alpha in [0.0, 0.05, 0.1, 0.2, 0.25, 0.3, 0.4, 0.45, 0.48] {
        for r in TypeReducer::ALL {
            let amp = non_monotone_amplitude(&flc(alpha, r), 80, true);
            assert!(amp <= 1e-12, "{r} alpha {alpha}: U decreases in E by {amp}");
        }
    }
}

#[test]
fn nie_tan_monotone_in_e_for_all_alphas() {
    for alpha in ALPHAS {
        let amp = non_monotone_amplitude(&flc(alpha, TypeReducer::NieTan), 80, true);
        assert!(
            amp <= 1e-12,
            "Nie-Tan alpha {alpha}: U decreases in E by {amp}"
        );
    }
}

/// Characterisation, not a wish: with the exact type reducers the model's controller is *not*
/// monotone in `E` for `alpha >= 0.49` (the rate of yr's fall exceeds yl's rise near the
/// saturation of the upper memberships; at `alpha = 1` on the axis `E = 0` all lower
/// firings vanish and `U` has a local extremum). The effect is small at the paper's
/// `alpha = 0.5` and grows with `alpha`.
#[test]
fn exact_reducers_not_monotone_in_e_for_large_alpha() {
    let mut amps = Vec::new();
    for alpha in [0.5, 0.75, 1.0] {
        for r in [
            TypeReducer::KarnikMendel,
            TypeReducer::EnhancedKarnikMendel,
            TypeReducer::Eiasc,
        ] {
            let amp = non_monotone_amplitude(&flc(alpha, r), 400, true);
            println!("{r} alpha {alpha}: non-monotone amplitude in E {amp:.3e}");
            amps.push((alpha, amp));
        }
    }
    for (alpha, amp) in amps {
        // measured: 1.27e-4 at alpha 0.5, 3.63e-2 at 0.75, 1.11e-1 at 1
        let (lo, hi) = match alpha {
            0.5 => (1e-5, 5e-4),
            0.75 => (1e-3, 1e-1),
            _ => (1e-2, 2e-1),
        };
        assert!(amp > lo && amp < hi, "alpha {alpha}: amplitude {amp}");
    }
}

#[test]
fn output_within_centre_range_custom_centres() {
    let mut rng = ChaCha8Rng::seed_from_u64(44);
    for trial in 0..300 {
        let mut c = [0.0; 4];
        for ci in &mut c {
            *ci = if rng.random_bool(0.3) {
                [-0.5, 0.0, 0.5][rng.random_range(0..3)] // ties
            } else {
                rng.random_range(-2.0..2.0)
            };
        }
        let alpha = if rng.random_bool(0.2) {
            1.0
        } else {
            rng.random_range(0.0..1.0)
        };
        let (lo, hi) = (
            c.iter().copied().fold(f64::INFINITY, f64::min),
            c.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        for r in TypeReducer::ALL {
            let f = It2Flc::new(FlcConfig {
                alpha,
                centres: c,
                reducer: r,
                tnorm: TNorm::Product,
            })
            .unwrap();
            for _ in 0..20 {
                let e = rng.random_range(-1.2..1.2);
                let ed = if rng.random_bool(0.2) {
                    0.0
                } else {
                    rng.random_range(-1.2..1.2)
                };
                let u = f.output(e, ed);
                assert!(
                    u.is_finite() && u >= lo - 1e-12 && u <= hi + 1e-12,
                    "trial {trial} {r}: U = {u} outside [{lo}, {hi}]"
                );
            }
        }
    }
}

#[test]
fn exact_reducers_agree_in_the_controller() {
    for alpha in ALPHAS {
        let fs: Vec<It2Flc> = [
            TypeReducer::KarnikMendel,
            TypeReducer::EnhancedKarnikMendel,
            TypeReducer::Eiasc,
        ]
        .iter()
        .map(|&r| flc(alpha, r))
        .collect();
        for e in grid(20) {
            for ed in grid(20) {
                let y0 = fs[0].type_reduced(e, ed);
                for f in &fs[1..] {
                    let y = f.type_reduced(e, ed);
                    assert!((y.lo - y0.lo).abs() < 1e-12 && (y.hi - y0.hi).abs() < 1e-12);
                }
            }
        }
    }
}

#[test]
fn alpha_one_on_the_axes() {
    for r in TypeReducer::ALL {
        let f = flc(1.0, r);
        for x in grid(40) {
            for (e, ed) in [(0.0, x), (x, 0.0), (0.0, 0.0)] {
                let fire = f.firing(e, ed);
                assert!(
                    fire.iter().all(|i| i.lo == 0.0),
                    "all lower firings vanish on the axes"
                );
                let y = f.type_reduced(e, ed);
                assert!(
                    y.lo.is_finite() && y.hi.is_finite() && y.lo <= y.hi,
                    "{r} ({e}, {ed}): {y:?}"
                );
                let u = f.output(e, ed);
                assert!(u.is_finite() && (-1.0..=1.0).contains(&u));
            }
        }
    }
}

#[test]
fn saturated_inputs_are_clamped() {
    let f = flc(0.5, TypeReducer::KarnikMendel);
    assert_eq!(f.output(5.0, -7.0), f.output(1.0, -1.0));
    assert_eq!(f.output(f64::INFINITY, 0.3), f.output(1.0, 0.3));
    assert!((f.output(1.0, 1.0) - 1.0).abs() < 1e-12 || f.output(1.0, 1.0) < 1.0);
    assert!(
        f.output(f64::NAN, 0.0).is_nan(),
        "NaN is passed through, documented"
    );
}

#[test]
fn rule_base_as_in_the_model() {
    // at alpha = 0 and the corners only one rule fires: R1 (-1,-1) -> Y1, R2 (1,-1) -> Y2,
    // R3 (-1,1) -> Y3, R4 (1,1) -> Y4
    let f = flc(0.0, TypeReducer::KarnikMendel);
    for ((e, ed), k) in [
        ((-1.0, -1.0), 0),
        ((1.0, -1.0), 1),
        ((-1.0, 1.0), 2),
        ((1.0, 1.0), 3),
    ] {
        let fire = f.firing(e, ed);
        for (n, i) in fire.iter().enumerate() {
            assert_eq!(i.hi, if n == k { 1.0 } else { 0.0 });
        }
        assert!((f.output(e, ed) - DEFAULT_CENTRES[k]).abs() < 1e-12);
    }
}

#[test]
fn general_system_reproduces_the_paper_core() {
    for alpha in ALPHAS {
        for r in TypeReducer::ALL {
            let n = paper_negative(alpha).unwrap();
            let p = paper_positive(alpha).unwrap();
            let outputs: Vec<_> = DEFAULT_CENTRES
                .iter()
                .map(|&c| paper_output_set(c))
                .collect();
            let rules = vec![
                Rule::new(&[0, 0], 0),
                Rule::new(&[1, 0], 1),
                Rule::new(&[0, 1], 2),
                Rule::new(&[1, 1], 3),
            ];
            let fls = It2Fls::new(
                vec![vec![n, p], vec![n, p]],
                &outputs,
                rules,
                TNorm::Product,
                r,
            )
            .unwrap();
            let f = flc(alpha, r);
            for e in grid(12) {
                for ed in grid(12) {
                    let a = fls.output(&[e, ed]).unwrap();
                    let b = f.output(e, ed);
                    assert!((a - b).abs() < 1e-14, "{r} alpha {alpha}: {a} vs {b}");
                }
            }
        }
    }
}

#[test]
fn invalid_configs() {
    for alpha in [-0.1, 1.1, f64::NAN] {
        assert!(
            It2Flc::new(FlcConfig {
                alpha,
                ..FlcConfig::default()
            })
            .is_err()
        );
    }
    let mut c = DEFAULT_CENTRES;
    c[1] = f64::INFINITY;
    assert!(
        It2Flc::new(FlcConfig {
            centres: c,
            ..FlcConfig::default()
        })
        .is_err()
    );
}
