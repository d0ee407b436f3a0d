//! The controller through the FMI layer against the `it2-fuzzy` library called directly.

use fmi2_export::testing::InProcess;
use fmi2_export::types::Fmi2Status;
use it2_fuzzy::controller::{ControllerInputs, ControllerParams, SampledController};
use it2flc_controller::Controller;
use it2flc_controller::params::{mode_from_code, type_reducer_from_code};
use it2flc_controller::vars::Vr;

fn vrs(v: &[Vr]) -> Vec<u32> {
    v.iter().map(|&x| x as u32).collect()
}

const INPUTS: [Vr; 12] = [
    Vr::QRef1,
    Vr::QRef2,
    Vr::QRef3,
    Vr::QdRef1,
    Vr::QdRef2,
    Vr::QdRef3,
    Vr::Q1,
    Vr::Q2,
    Vr::Q3,
    Vr::Qd1,
    Vr::Qd2,
    Vr::Qd3,
];
const OUTPUTS: [Vr; 6] = [Vr::Tau1, Vr::Tau2, Vr::Tau3, Vr::U1, Vr::U2, Vr::U3];

fn inputs_at(k: usize) -> ControllerInputs {
    let t = k as f64 * 1e-3;
    ControllerInputs {
        q_ref: [
            0.3 + 0.1 * t.sin(),
            0.32 - 0.05 * t,
            0.28 + 0.02 * (3.0 * t).cos(),
        ],
        qd_ref: [0.1 * t.cos(), -0.05, -0.06 * (3.0 * t).sin()],
        q: [0.31 + 0.08 * t.sin(), 0.3, 0.29 - 0.2 * t],
        qd: [0.05, -0.1 * t, 0.2 * (5.0 * t).sin()],
    }
}

fn flat(i: &ControllerInputs) -> Vec<f64> {
    i.q_ref
        .iter()
        .chain(&i.qd_ref)
        .chain(&i.q)
        .chain(&i.qd)
        .copied()
        .collect()
}

fn run_both(params: &[(Vr, f64)], ints: &[(Vr, i32)], steps: usize) {
    let mut fmu = InProcess::<Controller>::instantiate(true, false).unwrap();
    let mut p = ControllerParams::default();
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    for &(v, x) in params {
        assert_eq!(fmu.set_real(&[v as u32], &[x]), Fmi2Status::Ok, "{v:?}");
        match v {
            Vr::Alpha => p.alpha = x,
            Vr::Ku => p.ku = x,
            Vr::Kp => p.kp = x,
            Vr::Kd => p.kd = x,
            Vr::Ki => p.ki = x,
            Vr::Ka => p.ka = x,
            Vr::TauMax => p.tau_max = x,
            Vr::PidKp => p.pid_kp = x,
            Vr::PidKi => p.pid_ki = x,
            Vr::PidKd => p.pid_kd = x,
            Vr::C1 | Vr::C2 | Vr::C3 | Vr::C4 => p.centres[v as usize - Vr::C1 as usize] = x,
            _ => unreachable!(),
        }
    }
    for &(v, x) in ints {
        assert_eq!(fmu.set_integer(&[v as u32], &[x]), Fmi2Status::Ok);
        match v {
            Vr::Mode => p.mode = mode_from_code(x).unwrap(),
            Vr::TypeReducer => p.type_reducer = type_reducer_from_code(x).unwrap(),
            _ => unreachable!(),
        }
    }
    let input_vrs = vrs(&INPUTS);
    let output_vrs = vrs(&OUTPUTS);
    // Initialization mode: a get after a set is the law at the initial inputs with I = 0.
    assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
    let mut direct = SampledController::new(p).unwrap();
    let first = inputs_at(0);
    assert_eq!(fmu.set_real(&input_vrs, &flat(&first)), Fmi2Status::Ok);
    let init = fmu.get_real(&output_vrs).unwrap();
    let law = direct.evaluate(&first).unwrap();
    assert_eq!(init, [law.tau, law.u].concat());
    assert_eq!(fmu.exit_initialization_mode(), Fmi2Status::Ok);

    let h = 1e-3;
    let mut max_diff = 0.0f64;
    for k in 0..steps {
        let inputs = inputs_at(k);
        assert_eq!(fmu.set_real(&input_vrs, &flat(&inputs)), Fmi2Status::Ok);
        assert_eq!(fmu.do_step(k as f64 * h, h), Fmi2Status::Ok);
        let got = fmu.get_real(&output_vrs).unwrap();
        let want = direct.sample(&inputs, h).unwrap();
        for (g, w) in got.iter().zip(want.tau.iter().chain(&want.u)) {
            max_diff = max_diff.max((g - w).abs());
        }
    }
    assert!(max_diff <= 1e-12, "FMU and library differ by {max_diff}");
    // The integral really acted (Ki > 0 makes tau depend on it).
    assert!(direct.integral().iter().any(|&i| i != 0.0));
}

#[test]
fn fmu_matches_the_library_with_default_parameters() {
    run_both(&[], &[], 3000);
}

#[test]
fn fmu_matches_the_library_for_each_type_reducer_and_the_pid_mode() {
    for reducer in 0..4 {
        run_both(
            &[(Vr::Alpha, 0.8), (Vr::Ki, 2.0), (Vr::C2, -0.2)],
            &[(Vr::TypeReducer, reducer)],
            500,
        );
    }
    run_both(
        &[(Vr::PidKi, 50.0), (Vr::TauMax, 30.0)],
        &[(Vr::Mode, 1)],
        500,
    );
}

#[test]
fn outputs_are_held_until_the_next_step() {
    let mut fmu = InProcess::<Controller>::instantiate(true, false).unwrap();
    assert_eq!(fmu.initialize(), Fmi2Status::Ok);
    let tau = vrs(&[Vr::Tau1]);
    let before = fmu.get_real(&tau).unwrap();
    // Setting an input does not change the held output (no direct feedthrough in step mode).
    assert_eq!(fmu.set_real(&vrs(&[Vr::QRef1]), &[0.2]), Fmi2Status::Ok);
    assert_eq!(fmu.get_real(&tau).unwrap(), before);
    assert_eq!(fmu.do_step(0.0, 1e-3), Fmi2Status::Ok);
    let after = fmu.get_real(&tau).unwrap();
    assert!(after[0] > 0.0, "positive error, positive torque: {after:?}");
}

#[test]
fn gains_are_tunable_between_steps_and_keep_the_integral() {
    let mut fmu = InProcess::<Controller>::instantiate(true, false).unwrap();
    assert_eq!(fmu.initialize(), Fmi2Status::Ok);
    let mut direct = SampledController::default();
    let input_vrs = vrs(&INPUTS);
    for k in 0..100 {
        let i = inputs_at(k);
        fmu.set_real(&input_vrs, &flat(&i));
        fmu.do_step(k as f64 * 1e-3, 1e-3);
        direct.sample(&i, 1e-3).unwrap();
    }
    assert_eq!(fmu.set_real(&vrs(&[Vr::Ku]), &[20.0]), Fmi2Status::Ok);
    let mut state = direct.state().clone();
    state.params.ku = 20.0;
    let mut direct = SampledController::try_from(state).unwrap();
    let i = inputs_at(100);
    fmu.set_real(&input_vrs, &flat(&i));
    fmu.do_step(0.1, 1e-3);
    let got = fmu.get_real(&vrs(&[Vr::Tau1, Vr::Tau2, Vr::Tau3])).unwrap();
    assert_eq!(got, direct.sample(&i, 1e-3).unwrap().tau.to_vec());
    // Structural parameters are fixed after initialization.
    assert_eq!(fmu.set_real(&vrs(&[Vr::Alpha]), &[0.2]), Fmi2Status::Error);
    assert!(
        fmu.last_message()
            .contains("\"alpha\" (causality parameter, variability fixed) cannot be set")
    );
}

#[test]
fn bad_parameters_and_inputs_are_refused_naming_the_variable() {
    let cases: &[(Vr, f64, &str)] = &[
        (Vr::Alpha, 1.5, "alpha"),
        (Vr::Alpha, -0.1, "alpha"),
        (Vr::Ku, -1.0, "Ku"),
        (Vr::Kp, -10.0, "Kp"),
        (Vr::Kd, -0.1, "Kd"),
        (Vr::Ki, -0.1, "Ki"),
        (Vr::Ka, -1.0, "Ka"),
        (Vr::TauMax, 0.0, "tau_max"),
        (Vr::TauMax, -5.0, "tau_max"),
        (Vr::PidKd, -1.0, "pid_Kd"),
        (Vr::Q2, f64::NAN, "q_2"),
        (Vr::QdRef3, f64::INFINITY, "qd_ref_3"),
    ];
    for &(v, x, name) in cases {
        let mut fmu = InProcess::<Controller>::instantiate(true, false).unwrap();
        assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
        assert_eq!(
            fmu.set_real(&[v as u32], &[x]),
            Fmi2Status::Error,
            "{name} = {x}"
        );
        let msg = fmu.last_message();
        assert!(msg.contains(&format!("\"{name}\"")), "{msg}");
    }
    for (v, x, name) in [(Vr::Mode, 2, "mode"), (Vr::TypeReducer, 4, "type_reducer")] {
        let mut fmu = InProcess::<Controller>::instantiate(true, false).unwrap();
        assert_eq!(fmu.set_integer(&[v as u32], &[x]), Fmi2Status::Error);
        assert!(fmu.last_message().contains(name), "{}", fmu.last_message());
    }
}

#[test]
fn serialized_state_resumes_exactly() {
    let mut a = InProcess::<Controller>::instantiate(true, false).unwrap();
    assert_eq!(a.initialize(), Fmi2Status::Ok);
    let input_vrs = vrs(&INPUTS);
    let output_vrs = vrs(&OUTPUTS);
    for k in 0..200 {
        a.set_real(&input_vrs, &flat(&inputs_at(k)));
        a.do_step(k as f64 * 1e-3, 1e-3);
    }
    let bytes = a.serialize_state().unwrap();
    let mut b = InProcess::<Controller>::instantiate(true, false).unwrap();
    assert_eq!(b.restore_serialized(&bytes), Fmi2Status::Ok);
    for k in 200..400 {
        let x = flat(&inputs_at(k));
        for fmu in [&mut a, &mut b] {
            fmu.set_real(&input_vrs, &x);
            assert_eq!(fmu.do_step(k as f64 * 1e-3, 1e-3), Fmi2Status::Ok);
        }
        assert_eq!(
            a.get_real(&output_vrs).unwrap(),
            b.get_real(&output_vrs).unwrap()
        );
    }
}
