//! Dynamics: energy conservation, inverse/forward consistency, gravity as the gradient of the
//! potential, and the torque figure of docs/model.md 2.3 along the paper's trajectory.

use delta::nalgebra::Vector3;
use delta::{Dynamics, Kinematics, PaperTrajectory, Plant, PlantState, RobotParams};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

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
fn inverse_then_forward_dynamics_round_trip() {
    let dynamics = Dynamics::default();
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let mut worst = 0.0f64;
    for _ in 0..1000 {
        let q = random_regular_q(&mut rng, &dynamics.kinematics);
        let qd = Vector3::from_fn(|_, _| rng.random_range(-3.0..3.0));
        let qdd = Vector3::from_fn(|_, _| rng.random_range(-50.0..50.0));
        let tau = dynamics.inverse_dynamics(&q, &qd, &qdd).unwrap();
        let back = dynamics.forward_dynamics(&q, &qd, &tau).unwrap();
        worst = worst.max((back - qdd).amax());
    }
    println!("max |FD(ID(qdd)) - qdd| = {worst:e} rad/s^2");
    assert!(worst < 1e-10, "worst {worst:e}");
}

#[test]
fn gravity_is_gradient_of_potential_and_a_is_spd() {
    let dynamics = Dynamics::default();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let e = 1e-6;
    for _ in 0..100 {
        let q = random_regular_q(&mut rng, &dynamics.kinematics);
        let t = dynamics.terms(&q, &Vector3::zeros()).unwrap();
        let grad = Vector3::from_fn(|k, _| {
            let mut dq = Vector3::zeros();
            dq[k] = e;
            (dynamics.potential_energy(&(q + dq)).unwrap()
                - dynamics.potential_energy(&(q - dq)).unwrap())
                / (2.0 * e)
        });
        assert!((grad - t.tg).amax() < 1e-7, "{grad} vs {}", t.tg);
        assert!((t.a - t.a.transpose()).amax() < 1e-15);
        let ev = t.a.symmetric_eigenvalues();
        assert!(ev.min() >= dynamics.i_l * (1.0 - 1e-12), "{ev}");
        // at rest there is no Coriolis/centripetal term and no friction
        assert_eq!(t.tcc_qd, Vector3::zeros());
        assert_eq!(t.friction, Vector3::zeros());
    }
}

#[test]
fn friction_law() {
    let mut p = RobotParams::default();
    let d = Dynamics::new(&p);
    let f = d.friction(&Vector3::new(0.0, 0.01, -1.0));
    assert_eq!(f[0], 0.0);
    assert!((f[1] - (0.25 * 0.01 + 0.45 * 1f64.tanh())).abs() < 1e-15);
    assert!((f[2] - (-0.25 - 0.45 * 100f64.tanh())).abs() < 1e-15);
    p.eps_sgn = 0.0;
    let f = Dynamics::new(&p).friction(&Vector3::new(0.0, 1e-9, -1e-9));
    assert_eq!(f[0], 0.0);
    assert!((f[1] - (0.45 + 0.25e-9)).abs() < 1e-15);
    assert!((f[2] + (0.45 + 0.25e-9)).abs() < 1e-15);
}

/// Energy drift over 1 s with friction off and the conservative torque
/// `tau = tau0 - k (q - q0)` (potential `-tau0 . q + k/2 |q - q0|^2`), evaluated at every RK4
/// stage through [`Plant::integrate`] (the same integrator as `do_step`).
fn energy_drift(dt: f64) -> (f64, f64) {
    let params = RobotParams {
        fv: 0.0,
        fc: 0.0,
        ..RobotParams::default()
    };
    let plant = Plant {
        params,
        ..Plant::default()
    };
    let dynamics = plant.dynamics();
    let q0 = Vector3::from(plant.state.q);
    let tau0 = dynamics.terms(&q0, &Vector3::zeros()).unwrap().tg;
    let k = 200.0;
    let torque = |q: &Vector3<f64>, _qd: &Vector3<f64>| tau0 - (q - q0) * k;
    let energy = |s: &PlantState| {
        let q = Vector3::from(s.q);
        dynamics.energy(&q, &Vector3::from(s.qd)).unwrap() - tau0.dot(&q)
            + 0.5 * k * (q - q0).norm_squared()
    };
    let mut s = PlantState {
        q: plant.state.q,
        qd: [3.0, -2.0, 1.0],
    };
    let e0 = energy(&s);
    let n = (1.0 / dt).round() as u64;
    let mut drift = 0.0f64;
    for _ in 0..n {
        s = plant.integrate(&s, dt, 1, torque).unwrap();
        drift = drift.max((energy(&s) - e0).abs());
    }
    (drift, e0)
}

#[test]
fn energy_is_conserved_without_friction() {
    let (d1, e0) = energy_drift(1e-3);
    let (d2, _) = energy_drift(5e-4);
    let ratio = d1 / d2;
    println!(
        "E0 = {e0:.6} J; max |E - E0| over 1 s: {d1:.3e} J at 1 ms, {d2:.3e} J at 0.5 ms, ratio {ratio:.2}"
    );
    // The tolerance comes from RK4's truncation error, not from a guess: a modelling error
    // (a wrong A, Tcc or Tg) would leave an O(1) drift that does not shrink with the step,
    // while RK4's global error is O(h^4) and, for nearly harmonic motion, its energy error is
    // O(h^5) (|R(iy)|^2 = 1 - y^6/72 + ... per step). So halving the step must shrink the
    // drift by 2^4 to 2^5 (measured ~29), and the drift at the default 1 ms step is then
    // bounded by the measured 8.5e-9 J with a 10x margin (1e-8 of the ~1 J of motion).
    assert!((14.0..=40.0).contains(&ratio), "ratio {ratio}");
    assert!(d1 < 1e-7, "drift {d1:e} J");
}

#[test]
fn energy_balance_with_held_torque_in_do_step() {
    // A constant torque is conservative too (potential -tau0 . q): do_step itself conserves.
    let params = RobotParams {
        fv: 0.0,
        fc: 0.0,
        ..RobotParams::default()
    };
    let mut plant = Plant {
        params,
        state: PlantState {
            qd: [0.5, 0.0, -0.5],
            ..PlantState::default()
        },
        ..Plant::default()
    };
    let dynamics = plant.dynamics();
    let tau0 = dynamics
        .terms(&Vector3::from(plant.state.q), &Vector3::zeros())
        .unwrap()
        .tg
        + Vector3::new(0.3, -0.2, 0.1);
    let energy = |p: &Plant| p.energy().unwrap() - tau0.dot(&Vector3::from(p.state.q));
    let e0 = energy(&plant);
    let mut drift = 0.0f64;
    for _ in 0..1000 {
        plant.do_step([tau0.x, tau0.y, tau0.z], 1e-3).unwrap();
        drift = drift.max((energy(&plant) - e0).abs());
    }
    println!("do_step drift over 1 s: {drift:.3e} J");
    assert!(drift < 1e-7);
}

#[test]
fn trajectory_torque_matches_the_model() {
    // docs/model.md 2.3: perfect tracking of Eq. 16, samples t_k = k 1e-3, mean over k = 0..3999.
    let dynamics = Dynamics::default();
    let tr = PaperTrajectory::default();
    let mut sum = [0.0f64; 3];
    let mut samples = 0;
    let mut sign_changes = 0;
    let mut previous = [0.0f64; 3];
    for (k, t) in tr.sample_times(1e-3).enumerate() {
        samples += 1;
        let r = tr.joint_reference(&dynamics.kinematics, t).unwrap();
        let tau = dynamics.inverse_dynamics(&r.q, &r.qd, &r.qdd).unwrap();
        if k < delta::trajectory::N_STEPS {
            for i in 0..3 {
                sum[i] += tau[i].abs();
                if k > 0 && tau[i] * previous[i] <= 0.0 {
                    sign_changes += 1;
                }
                previous[i] = tau[i];
            }
        }
    }
    assert_eq!(samples, 4001);
    let mean: Vec<f64> = sum.iter().map(|s| s / 4000.0).collect();
    let f2: f64 = mean.iter().sum();
    println!("mean |tau| per joint = {mean:?} N m, summed = {f2:.6} N m");
    assert!((f2 - 11.47).abs() / 11.47 < 0.01, "f2 = {f2}");
    assert_eq!(
        sign_changes, 0,
        "torque changes sign (docs/model.md 3.2: it never does)"
    );
}

#[test]
fn joint_reference_is_consistent() {
    // qd_ref and qdd_ref are the time derivatives of q_ref (central differences).
    let kin = Kinematics::default();
    let tr = PaperTrajectory::default();
    let h = 1e-5;
    for k in 0..40 {
        let t = 0.1 * k as f64 + 0.013;
        let r = tr.joint_reference(&kin, t).unwrap();
        let (a, b) = (
            tr.joint_reference(&kin, t - h).unwrap(),
            tr.joint_reference(&kin, t + h).unwrap(),
        );
        assert!(((b.q - a.q) / (2.0 * h) - r.qd).amax() < 1e-8);
        assert!(((b.qd - a.qd) / (2.0 * h) - r.qdd).amax() < 1e-6);
        let p = tr.platform_reference(t);
        let pa = tr.platform_reference(t - h);
        let pb = tr.platform_reference(t + h);
        assert!(((pb.x - pa.x) / (2.0 * h) - p.xd).amax() < 1e-9);
        assert!(((pb.xd - pa.xd) / (2.0 * h) - p.xdd).amax() < 1e-8);
    }
    let start = tr.position(0.0);
    assert!(start.metric_distance(&Vector3::new(0.0, 0.0, -0.6769)) < 1e-16);
    assert!(tr.position(4.0).metric_distance(&start) < 1e-15);
}
