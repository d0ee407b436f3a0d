//! Consequent centroid intervals (continuous KM) and the check value of d (docs/model.md 1.3).

use it2_fuzzy::centroid::{CentroidError, centroid, centroid_on};
use it2_fuzzy::sets::{DEFAULT_CENTRES, Mf, paper_negative, paper_output_set};
use it2_fuzzy::{FlcConfig, It2Flc, It2Set};

const D_CHECK: f64 = 0.06670081969902577;

fn cubic(d: f64) -> f64 {
    675.0 * d * d * d - 5865.0 * d + 391.0
}

/// The root of the cubic of docs/model.md 1.3 in (0, 17/30) by bisection (independent of the
/// library).
fn cubic_root() -> f64 {
    let (mut a, mut b) = (0.0f64, 17.0 / 30.0);
    assert!(cubic(a) > 0.0 && cubic(b) < 0.0);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if cubic(m) > 0.0 { a = m } else { b = m }
    }
    0.5 * (a + b)
}

#[test]
fn default_output_sets_d_value() {
    let root = cubic_root();
    assert!((root - D_CHECK).abs() < 1e-15, "cubic root {root}");
    for &c in &DEFAULT_CENTRES {
        let y = centroid(&paper_output_set(c)).unwrap();
        let d_left = c - y.lo;
        let d_right = y.hi - c;
        assert!((d_left - D_CHECK).abs() < 1e-9, "c = {c}: d = {d_left}");
        assert!((d_right - D_CHECK).abs() < 1e-9, "c = {c}: d = {d_right}");
        // in fact to rounding
        assert!((d_left - root).abs() < 1e-14 && (d_right - root).abs() < 1e-14);
        assert!(cubic(d_left).abs() < 1e-9 && cubic(d_right).abs() < 1e-9);
    }
    let flc = It2Flc::new(FlcConfig::default()).unwrap();
    for (y, c) in flc.consequent_centroids().iter().zip(DEFAULT_CENTRES) {
        assert!((y.lo - (c - D_CHECK)).abs() < 1e-9 && (y.hi - (c + D_CHECK)).abs() < 1e-9);
        println!("Y centre {c:+.6}: [{:.15}, {:.15}]", y.lo, y.hi);
    }
}

/// Discretised KM (exhaustive switch point over a grid) for an independent check.
fn discrete_km(set: &It2Set, lo: f64, hi: f64, n: usize) -> (f64, f64) {
    let xs: Vec<f64> = (0..=n)
        .map(|i| lo + (hi - lo) * i as f64 / n as f64)
        .collect();
    let u: Vec<f64> = xs.iter().map(|&x| set.upper.eval(x)).collect();
    let l: Vec<f64> = xs.iter().map(|&x| set.lower.eval(x)).collect();
    // prefix sums, switch after index k
    let total = |w: &dyn Fn(usize) -> f64| {
        let mut best = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut nl, mut dl, mut nr, mut dr) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..=n {
            nl += xs[i] * l[i] * w(i);
            dl += l[i] * w(i);
            nr += xs[i] * u[i] * w(i);
            dr += u[i] * w(i);
        }
        // start: all lower (yl config with k = 0) / all upper (yr config with k = 0)
        let (mut al, mut bl, mut ar, mut br) = (nl, dl, nr, dr);
        for i in 0..=n {
            // move point i to upper for yl, to lower for yr
            al += xs[i] * (u[i] - l[i]) * w(i);
            bl += (u[i] - l[i]) * w(i);
            ar -= xs[i] * (u[i] - l[i]) * w(i);
            br -= (u[i] - l[i]) * w(i);
            if bl > 0.0 {
                best.0 = best.0.min(al / bl);
            }
            if br > 0.0 {
                best.1 = best.1.max(ar / br);
            }
        }
        best
    };
    // trapezoid weights
    total(&|i| if i == 0 || i == n { 0.5 } else { 1.0 })
}

#[test]
fn asymmetric_set_against_discretised_km() {
    let set = It2Set::new(
        Mf::Trapezoid {
            a: -0.3,
            b: 0.1,
            c: 0.4,
            d: 1.7,
            height: 1.0,
        },
        Mf::Triangle {
            a: 0.0,
            b: 0.6,
            c: 1.2,
            height: 0.7,
        },
    );
    let exact = centroid(&set).unwrap();
    let (dl, dr) = discrete_km(&set, -0.3, 1.7, 200_000);
    assert!((exact.lo - dl).abs() < 1e-8, "{exact:?} vs ({dl}, {dr})");
    assert!((exact.hi - dr).abs() < 1e-8, "{exact:?} vs ({dl}, {dr})");
    // the paper's set, discretised
    let (dl, dr) = discrete_km(&paper_output_set(0.0), -23.0 / 30.0, 23.0 / 30.0, 200_000);
    assert!(
        (dl + D_CHECK).abs() < 1e-8 && (dr - D_CHECK).abs() < 1e-8,
        "{dl} {dr}"
    );
}

#[test]
fn type1_and_error_cases() {
    let t1 = It2Set::type1(Mf::Trapezoid {
        a: 0.0,
        b: 1.0,
        c: 2.0,
        d: 4.0,
        height: 0.5,
    });
    let y = centroid(&t1).unwrap();
    // centroid of the trapezoid 0,1,2,4: (int x mu) / (int mu) = (1/3 + 1.5 + 14/3 * ... )
    let expected = {
        // pieces: rise on [0,1], flat [1,2], fall [2,4], unit height
        let m0 = 0.5 + 1.0 + 1.0;
        let m1 = 1.0 / 3.0 + 1.5 + (2.0 * 2.0 + 4.0) / 3.0;
        m1 / m0
    };
    assert!(
        (y.lo - expected).abs() < 1e-14 && (y.hi - expected).abs() < 1e-14,
        "{y:?}"
    );

    let n = paper_negative(0.5).unwrap();
    assert_eq!(centroid(&n), Err(CentroidError::UnboundedSupport));
    let on = centroid_on(&n, -1.0, 1.0).unwrap();
    assert!(on.lo < on.hi && on.hi < 0.0);
    assert_eq!(centroid_on(&n, 1.0, 1.0), Err(CentroidError::BadDomain));

    let inverted = It2Set::new(
        Mf::symmetric_triangle(0.0, 0.5, 1.0),
        Mf::symmetric_triangle(0.0, 0.8, 1.0),
    );
    assert!(matches!(
        centroid(&inverted),
        Err(CentroidError::InvalidSet(_))
    ));
    let empty = It2Set::type1(Mf::Triangle {
        a: 0.0,
        b: 0.5,
        c: 1.0,
        height: 0.0,
    });
    assert_eq!(centroid(&empty), Err(CentroidError::Empty));
}

#[test]
fn fou_area_and_mirror() {
    let y = paper_output_set(0.0);
    // triangles of half-widths 23/30 and 17/30, height 1: area difference 0.2
    assert!((y.fou_area() - 0.2).abs() < 1e-14);
    let n = paper_negative(0.5).unwrap();
    // the FOU of N is a band of width 2 alpha (horizontal) and height 1: area 2 alpha
    assert!((n.fou_area() - 1.0).abs() < 1e-14, "{}", n.fou_area());
    let p = n.mirrored();
    for i in -20..=20 {
        let x = f64::from(i) / 10.0;
        assert_eq!(p.membership(x), n.membership(-x));
    }
}
