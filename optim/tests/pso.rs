//! PSO on Sphere and Rosenbrock; bound flags; thread-count independence.

use optim::Side;
use optim::problems::{Rosenbrock, Sphere};
use optim::pso::{PsoConfig, minimize};

#[test]
fn sphere_interior_minimum() {
    let p = Sphere {
        centre: vec![0.5, -1.25, 2.0],
        xl: vec![-5.0; 3],
        xu: vec![5.0; 3],
    };
    let r = minimize(&p, &PsoConfig::default(), None).unwrap();
    assert!(r.f < 1e-12, "{r:?}");
    for (x, c) in r.x.iter().zip(&p.centre) {
        assert!((x - c).abs() < 1e-6);
    }
    assert!(!r.any_on_bound());
    assert_eq!(r.evaluations, 40 * 201);
    assert_eq!(r.history.len(), 201);
    assert!(r.history.windows(2).all(|w| w[1] <= w[0]));
}

#[test]
fn rosenbrock() {
    let cfg = PsoConfig {
        max_iter: 1000,
        ..PsoConfig::default()
    };
    let r = minimize(&Rosenbrock { n: 2 }, &cfg, None).unwrap();
    assert!(r.f < 1e-8, "{r:?}");
    assert!(
        (r.x[0] - 1.0).abs() < 1e-3 && (r.x[1] - 1.0).abs() < 1e-3,
        "{r:?}"
    );
    let cfg = PsoConfig {
        max_iter: 3000,
        swarm_size: 60,
        ..PsoConfig::default()
    };
    let r = minimize(&Rosenbrock { n: 4 }, &cfg, None).unwrap();
    assert!(r.f < 1e-4, "{r:?}");
}

#[test]
fn optimum_on_a_bound_is_flagged() {
    // centre outside the box in x0 (above) and x2 (below): the optimum sits on those bounds
    let p = Sphere {
        centre: vec![3.0, 0.2, -7.0],
        xl: vec![-1.0; 3],
        xu: vec![1.0; 3],
    };
    let r = minimize(&p, &PsoConfig::default(), None).unwrap();
    assert_eq!(r.on_bound, vec![Some(Side::Upper), None, Some(Side::Lower)]);
    assert!(r.any_on_bound());
    assert!((r.f - (4.0 + 36.0)).abs() < 1e-9, "{r:?}");
}

#[test]
fn thread_count_does_not_matter() {
    let p = Rosenbrock { n: 3 };
    let cfg = PsoConfig {
        max_iter: 100,
        seed: 42,
        ..PsoConfig::default()
    };
    let run = |t| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .unwrap()
            .install(|| minimize(&p, &cfg, None).unwrap())
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a, b);
    let c = minimize(
        &p,
        &PsoConfig {
            parallel: false,
            ..cfg.clone()
        },
        None,
    )
    .unwrap();
    assert_eq!(a, c);
    let d = minimize(&p, &PsoConfig { seed: 43, ..cfg }, None).unwrap();
    assert_ne!(a.x, d.x);
}

#[test]
fn cancel_and_bad_input() {
    let flag = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(true));
    let r = minimize(&Rosenbrock { n: 2 }, &PsoConfig::default(), Some(&flag)).unwrap();
    assert!(r.cancelled && r.iterations == 0 && r.f.is_finite());
    let bad = Sphere {
        centre: vec![0.0],
        xl: vec![1.0],
        xu: vec![0.0],
    };
    assert!(minimize(&bad, &PsoConfig::default(), None).is_err());
}
