//! The plant through the FMI layer against the `delta` library called directly, in both
//! interfaces, and its refusals of bad input.

use delta::nalgebra::Vector3;
use delta::{EndStops, Plant, PlantState};
use delta_robot::DeltaRobot;
use delta_robot::vars::Vr;
use fmi2_export::testing::InProcess;
use fmi2_export::types::Fmi2Status;

const TAU: [u32; 3] = [Vr::Tau1 as u32, Vr::Tau2 as u32, Vr::Tau3 as u32];
const STATE: [u32; 6] = [
    Vr::Q1 as u32,
    Vr::Q2 as u32,
    Vr::Q3 as u32,
    Vr::Qd1 as u32,
    Vr::Qd2 as u32,
    Vr::Qd3 as u32,
];
const XYZ: [u32; 3] = [Vr::X as u32, Vr::Y as u32, Vr::Z as u32];

/// Gravity-compensating torque at the start plus a small sinusoid.
fn torque(k: usize) -> [f64; 3] {
    let plant = Plant::default();
    let q = Vector3::from(plant.state.q);
    let z = Vector3::zeros();
    let g = plant.dynamics().inverse_dynamics(&q, &z, &z).unwrap();
    let t = k as f64 * 1e-3;
    [
        g.x + 0.5 * (3.0 * t).sin(),
        g.y - 0.3 * (2.0 * t).cos(),
        g.z + 0.2,
    ]
}

#[test]
fn co_simulation_matches_the_library() {
    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    assert_eq!(fmu.initialize(), Fmi2Status::Ok);
    let mut direct = Plant::default();
    let mut worst = 0.0f64;
    for k in 0..1000 {
        let tau = torque(k);
        assert_eq!(fmu.set_real(&TAU, &tau), Fmi2Status::Ok);
        assert_eq!(
            fmu.do_step(k as f64 * 1e-3, 1e-3),
            Fmi2Status::Ok,
            "{}",
            fmu.last_message()
        );
        direct.do_step(tau, 1e-3).unwrap();
        let got = fmu.get_real(&STATE).unwrap();
        for (g, w) in got.iter().zip(direct.state.to_array()) {
            worst = worst.max((g - w).abs());
        }
        let xyz = fmu.get_real(&XYZ).unwrap();
        assert_eq!(xyz, direct.platform_position().unwrap().to_vec());
    }
    assert!(worst <= 1e-12, "{worst}");
    // It moved.
    assert!((direct.state.q[0] - delta::DEFAULT_Q0).abs() > 1e-3);
}

#[test]
fn model_exchange_exposes_states_and_derivatives() {
    let mut fmu = InProcess::<DeltaRobot>::instantiate(false, true).unwrap();
    assert_eq!(fmu.initialize(), Fmi2Status::Ok);
    assert_eq!(fmu.enter_continuous_time_mode(), Fmi2Status::Ok);
    let x0 = fmu.get_continuous_states(6).unwrap();
    assert_eq!(x0, PlantState::default().to_array().to_vec());
    let state = PlantState {
        q: [0.3, 0.35, 0.28],
        qd: [0.1, -0.2, 0.05],
    };
    assert_eq!(fmu.set_continuous_states(&state.to_array()), Fmi2Status::Ok);
    assert_eq!(fmu.set_real(&TAU, &[1.0, 2.0, 3.0]), Fmi2Status::Ok);
    let dx = fmu.get_derivatives(6).unwrap();
    let want = Plant::default()
        .derivatives(&state, [1.0, 2.0, 3.0])
        .unwrap();
    assert_eq!(dx, want.to_vec());
    // The der(...) variables read the same.
    let der: Vec<u32> = (Vr::DerQ1 as u32..=Vr::DerQd3 as u32).collect();
    assert_eq!(fmu.get_real(&der).unwrap(), want.to_vec());
    // A trial state outside the workspace is discarded (the integrator may shorten its step),
    // naming why (under logStatusDiscard, logged in debug mode); the instance stays usable.
    assert_eq!(
        fmu.set_continuous_states(&[2.5, 2.5, 2.5, 0.0, 0.0, 0.0]),
        Fmi2Status::Discard
    );
    assert!(
        fmu.last_message().contains("workspace"),
        "{}",
        fmu.last_message()
    );
}

#[test]
fn initial_state_comes_from_q0_and_qd0() {
    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    let q0 = [Vr::Q01 as u32, Vr::Q02 as u32, Vr::Q03 as u32];
    assert_eq!(fmu.set_real(&q0, &[0.2, 0.3, 0.4]), Fmi2Status::Ok);
    assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(
        fmu.get_real(&STATE).unwrap(),
        vec![0.2, 0.3, 0.4, 0.0, 0.0, 0.0]
    );
    assert_eq!(fmu.exit_initialization_mode(), Fmi2Status::Ok);
    let xyz = fmu.get_real(&XYZ).unwrap();
    assert!(xyz[2] < -0.4, "{xyz:?}");
}

#[test]
fn bad_parameters_are_refused_at_initialization_naming_them() {
    let cases: &[(Vr, f64, &str)] = &[
        (Vr::MArm, -0.8, "m_arm"),
        (Vr::LArm, 0.0, "l_arm"),
        (Vr::LRod, 0.05, "l_rod"),
        (Vr::IMotor, -1.0, "I_motor"),
        (Vr::MPayload, -1.0, "m_payload"),
    ];
    for &(v, x, name) in cases {
        let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
        assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
        assert_eq!(fmu.set_real(&[v as u32], &[x]), Fmi2Status::Ok);
        assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(
            fmu.exit_initialization_mode(),
            Fmi2Status::Error,
            "{name} = {x}"
        );
        assert!(
            fmu.last_message().contains(name),
            "{name}: {}",
            fmu.last_message()
        );
    }
    // h_max must be positive, checked when set.
    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    assert_eq!(fmu.set_real(&[Vr::HMax as u32], &[0.0]), Fmi2Status::Error);
    assert!(fmu.last_message().contains("h_max"));
    // NaN torque: refused by name.
    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    assert_eq!(fmu.initialize(), Fmi2Status::Ok);
    assert_eq!(
        fmu.set_real(&[Vr::Tau2 as u32], &[f64::NAN]),
        Fmi2Status::Error
    );
    assert!(fmu.last_message().contains("\"tau_2\""));
}

#[test]
fn leaving_the_workspace_is_an_error_never_nan() {
    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    // With the end stops switched off and no torque the robot falls out of its workspace; it
    // must stop with an error that says why.
    let off = [Vr::KStop as u32, Vr::DStop as u32];
    assert_eq!(fmu.set_real(&off, &[0.0, 0.0]), Fmi2Status::Ok);
    assert_eq!(fmu.initialize(), Fmi2Status::Ok);
    let mut failed_at = None;
    for k in 0..20000 {
        let s = fmu.do_step(k as f64 * 1e-3, 1e-3);
        if s != Fmi2Status::Ok {
            assert_eq!(s, Fmi2Status::Error);
            failed_at = Some(k);
            break;
        }
        for x in fmu.get_real(&STATE).unwrap() {
            assert!(x.is_finite());
        }
    }
    let k = failed_at.expect("the unpowered robot leaves the workspace");
    let msg = fmu.last_message();
    assert!(
        msg.contains("workspace") || msg.contains("singular"),
        "step {k}: {msg}"
    );
}

#[test]
fn serialized_state_resumes_exactly() {
    let mut a = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    assert_eq!(a.initialize(), Fmi2Status::Ok);
    for k in 0..100 {
        a.set_real(&TAU, &torque(k));
        a.do_step(k as f64 * 1e-3, 1e-3);
    }
    let bytes = a.serialize_state().unwrap();
    let mut b = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    assert_eq!(b.restore_serialized(&bytes), Fmi2Status::Ok);
    for k in 100..300 {
        for fmu in [&mut a, &mut b] {
            fmu.set_real(&TAU, &torque(k));
            assert_eq!(fmu.do_step(k as f64 * 1e-3, 1e-3), Fmi2Status::Ok);
        }
        assert_eq!(a.get_real(&STATE).unwrap(), b.get_real(&STATE).unwrap());
    }
}

/// Runs an initialized Co-Simulation instance for 4 s of 1 ms steps with zero torque and
/// returns the states after every step.
fn unpowered_run() -> Vec<f64> {
    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    assert_eq!(fmu.initialize(), Fmi2Status::Ok);
    let mut out = Vec::with_capacity(4000 * 6);
    for k in 0..4000 {
        assert_eq!(
            fmu.do_step(k as f64 * 1e-3, 1e-3),
            Fmi2Status::Ok,
            "step {k}: {}",
            fmu.last_message()
        );
        out.extend(fmu.get_real(&STATE).unwrap());
    }
    out
}

#[test]
fn unpowered_robot_rests_on_its_end_stops() {
    let states = unpowered_run();
    let last = &states[states.len() - 6..];
    let stops = EndStops::default();
    println!(
        "CS after 4 s without torque: q = {:?}, qd = {:?}",
        &last[..3],
        &last[3..]
    );
    for i in 0..3 {
        assert!(
            (last[i] - stops.q_max).abs() < 3f64.to_radians(),
            "{last:?}"
        );
        assert!(last[3 + i].abs() < 1e-2, "{last:?}");
    }
    assert!(states.iter().all(|v| v.is_finite()));
    // The library called directly gives the same.
    let mut direct = Plant::default();
    for _ in 0..4000 {
        direct.do_step([0.0; 3], 1e-3).unwrap();
    }
    assert_eq!(last, &direct.state.to_array()[..]);
    // Model Exchange sees the stops too: at that rest state the accelerations vanish, and
    // beyond q_max the derivatives carry the stop torque.
    let mut me = InProcess::<DeltaRobot>::instantiate(false, false).unwrap();
    assert_eq!(me.initialize(), Fmi2Status::Ok);
    assert_eq!(me.enter_continuous_time_mode(), Fmi2Status::Ok);
    assert_eq!(me.set_continuous_states(last), Fmi2Status::Ok);
    let dx = me.get_derivatives(6).unwrap();
    assert!(dx[3..].iter().all(|a| a.abs() < 1e-6), "{dx:?}");
    let beyond = PlantState {
        q: [stops.q_max + 0.05, 0.3, 0.3],
        qd: [1.0, 0.0, 0.0],
    };
    assert_eq!(me.set_continuous_states(&beyond.to_array()), Fmi2Status::Ok);
    let dx = me.get_derivatives(6).unwrap();
    assert_eq!(
        dx,
        Plant::default()
            .derivatives(&beyond, [0.0; 3])
            .unwrap()
            .to_vec()
    );
    let free = Plant {
        stops: EndStops::none(),
        ..Plant::default()
    };
    let without = free.derivatives(&beyond, [0.0; 3]).unwrap();
    assert!(
        dx[3] < without[3] - 1e3,
        "the stop decelerates joint 1: {dx:?}"
    );
}

#[test]
fn two_instances_on_two_threads_equal_the_sequential_run() {
    let sequential = unpowered_run();
    let a = std::thread::spawn(unpowered_run);
    let b = std::thread::spawn(unpowered_run);
    let (a, b) = (a.join().unwrap(), b.join().unwrap());
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&sequential));
    assert_eq!(bits(&b), bits(&sequential));
}

#[test]
fn end_stop_parameters_are_read_written_and_checked_naming_them() {
    let stops = [
        Vr::QMin as u32,
        Vr::QMax as u32,
        Vr::KStop as u32,
        Vr::DStop as u32,
    ];
    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    let d = EndStops::default();
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(
        fmu.get_real(&stops).unwrap(),
        vec![d.q_min, d.q_max, d.k_stop, d.d_stop]
    );
    assert_eq!(
        fmu.set_real(&stops, &[-0.5, 1.2, 2e4, 80.0]),
        Fmi2Status::Ok
    );
    assert_eq!(fmu.exit_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(fmu.get_real(&stops).unwrap(), vec![-0.5, 1.2, 2e4, 80.0]);
    assert_eq!(fmu.get_real(&STATE).unwrap()[..3], [delta::DEFAULT_Q0; 3]);
    let cases: &[(&[(Vr, f64)], &str)] = &[
        (&[(Vr::KStop, -1.0)], "k_stop"),
        (&[(Vr::DStop, -1.0)], "d_stop"),
        (&[(Vr::QMin, 1.0), (Vr::QMax, 0.5)], "q_min < q_max"),
    ];
    for &(values, name) in cases {
        let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
        assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
        for &(v, x) in values {
            assert_eq!(fmu.set_real(&[v as u32], &[x]), Fmi2Status::Ok);
        }
        assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(fmu.exit_initialization_mode(), Fmi2Status::Error, "{name}");
        assert!(
            fmu.last_message().contains(name),
            "{name}: {}",
            fmu.last_message()
        );
    }
    // Non-finite values are refused when set, by name.
    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    assert_eq!(
        fmu.set_real(&[Vr::QMin as u32], &[f64::INFINITY]),
        Fmi2Status::Error
    );
    assert!(
        fmu.last_message().contains("q_min"),
        "{}",
        fmu.last_message()
    );
}

#[test]
fn every_do_step_does_bounded_work_and_the_refusal_says_which_bound() {
    // The inputs that made one fmi2DoStep run for seconds to hours: an h_max of 1e-9, 1e-12 or
    // 1e-300 s, and a 10,000 s step. Each is refused at once, naming the bound and the numbers
    // in short form.
    for h_max in [1e-9, 1e-12, 1e-300] {
        let mut fmu = InProcess::<DeltaRobot>::instantiate(true, true).unwrap();
        assert_eq!(
            fmu.set_real(&[Vr::HMax as u32], &[h_max]),
            Fmi2Status::Error
        );
        let m = fmu.last_message();
        assert!(
            m.contains(&format!("h_max = {h_max:?} s")) && m.contains("at least 1e-6 s"),
            "{m}"
        );
        assert!(m.len() < 300, "one short message: {m}");
    }
    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, true).unwrap();
    assert_eq!(fmu.initialize(), Fmi2Status::Ok);
    assert_eq!(fmu.do_step(0.0, 1e4), Fmi2Status::Error);
    let m = fmu.last_message();
    assert!(
        m.contains("h = 10000.0 s") && m.contains("10000000 RK4 sub-steps") && m.contains("100000"),
        "{m}"
    );
    // After the error the instance is usable again through fmi2Reset (FMI 2.0 error state).
    assert_eq!(fmu.reset(), Fmi2Status::Ok);
    assert_eq!(fmu.initialize(), Fmi2Status::Ok);
    assert_eq!(fmu.do_step(0.0, 1e-3), Fmi2Status::Ok);
}
