//! Problems without a feasible point, and problems that fail: no panic, no NaN.

use optim::nsga2::{Nsga2, Nsga2Config};
use optim::problem::{FAILED_VIOLATION, evaluate_batch};
use optim::{Evaluation, Problem};

/// `g = 1 + (x - 0.3)^2 > 0` everywhere: nothing is feasible; least violation at x = 0.3.
struct Never;
impl Problem for Never {
    fn n_var(&self) -> usize {
        2
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0; 2], vec![1.0; 2])
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn n_constr(&self) -> usize {
        1
    }
    fn evaluate(&self, x: &[f64]) -> Evaluation {
        Evaluation::constrained(
            vec![x[0], 1.0 - x[0]],
            vec![1.0 + (x[0] - 0.3).powi(2) + (x[1] - 0.3).powi(2)],
        )
    }
}

/// Fails (NaN, infinity, wrong length) in parts of the box, like a diverging simulation.
struct Flaky;
impl Problem for Flaky {
    fn n_var(&self) -> usize {
        3
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0; 3], vec![1.0; 3])
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn n_constr(&self) -> usize {
        1
    }
    fn evaluate(&self, x: &[f64]) -> Evaluation {
        if x[2] > 0.8 {
            Evaluation::failed(2, 1)
        } else if x[2] > 0.6 {
            Evaluation::constrained(vec![f64::INFINITY, 0.0], vec![-1.0])
        } else if x[2] > 0.5 {
            Evaluation::new(vec![1.0])
        } else {
            Evaluation::constrained(vec![x[0] + x[2], 1.0 - x[0] + x[1]], vec![x[1] - 0.5])
        }
    }
}

#[test]
fn no_feasible_point_gives_empty_front_and_least_infeasible() {
    let r = Nsga2::new(
        &Never,
        Nsga2Config {
            pop_size: 20,
            n_gen: 40,
            hv_reference: Some(vec![2.0, 2.0]),
            ..Default::default()
        },
    )
    .unwrap()
    .run()
    .unwrap();
    assert!(r.front.is_empty());
    let li = r.least_infeasible.expect("least-infeasible point");
    assert!(li.cv > 1.0 && li.cv < 1.001, "{li:?}");
    assert!(
        (li.x[0] - 0.3).abs() < 0.05 && (li.x[1] - 0.3).abs() < 0.05,
        "{li:?}"
    );
    assert!(r.state.hv_history.iter().all(|&h| h == 0.0));
}

#[test]
fn failures_never_become_nan() {
    let r = Nsga2::new(
        &Flaky,
        Nsga2Config {
            pop_size: 40,
            n_gen: 30,
            ..Default::default()
        },
    )
    .unwrap()
    .run()
    .unwrap();
    for i in &r.state.population {
        assert!(
            i.f.iter().chain(&i.g).chain([&i.cv]).all(|v| v.is_finite()),
            "{i:?}"
        );
    }
    assert!(!r.front.is_empty());
    assert!(r.front.iter().all(|i| i.x[2] <= 0.5 && i.cv == 0.0));
    // the failed points are infeasible with a large violation
    let xs = vec![
        vec![0.1, 0.1, 0.9],
        vec![0.1, 0.1, 0.7],
        vec![0.1, 0.1, 0.55],
        vec![0.1, 0.1, 0.1],
    ];
    let e = evaluate_batch(&Flaky, xs, true);
    assert!(e[..3].iter().all(|i| i.cv >= FAILED_VIOLATION));
    assert_eq!(e[3].cv, 0.0);
}

#[test]
fn bad_configuration_is_an_error_not_a_panic() {
    let bad = [
        Nsga2Config {
            pop_size: 1,
            ..Default::default()
        },
        Nsga2Config {
            n_gen: 0,
            ..Default::default()
        },
        Nsga2Config {
            hv_reference: Some(vec![1.0]),
            ..Default::default()
        },
        Nsga2Config {
            n_offspring: Some(0),
            ..Default::default()
        },
    ];
    for c in bad {
        assert!(Nsga2::new(&Never, c).is_err());
    }
}
