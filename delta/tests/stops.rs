//! Joint end stops: the stop torque law, the unpowered robot at rest on its stops, bounded
//! torques that never leave the workspace, the closed loop inside the box unchanged, and the
//! validation of the stop parameters.

use delta::nalgebra::Vector3;
use delta::{
    EndStops, Kinematics, PaperTrajectory, ParamError, Plant, PlantError, PlantState, RobotParams,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const DEG: f64 = std::f64::consts::PI / 180.0;

#[test]
fn defaults_are_minus_45_and_85_degrees() {
    let s = EndStops::default();
    assert_eq!(s.q_min, -std::f64::consts::FRAC_PI_4); // -0.7853981633974483
    assert_eq!(s.q_max, 1.4835298641951802);
    assert!((s.q_min - (-45.0f64).to_radians()).abs() < 1e-15);
    assert!((s.q_max - 85.0f64.to_radians()).abs() < 1e-15);
    assert_eq!((s.k_stop, s.d_stop), (1e4, 50.0));
    for name in EndStops::NAMES {
        assert!(s.get(name).is_some(), "{name}");
    }
    assert!(s.validate().is_ok());
    assert_eq!(Plant::default().stops, s);
}

#[test]
fn stop_torque_is_exactly_zero_inside_the_box() {
    let s = EndStops::default();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..100_000 {
        let q = rng.random_range(s.q_min..=s.q_max);
        let qd = rng.random_range(-100.0..100.0);
        assert_eq!(
            s.joint_torque(q, qd).to_bits(),
            0.0f64.to_bits(),
            "q {q} qd {qd}"
        );
    }
    // on the limits themselves, at any rate
    for qd in [-1e3, -1.0, 0.0, 1.0, 1e3] {
        assert_eq!(s.joint_torque(s.q_max, qd), 0.0);
        assert_eq!(s.joint_torque(s.q_min, qd), 0.0);
    }
    let q = Vector3::new(s.q_min, 0.3, s.q_max);
    assert_eq!(
        s.torque(&q, &Vector3::new(5.0, -5.0, 5.0)),
        Vector3::zeros()
    );
    assert!(s.contains(&[s.q_min, 0.3, s.q_max]));
    assert!(!s.contains(&[s.q_min - 1e-9, 0.3, 0.3]));
}

#[test]
fn stop_torque_pushes_back_and_never_pulls() {
    let s = EndStops::default();
    let (k, d) = (s.k_stop, s.d_stop);
    // above q_max: -k (q - q_max) - d qd, clamped to <= 0
    let q = s.q_max + 0.01;
    assert_eq!(s.joint_torque(q, 0.0), -k * (q - s.q_max));
    assert!(s.joint_torque(q, 0.0) < -99.0);
    assert_eq!(s.joint_torque(q, 2.0), -k * (q - s.q_max) - d * 2.0);
    // moving out of the stop fast: the damper would pull, the clamp gives 0
    assert_eq!(s.joint_torque(q, -3.0), 0.0);
    assert!(s.joint_torque(q, -1.0) < 0.0); // -100 + 50: still pushing
    // below q_min: -k (q - q_min) - d qd, clamped to >= 0
    let q = s.q_min - 0.02;
    assert_eq!(s.joint_torque(q, 0.0), -k * (q - s.q_min));
    assert!(s.joint_torque(q, 0.0) > 199.0);
    assert_eq!(s.joint_torque(q, -1.5), -k * (q - s.q_min) - d * -1.5);
    assert_eq!(s.joint_torque(q, 5.0), 0.0);
    // per joint
    let t = s.torque(
        &Vector3::new(s.q_max + 0.01, 0.3, s.q_min - 0.02),
        &Vector3::zeros(),
    );
    assert!(t.x < 0.0 && t.y == 0.0 && t.z > 0.0, "{t}");
    // switched off
    let off = EndStops::none();
    assert_eq!(off.joint_torque(s.q_max + 0.5, 3.0), 0.0);
    assert_eq!(off.joint_torque(s.q_min - 0.5, -3.0), 0.0);
}

#[test]
fn derivatives_include_the_stop_torque() {
    let plant = Plant::default();
    let state = PlantState {
        q: [plant.stops.q_max + 0.02, 0.3, plant.stops.q_min - 0.01],
        qd: [0.5, 0.0, -0.2],
    };
    let tau = [1.0, 2.0, 3.0];
    let (q, qd) = (Vector3::from(state.q), Vector3::from(state.qd));
    let stop = plant.stops.torque(&q, &qd);
    assert!(stop.x < 0.0 && stop.z > 0.0);
    let want = plant
        .dynamics()
        .forward_dynamics(&q, &qd, &(Vector3::from(tau) + stop))
        .unwrap();
    let d = plant.derivatives(&state, tau).unwrap();
    assert_eq!(&d[3..], want.as_slice());
    let without = Plant {
        stops: EndStops::none(),
        ..plant
    };
    assert_ne!(without.derivatives(&state, tau).unwrap(), d);
}

/// Runs `n` communication steps of 1 ms with the torque of step `k` from `tau(k)`; returns the
/// final state and the largest excursion beyond the stops (rad).
fn run(
    plant: &mut Plant,
    n: usize,
    mut tau: impl FnMut(usize) -> [f64; 3],
) -> Result<f64, (usize, PlantError)> {
    let s = plant.stops;
    let mut beyond = 0.0f64;
    for k in 0..n {
        plant.do_step(tau(k), 1e-3).map_err(|e| (k, e))?;
        for q in plant.state.q {
            beyond = beyond.max(q - s.q_max).max(s.q_min - q);
        }
        assert!(plant.state.qd.iter().all(|v| v.is_finite()));
    }
    Ok(beyond)
}

#[test]
fn unpowered_robot_comes_to_rest_on_its_stops() {
    let mut plant = Plant::default();
    let beyond = run(&mut plant, 4000, |_| [0.0; 3]).unwrap();
    let s = plant.stops;
    let PlantState { q, qd } = plant.state;
    println!(
        "after 4 s without torque: q = {:?} deg (q_max = 85), qd = {qd:?} rad/s, deepest \
         excursion beyond the stop {:.3} deg",
        q.map(|v| v / DEG),
        beyond / DEG
    );
    for i in 0..3 {
        assert!(qd[i].abs() < 1e-2, "qd_{} = {}", i + 1, qd[i]);
        assert!((q[i] - s.q_max).abs() < 3.0 * DEG, "q_{} = {}", i + 1, q[i]);
    }
    // it rests on the stop: pressed slightly into it by gravity, by |Tg| / k_stop
    assert!(q.iter().all(|&v| v > s.q_max), "{q:?}");
    // the stop holds the fall well short of the serial singularity (about 98 deg)
    assert!(beyond < 8.0 * DEG, "{}", beyond / DEG);
    assert!(plant.platform_position().unwrap()[2] < -0.9);
}

#[test]
fn bounded_constant_torques_never_leave_the_workspace() {
    for tau in [
        [100.0, 100.0, 100.0],
        [-100.0, -100.0, -100.0],
        [100.0, -100.0, 100.0],
        [-100.0, 100.0, 100.0],
        [100.0, -100.0, -100.0],
        [0.0, 100.0, -100.0],
    ] {
        let mut plant = Plant::default();
        let beyond = run(&mut plant, 2000, |_| tau)
            .unwrap_or_else(|(k, e)| panic!("tau {tau:?}: step {k}: {e}"));
        println!(
            "tau = {tau:?} N m: q = {:?} deg after 2 s, deepest excursion {:.3} deg",
            plant.state.q.map(|v| v / DEG),
            beyond / DEG
        );
        // pressed into the stops by about |tau| / k_stop = 0.57 deg, never far beyond
        assert!(beyond < 10.0 * DEG, "{tau:?}: {}", beyond / DEG);
        for (i, &t) in tau.iter().enumerate() {
            let q = plant.state.q[i];
            let s = plant.stops;
            if t > 0.0 {
                assert!(q > s.q_max, "tau {tau:?}, q_{} = {q}", i + 1);
            } else if t < 0.0 {
                assert!(q < s.q_min, "tau {tau:?}, q_{} = {q}", i + 1);
            }
        }
    }
}

#[test]
fn random_bounded_torque_never_leaves_the_workspace() {
    let mut rng = ChaCha8Rng::seed_from_u64(2016);
    let mut worst = 0.0f64;
    for run_no in 0..8 {
        let mut plant = Plant::default();
        let mut tau = [0.0; 3];
        let mut hold = 0;
        let beyond = run(&mut plant, 4000, |_| {
            if hold == 0 {
                tau = [(); 3].map(|_| rng.random_range(-100.0..=100.0));
                hold = rng.random_range(1..300);
            }
            hold -= 1;
            tau
        })
        .unwrap_or_else(|(k, e)| panic!("run {run_no}: step {k}: {e}"));
        worst = worst.max(beyond);
    }
    println!(
        "random torques |tau| <= 100 N m: deepest excursion beyond a stop {:.3} deg",
        worst / DEG
    );
    assert!(worst > 0.0, "the test must drive the joints onto the stops");
    assert!(worst < 10.0 * DEG, "{}", worst / DEG);
}

#[test]
fn without_stops_the_unpowered_robot_still_falls_out_of_its_workspace() {
    let mut plant = Plant {
        stops: EndStops::none(),
        ..Plant::default()
    };
    let (k, e) = run(&mut plant, 4000, |_| [0.0; 3]).unwrap_err();
    println!("without stops: step {k}: {e}");
    assert!(matches!(e, PlantError::Kinematics { .. }), "{e}");
    assert!(k > 100 && k < 1000, "{k}");
}

#[test]
fn the_loop_inside_the_box_is_unchanged_bit_for_bit() {
    // A PID loop tracking Eq. 16 (joints -5 .. 40 deg) with and without the stops.
    let kin = Kinematics::default();
    let tr = PaperTrajectory::default();
    let loop_run = |stops: EndStops| {
        let mut plant = Plant {
            stops,
            ..Plant::default()
        };
        let mut states = Vec::with_capacity(4000);
        for k in 0..4000 {
            let r = tr.joint_reference(&kin, k as f64 * 1e-3).unwrap();
            let (q, qd) = (Vector3::from(plant.state.q), Vector3::from(plant.state.qd));
            let tau = (r.q - q) * 2000.0 + (r.qd - qd) * 60.0;
            plant.do_step([tau.x, tau.y, tau.z], 1e-3).unwrap();
            assert!(plant.stops.contains(&plant.state.q));
            states.push(plant.state);
        }
        states
    };
    let with = loop_run(EndStops::default());
    let without = loop_run(EndStops::none());
    assert!(
        with == without,
        "the stops must be exactly zero inside the box"
    );
}

fn rejected(name: &str, value: f64) -> ParamError {
    let mut s = EndStops::default();
    s.set(name, value).unwrap();
    s.validate().unwrap_err()
}

#[test]
fn validation_names_the_stop_parameter() {
    for (name, value) in [
        ("q_min", f64::NAN),
        ("q_max", f64::INFINITY),
        ("k_stop", f64::NAN),
        ("d_stop", f64::NEG_INFINITY),
        ("k_stop", -1.0),
        ("d_stop", -0.5),
    ] {
        let e = rejected(name, value);
        println!("{name} = {value}: {e}");
        assert_eq!(e.name(), name);
        assert!(e.to_string().contains(name), "{e}");
    }
    let e = rejected("q_min", 1.5);
    println!("{e}");
    assert!(matches!(e, ParamError::EmptyStopRange { .. }));
    let msg = e.to_string();
    assert!(msg.contains("q_min") && msg.contains("q_max") && msg.contains("<"));
    assert!(
        rejected("q_max", EndStops::default().q_min)
            .to_string()
            .contains("q_max")
    );
    // zero stiffness and damping (no stops) are accepted
    assert!(EndStops::none().validate().is_ok());
    // unknown name
    let mut s = EndStops::default();
    assert!(
        s.set("k_wall", 1.0)
            .unwrap_err()
            .to_string()
            .contains("k_wall")
    );
    assert_eq!(s.get("k_wall"), None);
    // the plant constructor checks them
    let bad = EndStops {
        d_stop: -1.0,
        ..EndStops::default()
    };
    let e =
        Plant::with_stops(RobotParams::default(), bad, PlantState::default(), 1e-3).unwrap_err();
    assert!(e.to_string().contains("d_stop"), "{e}");
    // an initial state beyond a stop but inside the workspace is accepted; the stop pushes back
    let beyond = PlantState::at_rest([1.55, 0.3, 0.3]);
    let mut p =
        Plant::with_stops(RobotParams::default(), EndStops::default(), beyond, 1e-3).unwrap();
    run(&mut p, 1000, |_| [0.0; 3]).unwrap();
}
