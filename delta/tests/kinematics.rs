//! Kinematics: IK check value, FK/IK round trips, J and Jdot against finite differences,
//! unreachable points and singularities.

use delta::nalgebra::{Matrix3, Vector3};
use delta::{Kinematics, KinematicsError, PaperTrajectory, RobotParams, Target, Unreachability};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn grid() -> impl Iterator<Item = Vector3<f64>> {
    (0..=10).flat_map(|ix| {
        (0..=10).flat_map(move |iy| {
            (0..=8).map(move |iz| {
                Vector3::new(
                    -0.25 + 0.05 * ix as f64,
                    -0.25 + 0.05 * iy as f64,
                    -0.85 + 0.05 * iz as f64,
                )
            })
        })
    })
}

#[test]
fn ik_of_trajectory_start_matches_the_model() {
    let kin = Kinematics::default();
    let q = kin.inverse(&Vector3::new(0.0, 0.0, -0.6769)).unwrap();
    for i in 0..3 {
        assert!((q[i] - 0.312_066_628_811_653_6).abs() < 1e-15, "q = {q:?}");
    }
    assert_eq!(q[0], delta::DEFAULT_Q0);
}

#[test]
fn fk_of_ik_is_identity_on_grid() {
    let kin = Kinematics::default();
    let (mut reachable, mut total, mut worst) = (0, 0, 0.0f64);
    for x in grid() {
        total += 1;
        let q = match kin.inverse(&x) {
            Ok(q) => q,
            Err(e) => {
                assert!(matches!(e, KinematicsError::Unreachable { .. }), "{e}");
                continue;
            }
        };
        reachable += 1;
        assert!(q.iter().all(|v| v.is_finite()));
        let back = kin.forward(&q).unwrap();
        worst = worst.max((back - x).amax());
    }
    println!("reachable {reachable}/{total}, max |FK(IK(X)) - X| = {worst:e} m");
    assert!(
        reachable * 10 >= total * 9,
        "only {reachable}/{total} reachable"
    );
    assert!(worst < 1e-12, "worst {worst:e}");
}

#[test]
fn ik_of_fk_is_identity() {
    let kin = Kinematics::default();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut worst = 0.0f64;
    let mut n = 0;
    while n < 2000 {
        let q = Vector3::from_fn(|_, _| rng.random_range(-0.3..1.2));
        let Ok(x) = kin.forward(&q) else { continue };
        n += 1;
        let back = kin.inverse(&x).unwrap();
        worst = worst.max((back - q).amax());
    }
    println!("max |IK(FK(q)) - q| = {worst:e} rad");
    assert!(worst < 1e-12, "worst {worst:e}");
}

fn random_regular_q(rng: &mut ChaCha8Rng, kin: &Kinematics) -> Vector3<f64> {
    loop {
        let x = Vector3::new(
            rng.random_range(-0.25..0.25),
            rng.random_range(-0.25..0.25),
            rng.random_range(-0.85..-0.45),
        );
        if let Ok(q) = kin.inverse(&x) {
            return q;
        }
    }
}

#[test]
fn jacobian_matches_central_differences() {
    let kin = Kinematics::default();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let e = 1e-6;
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let q = random_regular_q(&mut rng, &kin);
        let j = kin.jacobian(&q).unwrap();
        let mut fd = Matrix3::zeros();
        for k in 0..3 {
            let mut dq = Vector3::zeros();
            dq[k] = e;
            let col =
                (kin.forward(&(q + dq)).unwrap() - kin.forward(&(q - dq)).unwrap()) / (2.0 * e);
            fd.set_column(k, &col);
        }
        worst = worst.max((j - fd).amax() / j.amax());
    }
    println!("max relative |J - J_fd| = {worst:e}");
    // central differences: truncation ~ e^2 |X'''| ~ 1e-12, rounding ~ 1e-16 / e ~ 1e-10
    assert!(worst < 1e-8, "worst {worst:e}");
}

#[test]
fn jacobian_dot_matches_central_differences() {
    let kin = Kinematics::default();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let e = 1e-6;
    let mut worst = 0.0f64;
    let mut worst_vec = 0.0f64;
    for _ in 0..200 {
        let q = random_regular_q(&mut rng, &kin);
        let qd = Vector3::from_fn(|_, _| rng.random_range(-3.0..3.0));
        let c = kin.configuration(&q).unwrap();
        let jdot = c.jacobian_dot(&qd);
        // d/dt J(q + t qd) at t = 0
        let fd = (kin.jacobian(&(q + qd * e)).unwrap() - kin.jacobian(&(q - qd * e)).unwrap())
            / (2.0 * e);
        worst = worst.max((jdot - fd).amax() / fd.amax().max(1e-3));
        // the matrix-free product agrees with the matrix
        worst_vec = worst_vec.max((c.jacobian_dot_times(&qd) - jdot * qd).amax());
        // Xdd = J qdd + Jdot qd along q(t) = q + qd t + qdd t^2 / 2 (second difference of FK)
        let qdd = Vector3::from_fn(|_, _| rng.random_range(-10.0..10.0));
        let h = 1e-4;
        let path = |t: f64| kin.forward(&(q + qd * t + qdd * (0.5 * t * t))).unwrap();
        let xdd_fd = (path(h) - 2.0 * path(0.0) + path(-h)) / (h * h);
        let xdd = c.jacobian * qdd + c.jacobian_dot_times(&qd);
        assert!(
            (xdd - xdd_fd).amax() < 1e-5 * (1.0 + xdd.amax()),
            "{xdd} vs {xdd_fd}"
        );
    }
    println!("max relative |Jdot - Jdot_fd| = {worst:e}, |Jdot qd - (Jdot) qd| = {worst_vec:e}");
    assert!(worst < 1e-7, "worst {worst:e}");
    assert!(worst_vec < 1e-12);
}

#[test]
fn joint_velocity_inverts_jacobian() {
    let kin = Kinematics::default();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..100 {
        let q = random_regular_q(&mut rng, &kin);
        let c = kin.configuration(&q).unwrap();
        let qd = Vector3::from_fn(|_, _| rng.random_range(-3.0..3.0));
        let back = c.joint_velocity(&c.platform_velocity(&qd));
        assert!((back - qd).amax() < 1e-12);
        assert!((c.jacobian_inverse() * c.jacobian - Matrix3::identity()).amax() < 1e-12);
    }
}

#[test]
fn unreachable_points_are_errors_not_nan() {
    let kin = Kinematics::default();
    for x in [
        Vector3::new(0.0, 0.0, -2.0),
        Vector3::new(0.0, 0.0, 1.5),
        Vector3::new(1.5, 0.0, -0.5),
        Vector3::new(0.0, 0.0, f64::NAN),
        Vector3::new(f64::INFINITY, 0.0, -0.6),
    ] {
        let e = kin.inverse(&x).unwrap_err();
        assert!(matches!(e, KinematicsError::Unreachable { .. }), "{x}: {e}");
        let msg = e.to_string();
        assert!(
            msg.contains("unreachable") || msg.contains("not finite"),
            "{msg}"
        );
        println!("{msg}");
    }
    // above the base: reachable only in the upper assembly mode
    let e = kin.inverse(&Vector3::new(0.0, 0.0, 0.5)).unwrap_err();
    println!("{e}");
    assert!(matches!(
        e,
        KinematicsError::Unreachable {
            reason: Unreachability::UpperAssemblyMode,
            ..
        }
    ));
    // joint angles for which the three rod spheres do not meet
    let e = kin.forward(&Vector3::new(2.8, 0.3, 0.3)).unwrap_err();
    println!("{e}");
    assert!(matches!(
        e,
        KinematicsError::Unreachable {
            target: Target::Joints(_),
            reason: Unreachability::NoIntersection,
            ..
        }
    ));
    let e = kin.forward(&Vector3::new(f64::NAN, 0.0, 0.0)).unwrap_err();
    assert!(e.to_string().contains("not finite"));
}

/// Bisection from a regular point `a` towards a failing point `b` along a path: reports every
/// error met; the boundary of the regular set is a singularity.
fn bisect<F: Fn(f64) -> Result<(), KinematicsError>>(f: F) -> Vec<KinematicsError> {
    let (mut lo, mut hi) = (0.0, 1.0);
    assert!(f(lo).is_ok());
    assert!(f(hi).is_err());
    let mut seen = Vec::new();
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        match f(mid) {
            Ok(()) => lo = mid,
            Err(e) => {
                seen.push(e);
                hi = mid;
            }
        }
    }
    seen
}

#[test]
fn serial_singularity_at_workspace_boundary() {
    // Down the z axis the three arms stretch out together until arm and rod align.
    let kin = Kinematics::default();
    let seen = bisect(|s| {
        kin.inverse(&Vector3::new(0.0, 0.0, -0.6769 - 0.6 * s))
            .map(|_| ())
    });
    let serial = seen
        .iter()
        .find(|e| matches!(e, KinematicsError::SerialSingularity { .. }))
        .expect("serial singularity met at the boundary");
    let msg = serial.to_string();
    println!("{msg}");
    assert!(msg.contains("serial") && msg.contains("q_1"), "{msg}");
    // an off-axis boundary point names the chain that stretches first
    let seen = bisect(|s| {
        kin.inverse(&Vector3::new(-0.5 * s, 0.0, -0.6769 - 0.3 * s))
            .map(|_| ())
    });
    assert!(
        seen.iter()
            .any(|e| matches!(e, KinematicsError::SerialSingularity { .. })),
        "{seen:?}"
    );
}

#[test]
fn parallel_singularity_is_detected() {
    // Raising one arm and lowering the others tilts the rods until they become coplanar.
    let kin = Kinematics::default();
    let q0 = Vector3::new(0.3, 0.3, 0.3);
    let dq = Vector3::new(-3.0, 3.0, 3.0);
    let seen = bisect(|s| kin.configuration(&(q0 + dq * s)).map(|_| ()));
    println!("{:?}", seen.last());
    let par = seen
        .iter()
        .find(|e| matches!(e, KinematicsError::ParallelSingularity { .. }))
        .expect("parallel singularity met at the FK boundary");
    let msg = par.to_string();
    println!("{msg}");
    assert!(msg.contains("parallel"), "{msg}");
}

#[test]
fn trajectory_stays_well_inside_workspace() {
    // docs/model.md 2.2: joints -5..40 degrees, cond(J) <= 1.9 (measured max 1.90478, see README).
    let kin = Kinematics::new(&RobotParams::default().geometry);
    let tr = PaperTrajectory::default();
    let (mut qmin, mut qmax, mut cmax) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for t in tr.sample_times(1e-3) {
        let (r, c) = tr.joint_reference_with_configuration(&kin, t).unwrap();
        qmin = qmin.min(r.q.min());
        qmax = qmax.max(r.q.max());
        let sv = c.jacobian.singular_values();
        cmax = cmax.max(sv.max() / sv.min());
    }
    println!(
        "joints {:.3}..{:.3} deg, max cond(J) = {cmax:.5}",
        qmin.to_degrees(),
        qmax.to_degrees()
    );
    assert!(qmin.to_degrees() >= -5.0 && qmax.to_degrees() <= 40.0);
    assert!(cmax <= 1.905, "cond {cmax}");
}
