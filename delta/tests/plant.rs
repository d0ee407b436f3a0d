//! The simulation core: h_max accuracy, sub-step count, determinism, errors without NaN.

use delta::nalgebra::Vector3;
use delta::{
    DEFAULT_H_MAX, EndStops, Kinematics, PaperTrajectory, Plant, PlantError, PlantState,
    RobotParams, sub_steps,
};

/// 1 s of a gravity-compensating torque plus a 1 N m, 1 Hz sinusoid per joint (phases 0, 120,
/// 240 degrees), computed from the state at each 1 ms communication step and held over it.
fn run(h_max: f64) -> Vec<PlantState> {
    let mut plant = Plant {
        h_max,
        ..Plant::default()
    };
    let dynamics = plant.dynamics();
    let mut out = vec![plant.state];
    for k in 0..1000 {
        let t = k as f64 * 1e-3;
        let c = dynamics
            .kinematics
            .configuration(&Vector3::from(plant.state.q))
            .unwrap();
        let g = dynamics.gravity(&c);
        let tau = Vector3::from_fn(|i, _| {
            g[i] + (std::f64::consts::TAU * t + i as f64 * std::f64::consts::TAU / 3.0).sin()
        });
        plant.do_step([tau.x, tau.y, tau.z], 1e-3).unwrap();
        out.push(plant.state);
    }
    out
}

fn max_dev(a: &[PlantState], b: &[PlantState]) -> (f64, f64) {
    let (mut dq, mut dqd) = (0.0f64, 0.0f64);
    for (x, y) in a.iter().zip(b) {
        for i in 0..3 {
            dq = dq.max((x.q[i] - y.q[i]).abs());
            dqd = dqd.max((x.qd[i] - y.qd[i]).abs());
        }
    }
    (dq, dqd)
}

/// The same with the default baseline PID of docs/model.md 1.6 (Kp 2000, Kd 60, Ki 0) tracking
/// Eq. 16 from rest: a stiff sampled loop, whose 1 ms zero-order hold dominates the closed-loop
/// dynamics.
fn run_pid(h_max: f64) -> Vec<PlantState> {
    let kin = Kinematics::default();
    let tr = PaperTrajectory::default();
    let mut plant = Plant {
        h_max,
        ..Plant::default()
    };
    let mut out = vec![plant.state];
    for k in 0..1000 {
        let r = tr.joint_reference(&kin, k as f64 * 1e-3).unwrap();
        let (q, qd) = (Vector3::from(plant.state.q), Vector3::from(plant.state.qd));
        let tau = (r.q - q) * 2000.0 + (r.qd - qd) * 60.0;
        plant.do_step([tau.x, tau.y, tau.z], 1e-3).unwrap();
        out.push(plant.state);
    }
    out
}

/// The reference is RK4 at 1 us (release builds); unoptimised test builds use 10 us, whose own
/// error (~1e-17 rad by the h^4 law, 1e-4 of the 1 ms error) is as negligible and which runs
/// 10x faster.
fn h_ref() -> f64 {
    if cfg!(debug_assertions) { 1e-5 } else { 1e-6 }
}

#[test]
fn default_h_max_accuracy() {
    let reference = run(h_ref());
    let start = vec![PlantState::default(); reference.len()];
    let moved = max_dev(&reference, &start).0;
    let mut last = f64::NAN;
    for h_max in [1e-3, 5e-4, 2.5e-4] {
        let (dq, dqd) = max_dev(&run(h_max), &reference);
        println!(
            "gravity + sinusoid, h_max = {h_max:e} s: max |q - q_ref| = {dq:.3e} rad, \
             max |qd - qd_ref| = {dqd:.3e} rad/s (motion {moved:.3} rad)"
        );
        if h_max == DEFAULT_H_MAX {
            assert!(dq < 1e-8 && dqd < 1e-6, "{dq:e} {dqd:e}");
        }
        if last.is_finite() {
            let ratio = last / dq;
            assert!(
                ratio > 10.0,
                "fourth-order convergence expected, ratio {ratio}"
            );
        }
        last = dq;
    }
    assert!(moved > 0.01, "the test must move the robot");
}

#[test]
fn default_h_max_accuracy_stiff_pid_loop() {
    let reference = run_pid(h_ref());
    for h_max in [1e-3, 5e-4] {
        let (dq, dqd) = max_dev(&run_pid(h_max), &reference);
        println!(
            "PID 2000/60 loop, h_max = {h_max:e} s: max |q - q_ref| = {dq:.3e} rad, \
             max |qd - qd_ref| = {dqd:.3e} rad/s"
        );
        if h_max == DEFAULT_H_MAX {
            assert!(dq < 1e-5 && dqd < 1e-3, "{dq:e} {dqd:e}");
        }
    }
}

#[test]
fn sub_step_count() {
    assert_eq!(sub_steps(1e-3, 1e-3).unwrap(), 1);
    assert_eq!(sub_steps(1e-3, 5e-4).unwrap(), 2);
    assert_eq!(sub_steps(1e-3, 3e-4).unwrap(), 4);
    assert_eq!(sub_steps(1e-3 * (1.0 + 1e-14), 1e-3).unwrap(), 1);
    assert_eq!(sub_steps(1e-3, 1e-6).unwrap(), 1000);
    assert_eq!(sub_steps(1e-9, 1e-3).unwrap(), 1);
    assert_eq!(sub_steps(0.0, 1e-3).unwrap(), 0);
    assert!(sub_steps(-1e-3, 1e-3).is_err());
    assert!(sub_steps(1e-3, 0.0).is_err());
    assert!(sub_steps(f64::NAN, 1e-3).is_err());
    assert!(sub_steps(1e-3, f64::INFINITY).is_err());
}

#[test]
fn one_long_step_equals_sub_steps() {
    let tau = [3.0, 2.0, 2.5];
    let mut a = Plant::default();
    let mut b = Plant::default();
    a.do_step(tau, 2e-3).unwrap();
    b.do_step(tau, 1e-3).unwrap();
    b.do_step(tau, 1e-3).unwrap();
    assert_eq!(a.state, b.state, "bitwise deterministic");
}

#[test]
fn derivatives_are_forward_dynamics() {
    let plant = Plant::default();
    let s = PlantState {
        qd: [0.1, -0.2, 0.3],
        ..plant.state
    };
    let tau = [4.0, 3.0, 3.5];
    let d = plant.derivatives(&s, tau).unwrap();
    let qdd = plant
        .dynamics()
        .forward_dynamics(
            &Vector3::from(s.q),
            &Vector3::from(s.qd),
            &Vector3::from(tau),
        )
        .unwrap();
    assert_eq!(&d[..3], &s.qd[..]);
    assert_eq!(&d[3..], qdd.as_slice());
    assert_eq!(PlantState::from_array(s.to_array()), s);
}

#[test]
fn leaving_the_workspace_is_an_error_and_keeps_the_state() {
    // Without end stops, large torques drive the arms down until they stretch out (serial
    // singularity) or the spheres no longer meet; it must end in an error, never NaN. (With
    // the stops, 200 N m only presses the arms into them: tests/stops.rs.)
    let mut plant = Plant {
        stops: EndStops::none(),
        ..Plant::default()
    };
    let before = plant.clone();
    let mut err = None;
    for _ in 0..10_000 {
        let keep = plant.state;
        match plant.do_step([200.0, 200.0, 200.0], 1e-3) {
            Ok(()) => {
                assert!(
                    plant
                        .state
                        .q
                        .iter()
                        .chain(&plant.state.qd)
                        .all(|v| v.is_finite())
                );
                let x = plant.platform_position().unwrap();
                assert!(x.iter().all(|v| v.is_finite()));
            }
            Err(e) => {
                assert_eq!(plant.state, keep, "state unchanged on error");
                err = Some(e);
                break;
            }
        }
    }
    let e = err.expect("the robot must leave the workspace");
    println!("{e}");
    assert!(matches!(e, PlantError::Kinematics { .. }));
    assert!(e.to_string().contains("workspace"));
    // non-finite inputs
    let mut p = before.clone();
    assert!(matches!(
        p.do_step([f64::NAN, 0.0, 0.0], 1e-3),
        Err(PlantError::NonFinite { what: "tau" })
    ));
    assert_eq!(p, before);
    assert!(p.do_step([0.0; 3], -1.0).is_err());
    p.h_max = 0.0;
    assert!(matches!(
        p.do_step([0.0; 3], 1e-3),
        Err(PlantError::InvalidStepBound { .. })
    ));
    // an invalid state is reported by derivatives and platform_position, without NaN
    let bad = PlantState::at_rest([2.8, 0.3, 0.3]);
    assert!(before.derivatives(&bad, [0.0; 3]).is_err());
    let p = Plant {
        state: bad,
        ..Plant::default()
    };
    assert!(p.platform_position().is_err());
    assert!(Plant::new(RobotParams::default(), bad, 1e-3).is_err());
}

#[test]
fn constructors() {
    let p = Plant::new(RobotParams::default(), PlantState::default(), DEFAULT_H_MAX).unwrap();
    assert_eq!(p, Plant::default());
    let x = p.platform_position().unwrap();
    assert!((x[0]).abs() < 1e-14 && x[1].abs() < 1e-14 && (x[2] + 0.6769).abs() < 1e-14);
    let s = Plant::state_at_rest_at(&RobotParams::default(), [0.0, 0.0, -0.6769]).unwrap();
    assert_eq!(s, PlantState::default());
    let bad = RobotParams {
        m_arm: -1.0,
        ..RobotParams::default()
    };
    let e = Plant::new(bad, PlantState::default(), 1e-3).unwrap_err();
    assert!(e.to_string().contains("m_arm"));
    assert!(Plant::new(RobotParams::default(), PlantState::default(), -1.0).is_err());
}

#[test]
fn state_serialises() {
    let s = PlantState {
        q: [0.1, 0.2, 0.3],
        qd: [-1.0, 0.5, 1e-300],
    };
    let bytes = postcard::to_allocvec(&s).unwrap();
    let back: PlantState = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(back, s);
    let p = Plant::default();
    let back: Plant = postcard::from_bytes(&postcard::to_allocvec(&p).unwrap()).unwrap();
    assert_eq!(back, p);
}

#[test]
fn tracking_the_paper_trajectory_with_ideal_torque() {
    // Feed-forward inverse dynamics plus a PD: the simulated robot follows Eq. 16 once the
    // start-up transient (the robot starts at rest, the reference does not) has decayed.
    let kin = Kinematics::default();
    let tr = PaperTrajectory::default();
    let mut plant = Plant::default();
    let dynamics = plant.dynamics();
    let mut worst = 0.0f64;
    for k in 0..4000 {
        let t = k as f64 * 1e-3;
        let r = tr.joint_reference(&kin, t).unwrap();
        let (q, qd) = (Vector3::from(plant.state.q), Vector3::from(plant.state.qd));
        if t >= 1.0 {
            worst = worst.max((r.q - q).amax());
        }
        let tau = dynamics.inverse_dynamics(&r.q, &r.qd, &r.qdd).unwrap()
            + (r.q - q) * 400.0
            + (r.qd - qd) * 10.0;
        plant.do_step([tau.x, tau.y, tau.z], 1e-3).unwrap();
    }
    println!("max tracking error with feed-forward after 1 s: {worst:.3e} rad");
    assert!(worst < 1e-4);
}

#[test]
fn every_step_does_bounded_work_and_says_which_bound_it_refuses() {
    // Bounded by count, not by a clock: the times are printed, not asserted.
    use std::time::Instant;
    let start = Instant::now();
    // h_max below the floor: refused by the constructor and by a step, naming the floor.
    let e = Plant::new(RobotParams::default(), PlantState::default(), 1e-9).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("h_max = 1e-9 s") && text.contains("1e-6"),
        "{text}"
    );
    let mut p = Plant {
        h_max: 1e-300,
        ..Plant::default()
    };
    let before = p.clone();
    let text = p.do_step([0.0; 3], 1e-3).unwrap_err().to_string();
    assert!(text.contains("h_max = 1e-300 s"), "short numbers: {text}");
    assert!(text.len() < 200, "{text}");
    assert_eq!(p, before);
    // A communication step that would need more than MAX_SUB_STEPS sub-steps.
    let mut p = Plant::default();
    let text = p.do_step([0.0; 3], 1e4).unwrap_err().to_string();
    assert!(
        text.contains("h = 10000.0 s")
            && text.contains("10000000 RK4 sub-steps")
            && text.contains(&delta::MAX_SUB_STEPS.to_string()),
        "{text}"
    );
    assert_eq!(p, Plant::default());
    // The largest allowed step at the floor is still quick.
    let mut p = Plant {
        h_max: delta::H_MAX_FLOOR,
        ..Plant::default()
    };
    let h = delta::H_MAX_FLOOR * delta::MAX_SUB_STEPS as f64;
    let t = Instant::now();
    p.do_step([0.0; 3], h).unwrap();
    let one_call = t.elapsed();
    assert!(p.do_step([0.0; 3], h * 1.01).is_err());
    eprintln!(
        "largest step at the floor ({h} s in 100,000 sub-steps): {one_call:?}; the whole test \
         {:?}",
        start.elapsed()
    );
}
