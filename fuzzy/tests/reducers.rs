//! Type reducers against brute force over all 2^N vertex choices of the firing intervals.

use it2_fuzzy::reduce::STACK_RULES;
use it2_fuzzy::{Consequents, Interval, ReduceError, TypeReducer};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const EXACT: [TypeReducer; 3] = [
    TypeReducer::KarnikMendel,
    TypeReducer::EnhancedKarnikMendel,
    TypeReducer::Eiasc,
];

/// min / max of the weighted average over all vertices with a positive weight sum.
fn brute_force(y: &[Interval], f: &[Interval]) -> Option<Interval> {
    let n = y.len();
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for mask in 0u32..(1 << n) {
        let (mut nl, mut nr, mut den) = (0.0, 0.0, 0.0);
        for i in 0..n {
            let w = if mask >> i & 1 == 1 { f[i].hi } else { f[i].lo };
            nl += w * y[i].lo;
            nr += w * y[i].hi;
            den += w;
        }
        if den > 0.0 {
            lo = lo.min(nl / den);
            hi = hi.max(nr / den);
        }
    }
    (lo <= hi).then_some(Interval::new(lo, hi))
}

/// Exhaustive scan over the N + 1 switch-point configurations (exact, O(N^2)), for large N.
fn switch_scan(y: &[Interval], f: &[Interval]) -> Interval {
    let n = y.len();
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut il: Vec<usize> = (0..n).collect();
    il.sort_by(|&a, &b| y[a].lo.total_cmp(&y[b].lo));
    let mut ir: Vec<usize> = (0..n).collect();
    ir.sort_by(|&a, &b| y[a].hi.total_cmp(&y[b].hi));
    for k in 0..=n {
        let (mut nl, mut dl, mut nr, mut dr) = (0.0, 0.0, 0.0, 0.0);
        for (pos, (&a, &b)) in il.iter().zip(&ir).enumerate() {
            let wl = if pos < k { f[a].hi } else { f[a].lo };
            nl += wl * y[a].lo;
            dl += wl;
            let wr = if pos < k { f[b].lo } else { f[b].hi };
            nr += wr * y[b].hi;
            dr += wr;
        }
        if dl > 0.0 {
            lo = lo.min(nl / dl);
        }
        if dr > 0.0 {
            hi = hi.max(nr / dr);
        }
    }
    Interval::new(lo, hi)
}

fn nie_tan_closed_form(y: &[Interval], f: &[Interval]) -> f64 {
    let num: f64 = y
        .iter()
        .zip(f)
        .map(|(y, f)| (f.lo + f.hi) * 0.5 * (y.lo + y.hi))
        .sum();
    let den: f64 = f.iter().map(|f| f.lo + f.hi).sum();
    num / den
}

/// Random centroid and firing intervals with ties, zero lower sums, zero upper firings, etc.
fn random_case(rng: &mut ChaCha8Rng, n: usize) -> (Vec<Interval>, Vec<Interval>) {
    let tie_centres = rng.random_bool(0.3);
    let tie_widths = rng.random_bool(0.3);
    let common_width = rng.random_range(0.0..0.5);
    let y = (0..n)
        .map(|_| {
            let c = if tie_centres {
                [-1.0, 0.0, 0.5, 1.0][rng.random_range(0..4)]
            } else {
                rng.random_range(-2.0..2.0)
            };
            let w = if tie_widths {
                common_width
            } else if rng.random_bool(0.1) {
                0.0
            } else {
                rng.random_range(0.0..0.5)
            };
            Interval::new(c - w, c + w)
        })
        .collect();
    let zero_lower = rng.random_bool(0.25);
    let type1 = rng.random_bool(0.1);
    // sometimes firing strengths over many orders of magnitude
    let wide = rng.random_bool(0.2);
    let mut f: Vec<Interval> = (0..n)
        .map(|_| {
            let fu: f64 = if rng.random_bool(0.15) {
                0.0
            } else {
                rng.random_range(0.0..1.0)
            };
            let fu = if wide {
                fu * 10f64.powi(-rng.random_range(0..12))
            } else {
                fu
            };
            let fl = if zero_lower {
                0.0
            } else if type1 {
                fu
            } else {
                fu * rng.random_range(0.0..1.0)
            };
            Interval::new(fl, fu)
        })
        .collect();
    if f.iter().all(|f| f.hi == 0.0) {
        let k = rng.random_range(0..n);
        f[k].hi = 0.5;
    }
    (y, f)
}

fn assert_close(a: Interval, b: Interval, tol: f64, what: &str) {
    assert!(
        (a.lo - b.lo).abs() <= tol && (a.hi - b.hi).abs() <= tol,
        "{what}: {a:?} vs {b:?}"
    );
}

#[test]
fn exact_reducers_match_brute_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x1712_2016);
    for n in 1..=12 {
        let trials = if n <= 8 { 400 } else { 100 };
        for t in 0..trials {
            let (y, f) = random_case(&mut rng, n);
            let exact = brute_force(&y, &f).expect("some rule fires");
            for r in EXACT {
                let got = r.reduce(&y, &f).unwrap();
                assert_close(
                    got,
                    exact,
                    1e-12,
                    &format!("{r} N={n} trial {t} y={y:?} f={f:?}"),
                );
            }
            let nt = TypeReducer::NieTan.reduce(&y, &f).unwrap();
            let cf = nie_tan_closed_form(&y, &f);
            assert_eq!(nt.lo, nt.hi, "Nie-Tan returns a degenerate interval");
            assert!((nt.lo - cf).abs() <= 1e-14, "Nie-Tan {nt:?} vs {cf}");
            assert!(exact.lo - 1e-12 <= nt.lo && nt.lo <= exact.hi + 1e-12);
        }
    }
}

#[test]
fn large_n_matches_switch_scan_and_consequents() {
    let mut rng = ChaCha8Rng::seed_from_u64(25);
    for &n in &[13usize, 25, STACK_RULES, STACK_RULES + 1, 100, 257] {
        for _ in 0..40 {
            let (y, f) = random_case(&mut rng, n);
            let exact = switch_scan(&y, &f);
            let cons = Consequents::new(y.clone()).unwrap();
            for r in EXACT {
                assert_close(
                    r.reduce(&y, &f).unwrap(),
                    exact,
                    1e-12,
                    &format!("{r} N={n}"),
                );
                assert_close(cons.reduce(r, &f).unwrap(), exact, 1e-12, "Consequents");
            }
        }
    }
}

#[test]
fn switch_scan_agrees_with_brute_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for n in 1..=10 {
        for _ in 0..50 {
            let (y, f) = random_case(&mut rng, n);
            assert_close(
                switch_scan(&y, &f),
                brute_force(&y, &f).unwrap(),
                1e-13,
                "scan",
            );
        }
    }
}

#[test]
fn single_rule() {
    let y = [Interval::new(0.2, 0.7)];
    for f in [
        Interval::new(0.0, 0.3),
        Interval::new(0.3, 0.3),
        Interval::new(0.1, 1.0),
    ] {
        for r in EXACT {
            assert_eq!(r.reduce(&y, &[f]).unwrap(), y[0], "{r}");
        }
        assert_eq!(
            TypeReducer::NieTan.reduce(&y, &[f]).unwrap(),
            Interval::point(y[0].mid())
        );
    }
}

#[test]
fn zero_lower_sum() {
    // all lower firings zero: yl is the smallest yl_n with a positive upper firing
    let y = [
        Interval::new(-1.1, -0.9),
        Interval::new(-0.4, -0.2),
        Interval::new(0.2, 0.4),
        Interval::new(0.9, 1.1),
    ];
    let f = [
        Interval::new(0.0, 0.0),
        Interval::new(0.0, 0.25),
        Interval::new(0.0, 0.5),
        Interval::new(0.0, 0.0),
    ];
    for r in EXACT {
        let got = r.reduce(&y, &f).unwrap();
        assert_close(got, Interval::new(-0.4, 0.4), 1e-15, r.name());
    }
    // one rule with positive upper firing only
    let f1 = [
        Interval::new(0.0, 0.0),
        Interval::new(0.0, 0.0),
        Interval::new(0.0, 0.7),
        Interval::new(0.0, 0.0),
    ];
    for r in TypeReducer::ALL {
        let got = r.reduce(&y, &f1).unwrap();
        if r.is_exact() {
            assert_close(got, y[2], 1e-15, r.name());
        } else {
            assert_close(got, Interval::point(0.3), 1e-15, r.name());
        }
    }
}

#[test]
fn ties() {
    // all consequents equal: the interval is that consequent whatever the firing
    let y = [Interval::new(0.1, 0.3); 5];
    let f = [
        Interval::new(0.1, 0.2),
        Interval::new(0.0, 0.9),
        Interval::new(0.5, 0.5),
        Interval::new(0.0, 0.0),
        Interval::new(0.3, 1.0),
    ];
    for r in EXACT {
        assert_close(r.reduce(&y, &f).unwrap(), y[0], 1e-15, r.name());
    }
    assert_close(
        TypeReducer::NieTan.reduce(&y, &f).unwrap(),
        Interval::point(0.2),
        1e-15,
        "NT",
    );
}

#[test]
fn no_rule_fired_and_invalid_inputs() {
    let y = [Interval::new(0.0, 1.0), Interval::new(1.0, 2.0)];
    let zero = [Interval::new(0.0, 0.0); 2];
    for r in TypeReducer::ALL {
        assert_eq!(r.reduce(&y, &zero), Err(ReduceError::NoRuleFired));
        assert_eq!(r.reduce(&[], &[]), Err(ReduceError::Empty));
        assert_eq!(
            r.reduce(&y, &zero[..1]),
            Err(ReduceError::LengthMismatch {
                centroids: 2,
                firing: 1
            })
        );
        let bad_f = [Interval::new(0.5, 0.4), Interval::new(0.0, 1.0)];
        assert_eq!(
            r.reduce(&y, &bad_f),
            Err(ReduceError::InvalidFiring { index: 0 })
        );
        let neg_f = [Interval::new(0.0, 1.0), Interval::new(-0.1, 1.0)];
        assert_eq!(
            r.reduce(&y, &neg_f),
            Err(ReduceError::InvalidFiring { index: 1 })
        );
        let nan_f = [Interval::new(0.0, 1.0), Interval::new(0.0, f64::NAN)];
        assert_eq!(
            r.reduce(&y, &nan_f),
            Err(ReduceError::InvalidFiring { index: 1 })
        );
        let bad_y = [Interval::new(0.0, 1.0), Interval::new(2.0, 1.0)];
        assert_eq!(
            r.reduce(&bad_y, &[Interval::new(0.0, 1.0); 2]),
            Err(ReduceError::InvalidCentroid { index: 1 })
        );
    }
}

#[test]
fn the_default_reducer_is_karnik_mendel() {
    assert_eq!(TypeReducer::default(), TypeReducer::KarnikMendel);
}

/// Longer run of the brute-force comparison (run with `cargo test -- --ignored`).
#[test]
#[ignore = "long stress run"]
fn stress_exact_reducers_many_seeds() {
    for seed in 0..200u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for n in 1..=10 {
            for _ in 0..200 {
                let (y, f) = random_case(&mut rng, n);
                let exact = brute_force(&y, &f).expect("some rule fires");
                for r in EXACT {
                    let got = r.reduce(&y, &f).unwrap();
                    assert_close(
                        got,
                        exact,
                        1e-12,
                        &format!("{r} seed {seed} N={n} y={y:?} f={f:?}"),
                    );
                }
            }
        }
    }
}
