//! Bounded Brent on known functions, including minima on a bound and the log-scale Ku search.

use optim::Side;
use optim::scalar::{BrentConfig, minimize_bounded, minimize_log};

const PI: f64 = std::f64::consts::PI;

#[test]
fn interior_minima() {
    let c = BrentConfig::default();
    let r = minimize_bounded(|x| (x - 2.0).powi(2), 0.0, 5.0, &c).unwrap();
    assert!(
        (r.x - 2.0).abs() < 1e-5 && r.on_bound.is_none() && r.converged,
        "{r:?}"
    );
    let r = minimize_bounded(f64::cos, 0.0, 2.0 * PI, &c).unwrap();
    assert!(
        (r.x - PI).abs() < 1e-5 && (r.f + 1.0).abs() < 1e-10,
        "{r:?}"
    );
    // x e^-x has its maximum at 1: -x e^-x its minimum
    let r = minimize_bounded(|x| -x * (-x).exp(), 0.0, 10.0, &c).unwrap();
    assert!((r.x - 1.0).abs() < 1e-4, "{r:?}");
    // non-smooth: |x - 0.7|
    let r = minimize_bounded(|x| (x - 0.7).abs(), -3.0, 3.0, &c).unwrap();
    assert!((r.x - 0.7).abs() < 1e-4, "{r:?}");
    assert!(r.evaluations < 100, "{r:?}");
}

#[test]
fn minimum_on_a_bound() {
    let c = BrentConfig::default();
    let r = minimize_bounded(|x| x, 1.0, 3.0, &c).unwrap();
    assert_eq!(
        (r.x, r.f, r.on_bound),
        (1.0, 1.0, Some(Side::Lower)),
        "{r:?}"
    );
    let r = minimize_bounded(|x| -(x * x), -1.0, 2.0, &c).unwrap();
    assert_eq!((r.x, r.on_bound), (2.0, Some(Side::Upper)), "{r:?}");
    // without the end checks the search still converges against the bound and says so
    let c = BrentConfig {
        check_bounds: false,
        ..c
    };
    let r = minimize_bounded(|x| x, 1.0, 3.0, &c).unwrap();
    assert!(
        r.x > 1.0 && r.x - 1.0 < 1e-4 && r.on_bound == Some(Side::Lower),
        "{r:?}"
    );
}

#[test]
fn log_scale_ku_search() {
    let c = BrentConfig::default();
    // minimum at Ku = 44 of a function of ln Ku
    let r = minimize_log(|k| (k.ln() - 44f64.ln()).powi(2) + 0.1, 1.0, 1000.0, &c).unwrap();
    assert!(
        (r.x - 44.0).abs() / 44.0 < 1e-4 && r.on_bound.is_none(),
        "{r:?}"
    );
    assert!(r.evaluations < 40, "{r:?}");
    // decreasing in Ku (an RMSE that keeps falling): the optimum is Ku = 1000, on the bound
    let r = minimize_log(|k| 1.0 / k, 1.0, 1000.0, &c).unwrap();
    assert_eq!((r.x, r.on_bound), (1000.0, Some(Side::Upper)), "{r:?}");
    // NaN is treated as +inf, not a crash
    let r = minimize_log(
        |k| {
            if k > 500.0 {
                f64::NAN
            } else {
                (k - 300.0).abs()
            }
        },
        1.0,
        1000.0,
        &c,
    )
    .unwrap();
    assert!((r.x - 300.0).abs() < 0.1, "{r:?}");
    assert!(minimize_log(|k| k, 0.0, 1.0, &c).is_err());
    assert!(minimize_bounded(|k| k, 2.0, 1.0, &c).is_err());
}
