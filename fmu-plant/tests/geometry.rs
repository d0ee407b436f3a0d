//! The plant accepts any geometry with positive lengths and checks it where it matters: the
//! robot must assemble at its initial state `(q0, qd0)` when initialization ends.

use delta::nalgebra::Vector3;
use delta::{Geometry, Kinematics, PaperTrajectory, Plant, PlantState, RobotParams};
use delta_robot::DeltaRobot;
use delta_robot::vars::Vr;
use fmi2_export::testing::InProcess;
use fmi2_export::types::Fmi2Status;

const Q0: [u32; 3] = [Vr::Q01 as u32, Vr::Q02 as u32, Vr::Q03 as u32];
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

/// Rods too short for the paper's path: its start (0, 0, -0.6769) m is out of reach.
const SHORT_RODS: Geometry = Geometry {
    r_base: 0.200,
    r_platform: 0.045,
    l_arm: 0.350,
    l_rod: 0.300,
};

/// A platform position the short-rod robot reaches (m).
const REACHABLE: [f64; 3] = [0.02, -0.01, -0.45];

#[test]
fn a_geometry_that_cannot_reach_the_paper_path_runs_from_a_state_where_it_assembles() {
    let kinematics = Kinematics::new(&SHORT_RODS);
    let start = PaperTrajectory::default().position(0.0);
    assert!(
        kinematics.inverse(&start).is_err(),
        "the path start must be out of reach"
    );
    let q0 = kinematics.inverse(&Vector3::from(REACHABLE)).unwrap();
    let q0 = [q0.x, q0.y, q0.z];

    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    assert_eq!(
        fmu.set_real(&[Vr::LRod as u32], &[SHORT_RODS.l_rod]),
        Fmi2Status::Ok
    );
    assert_eq!(fmu.set_real(&Q0, &q0), Fmi2Status::Ok);
    assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(
        fmu.exit_initialization_mode(),
        Fmi2Status::Ok,
        "{}",
        fmu.last_message()
    );
    let xyz = fmu.get_real(&XYZ).unwrap();
    for (got, want) in xyz.iter().zip(REACHABLE) {
        assert!((got - want).abs() < 1e-12, "{xyz:?}");
    }

    // It simulates exactly as the library with that geometry, holding the platform against
    // gravity.
    let params = RobotParams {
        geometry: SHORT_RODS,
        ..RobotParams::default()
    };
    let mut direct = Plant::new(params, PlantState::at_rest(q0), delta::DEFAULT_H_MAX).unwrap();
    let zero = Vector3::zeros();
    let hold = direct
        .dynamics()
        .inverse_dynamics(&Vector3::from(q0), &zero, &zero)
        .unwrap();
    let tau = [hold.x, hold.y, hold.z];
    for k in 0..200 {
        assert_eq!(fmu.set_real(&TAU, &tau), Fmi2Status::Ok);
        assert_eq!(fmu.do_step(k as f64 * 1e-3, 1e-3), Fmi2Status::Ok);
        direct.do_step(tau, 1e-3).unwrap();
        let state = direct.state.to_array();
        assert_eq!(fmu.get_real(&STATE).unwrap(), state.to_vec());
    }
    for (got, want) in fmu.get_real(&XYZ).unwrap().iter().zip(REACHABLE) {
        assert!((got - want).abs() < 1e-6, "the held platform drifted");
    }
}

#[test]
fn a_geometry_that_cannot_assemble_at_q0_is_refused_naming_why() {
    // The short rods at the default q0 (the inverse kinematics of the paper's start for the
    // nominal geometry): the rods cannot close the loop there.
    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    assert_eq!(
        fmu.set_real(&[Vr::LRod as u32], &[SHORT_RODS.l_rod]),
        Fmi2Status::Ok
    );
    assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(fmu.exit_initialization_mode(), Fmi2Status::Error);
    let message = fmu.last_message();
    for needle in [
        "initial state (q0_i, qd0_i)",
        "does not assemble at the initial state",
        &format!("q = [{:?}", delta::DEFAULT_Q0),
        "l_rod = 0.3 m",
        "rod spheres do not intersect",
    ] {
        assert!(message.contains(needle), "{needle:?} not in {message:?}");
    }
    // The same robot assembles at another q0 (see the test above): the parameters are fine.
    let q0 = Kinematics::new(&SHORT_RODS)
        .inverse(&Vector3::from(REACHABLE))
        .unwrap();
    assert_eq!(fmu.reset(), Fmi2Status::Ok);
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    assert_eq!(
        fmu.set_real(&[Vr::LRod as u32], &[SHORT_RODS.l_rod]),
        Fmi2Status::Ok
    );
    assert_eq!(fmu.set_real(&Q0, &[q0.x, q0.y, q0.z]), Fmi2Status::Ok);
    assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(fmu.exit_initialization_mode(), Fmi2Status::Ok);
}
