//! The reference FMU through the FMI layer against the `delta` crate called directly (the
//! computation the master's built-in reference makes), and its refusals of bad geometry.

use delta::nalgebra::Vector3;
use delta::{Geometry, Kinematics, PaperTrajectory, RobotParams};
use delta_trajectory::DeltaTrajectory;
use delta_trajectory::vars::Vr;
use fmi2_export::testing::InProcess;
use fmi2_export::types::Fmi2Status;

const OUTPUTS: [u32; 9] = [
    Vr::QRef1 as u32,
    Vr::QRef2 as u32,
    Vr::QRef3 as u32,
    Vr::QdRef1 as u32,
    Vr::QdRef2 as u32,
    Vr::QdRef3 as u32,
    Vr::XRef as u32,
    Vr::YRef as u32,
    Vr::ZRef as u32,
];
const GEOMETRY: [u32; 4] = [
    Vr::RBase as u32,
    Vr::RPlatform as u32,
    Vr::LArm as u32,
    Vr::LRod as u32,
];
const H: f64 = 1e-3;

/// The reference at `t` as the master computes it (`master::reference::samples`), plus X(t).
fn expected(geometry: &Geometry, t: f64) -> [f64; 9] {
    let traj = PaperTrajectory::default();
    let r = traj.joint_reference(&Kinematics::new(geometry), t).unwrap();
    let x = traj.position(t);
    [r.q.x, r.q.y, r.q.z, r.qd.x, r.qd.y, r.qd.z, x.x, x.y, x.z]
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn outputs(fmu: &mut InProcess<DeltaTrajectory>) -> Vec<f64> {
    fmu.get_real(&OUTPUTS).unwrap()
}

fn instance() -> InProcess<DeltaTrajectory> {
    InProcess::<DeltaTrajectory>::instantiate(true, true).unwrap()
}

#[test]
fn outputs_in_and_after_initialization_are_the_reference_at_the_start_time() {
    let nominal = Geometry::default();
    for t0 in [0.0, 0.5, 2.75] {
        let mut fmu = instance();
        assert_eq!(fmu.setup_experiment(t0), Fmi2Status::Ok);
        assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(
            bits(&outputs(&mut fmu)),
            bits(&expected(&nominal, t0)),
            "{t0}"
        );
        assert_eq!(fmu.exit_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(
            bits(&outputs(&mut fmu)),
            bits(&expected(&nominal, t0)),
            "{t0}"
        );
    }
    // At t = 0 the platform is at the nominal start, above the base centre.
    let mut fmu = instance();
    assert_eq!(fmu.initialize(), Fmi2Status::Ok);
    let y = outputs(&mut fmu);
    assert_eq!([y[6], y[8]], [0.0, -0.6769]);
    assert!(y[7].abs() < 1e-16);
    assert!((y[0] - delta::DEFAULT_Q0).abs() < 1e-15);
}

#[test]
fn one_millisecond_steps_give_the_reference_at_t_plus_h_bit_for_bit() {
    let nominal = Geometry::default();
    let mut fmu = instance();
    assert_eq!(fmu.initialize(), Fmi2Status::Ok);
    let mut previous = outputs(&mut fmu);
    for k in 0..4000 {
        let t = k as f64 * H;
        assert_eq!(fmu.do_step(t, H), Fmi2Status::Ok, "{}", fmu.last_message());
        let y = outputs(&mut fmu);
        assert_eq!(
            bits(&y),
            bits(&expected(&nominal, t + H)),
            "after the step from {t}"
        );
        // No hold: every step moves the reference.
        assert_ne!(y, previous, "after the step from {t}");
        previous = y;
    }
}

#[test]
fn variable_steps_give_the_reference_at_t_plus_h_bit_for_bit() {
    let nominal = Geometry::default();
    let mut fmu = instance();
    assert_eq!(fmu.setup_experiment(0.25), Fmi2Status::Ok);
    assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(fmu.exit_initialization_mode(), Fmi2Status::Ok);
    let mut t = 0.25;
    for h in [1e-3, 0.37, 1e-6, 0.125, 2.5e-3, 1.0, 0.0333] {
        assert_eq!(fmu.do_step(t, h), Fmi2Status::Ok, "{}", fmu.last_message());
        t += h;
        assert_eq!(
            bits(&outputs(&mut fmu)),
            bits(&expected(&nominal, t)),
            "at {t}"
        );
    }
}

#[test]
fn another_geometry_gives_its_own_inverse_kinematics() {
    let other = RobotParams {
        geometry: Geometry {
            r_base: 0.18,
            r_platform: 0.05,
            l_arm: 0.32,
            l_rod: 0.80,
        },
        ..RobotParams::default()
    };
    let Geometry {
        r_base,
        r_platform,
        l_arm,
        l_rod,
    } = other.geometry;
    let g = [r_base, r_platform, l_arm, l_rod];
    let mut fmu = instance();
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    assert_eq!(fmu.set_real(&GEOMETRY, &g), Fmi2Status::Ok);
    assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(fmu.exit_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(fmu.get_real(&GEOMETRY).unwrap(), g);
    let kin = Kinematics::new(&other.geometry);
    let traj = PaperTrajectory::default();
    for k in 0..400 {
        let t = k as f64 * 1e-2;
        assert_eq!(
            fmu.do_step(t, 1e-2),
            Fmi2Status::Ok,
            "{}",
            fmu.last_message()
        );
        let y = outputs(&mut fmu);
        let q = kin.inverse(&traj.position(t + 1e-2)).unwrap();
        assert_eq!(bits(&y[..3]), bits(q.as_slice()), "at {}", t + 1e-2);
        assert_eq!(bits(&y), bits(&expected(&other.geometry, t + 1e-2)));
        let nominal = expected(&Geometry::default(), t + 1e-2);
        assert!((y[0] - nominal[0]).abs() > 1e-3, "q_ref_1 at {}", t + 1e-2);
        // The platform path does not depend on the geometry.
        assert_eq!(y[6..], nominal[6..]);
        // And the joint reference puts this robot's platform on it.
        let x = kin.forward(&Vector3::new(y[0], y[1], y[2])).unwrap();
        assert!((x - Vector3::new(y[6], y[7], y[8])).norm() < 1e-12);
    }
}

#[test]
fn a_geometry_that_cannot_reach_the_path_fails_the_step_naming_time_and_point() {
    // Short rods: the start point is reachable, a later point of the circle is not.
    let short = Geometry {
        l_rod: 0.38,
        ..Geometry::default()
    };
    let kin = Kinematics::new(&short);
    let traj = PaperTrajectory::default();
    let first_bad = (0..4000)
        .find(|&k| traj.joint_reference(&kin, k as f64 * H + H).is_err())
        .expect("l_rod = 0.38 m cannot follow the whole path");
    assert!(first_bad > 10);

    let mut fmu = instance();
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    assert_eq!(fmu.set_real(&[Vr::LRod as u32], &[0.38]), Fmi2Status::Ok);
    assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(fmu.exit_initialization_mode(), Fmi2Status::Ok);
    for k in 0..first_bad {
        assert_eq!(fmu.do_step(k as f64 * H, H), Fmi2Status::Ok, "{k}");
    }
    let t = first_bad as f64 * H;
    assert_eq!(fmu.do_step(t, H), Fmi2Status::Error);
    let message = fmu.last_message();
    let x = traj.position(t + H);
    for needle in [
        format!("t = {} s", t + H),
        format!("({:?}, {:?}, {:?}) m", x.x, x.y, x.z),
        "l_rod = 0.38".to_string(),
    ] {
        assert!(message.contains(&needle), "{needle:?} not in {message:?}");
    }
    // The outputs stay at the last reachable sample, never NaN.
    let y = outputs(&mut fmu);
    assert_eq!(bits(&y), bits(&expected(&short, t)));
    // Reset recovers.
    assert_eq!(fmu.reset(), Fmi2Status::Ok);
    assert_eq!(fmu.initialize(), Fmi2Status::Ok);
    assert_eq!(fmu.do_step(0.0, 2.0), Fmi2Status::Ok);
}

#[test]
fn bad_geometry_is_refused_on_leaving_initialization_naming_the_parameter() {
    let x0 = PaperTrajectory::default().position(0.0);
    let start = format!("({:?}, {:?}, {:?}) m", x0.x, x0.y, x0.z);
    for (vr, value, needles) in [
        (Vr::LArm, -0.35, &["l_arm", "-0.35"][..]),
        (Vr::RBase, 0.0, &["R_base"][..]),
        (Vr::RPlatform, -1e-3, &["r_platform"][..]),
        // Rods too short for the start point.
        (
            Vr::LRod,
            0.2,
            &["l_rod = 0.2", "t = 0 s", start.as_str()][..],
        ),
        // A base so wide that the arms cannot reach down to the start point.
        (Vr::RBase, 1.5, &["R_base = 1.5", "start"][..]),
    ] {
        let mut fmu = instance();
        assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
        assert_eq!(fmu.set_real(&[vr as u32], &[value]), Fmi2Status::Ok);
        assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(
            fmu.exit_initialization_mode(),
            Fmi2Status::Error,
            "{vr:?} = {value}"
        );
        let message = fmu.last_message();
        for needle in needles {
            assert!(message.contains(needle), "{needle:?} not in {message:?}");
        }
    }
    // NaN never gets in.
    let mut fmu = instance();
    assert_eq!(
        fmu.set_real(&[Vr::LArm as u32], &[f64::NAN]),
        Fmi2Status::Error
    );
    assert!(fmu.last_message().contains("l_arm"));
}

#[test]
fn outputs_cannot_be_set() {
    let mut fmu = instance();
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(fmu.set_real(&[Vr::QRef1 as u32], &[0.1]), Fmi2Status::Error);
}

#[test]
fn fmu_state_round_trip_restores_time_and_outputs() {
    let nominal = Geometry::default();
    let mut fmu = instance();
    assert_eq!(fmu.initialize(), Fmi2Status::Ok);
    for k in 0..1000 {
        assert_eq!(fmu.do_step(k as f64 * H, H), Fmi2Status::Ok);
    }
    let saved = fmu.serialize_state().unwrap();
    let at_save = outputs(&mut fmu);
    let mut later = Vec::new();
    for k in 1000..1500 {
        assert_eq!(fmu.do_step(k as f64 * H, H), Fmi2Status::Ok);
        later.push(outputs(&mut fmu));
    }
    assert_ne!(outputs(&mut fmu), at_save);

    assert_eq!(fmu.restore_serialized(&saved), Fmi2Status::Ok);
    assert_eq!(bits(&outputs(&mut fmu)), bits(&at_save));
    assert_eq!(bits(&at_save), bits(&expected(&nominal, 999.0 * H + H)));
    // The restored instance is back at t = 1 s and repeats the same samples.
    assert_eq!(fmu.do_step(1.5, H), Fmi2Status::Error);
    assert_eq!(fmu.restore_serialized(&saved), Fmi2Status::Ok);
    for (k, want) in (1000..1500).zip(&later) {
        assert_eq!(fmu.do_step(k as f64 * H, H), Fmi2Status::Ok);
        assert_eq!(bits(&outputs(&mut fmu)), bits(want));
    }

    // A state of another geometry restores that geometry.
    let mut other = instance();
    assert_eq!(other.setup_experiment(0.0), Fmi2Status::Ok);
    assert_eq!(other.set_real(&[Vr::LArm as u32], &[0.33]), Fmi2Status::Ok);
    assert_eq!(other.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(other.exit_initialization_mode(), Fmi2Status::Ok);
    let other_state = other.serialize_state().unwrap();
    assert_eq!(fmu.restore_serialized(&other_state), Fmi2Status::Ok);
    assert_eq!(fmu.get_real(&[Vr::LArm as u32]).unwrap(), [0.33]);
    assert_eq!(bits(&outputs(&mut fmu)), bits(&outputs(&mut other)));
}

/// Runs `n` steps of 1 ms from a fresh initialization with `geometry` set, returning the outputs
/// after each step.
fn run(fmu: &mut InProcess<DeltaTrajectory>, geometry: &[f64; 4], n: usize) -> Vec<Vec<f64>> {
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    assert_eq!(fmu.set_real(&GEOMETRY, geometry), Fmi2Status::Ok);
    assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(fmu.exit_initialization_mode(), Fmi2Status::Ok);
    (0..n)
        .map(|k| {
            assert_eq!(fmu.do_step(k as f64 * H, H), Fmi2Status::Ok);
            outputs(fmu)
        })
        .collect()
}

#[test]
fn runs_after_reset_serve_the_same_bits_and_a_new_geometry_its_own_reference() {
    let nominal = [0.2, 0.045, 0.35, 0.75];
    let longer = [0.2, 0.045, 0.3675, 0.75];
    let mut fmu = instance();
    let first = run(&mut fmu, &nominal, 500);
    assert_eq!(fmu.reset(), Fmi2Status::Ok);
    let again = run(&mut fmu, &nominal, 500);
    assert_eq!(
        first.iter().map(|r| bits(r)).collect::<Vec<_>>(),
        again.iter().map(|r| bits(r)).collect::<Vec<_>>()
    );
    // After a reset with another geometry, the outputs are that geometry's reference, not the
    // kept samples of the nominal one.
    assert_eq!(fmu.reset(), Fmi2Status::Ok);
    let other = run(&mut fmu, &longer, 500);
    let params = Geometry {
        l_arm: longer[2],
        ..Default::default()
    };
    for (k, row) in other.iter().enumerate() {
        let t = k as f64 * H + H;
        assert_eq!(bits(row), bits(&expected(&params, t)), "{t}");
        assert_ne!(bits(row)[..3], bits(&first[k])[..3], "{t}");
    }
}
