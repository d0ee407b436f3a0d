//! Sensor noise on the Co-Simulation outputs q_i, qd_i (docs/model.md section 2.6): off by
//! default, reproducible from `seed`, part of the FMU state, of the requested size, and never
//! in the state, x, y, z or the Model Exchange outputs.

use delta::nalgebra::Vector3;
use delta::{Plant, PlantState};
use delta_robot::DeltaRobot;
use delta_robot::vars::Vr;
use fmi2_export::testing::InProcess;
use fmi2_export::types::Fmi2Status;

const TAU: [u32; 3] = [Vr::Tau1 as u32, Vr::Tau2 as u32, Vr::Tau3 as u32];
const OUTPUTS: [u32; 6] = [
    Vr::Q1 as u32,
    Vr::Q2 as u32,
    Vr::Q3 as u32,
    Vr::Qd1 as u32,
    Vr::Qd2 as u32,
    Vr::Qd3 as u32,
];
const XYZ: [u32; 3] = [Vr::X as u32, Vr::Y as u32, Vr::Z as u32];
const NOISE: [u32; 2] = [Vr::QNoise as u32, Vr::QdNoise as u32];
const SEED: [u32; 1] = [Vr::Seed as u32];

/// The noise levels of the robustness scenario (docs/model.md section 3.7).
const Q_NOISE: f64 = 2e-4;
const QD_NOISE: f64 = 2e-2;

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

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Sets the noise parameters and initializes.
fn initialize_with_noise(fmu: &mut InProcess<DeltaRobot>, q: f64, qd: f64, seed: i32) {
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    assert_eq!(fmu.set_real(&NOISE, &[q, qd]), Fmi2Status::Ok);
    assert_eq!(fmu.set_integer(&SEED, &[seed]), Fmi2Status::Ok);
    assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(
        fmu.exit_initialization_mode(),
        Fmi2Status::Ok,
        "{}",
        fmu.last_message()
    );
}

/// A Co-Simulation instance with the scenario's noise and `seed`, initialized.
fn noisy(seed: i32) -> InProcess<DeltaRobot> {
    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    initialize_with_noise(&mut fmu, Q_NOISE, QD_NOISE, seed);
    fmu
}

/// Steps `fmu` from step `from` to `to` (1 ms) and returns the outputs at every communication
/// point after a step.
fn run(fmu: &mut InProcess<DeltaRobot>, from: usize, to: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity((to - from) * 6);
    for k in from..to {
        assert_eq!(fmu.set_real(&TAU, &torque(k)), Fmi2Status::Ok);
        assert_eq!(
            fmu.do_step(k as f64 * 1e-3, 1e-3),
            Fmi2Status::Ok,
            "step {k}: {}",
            fmu.last_message()
        );
        out.extend(fmu.get_real(&OUTPUTS).unwrap());
    }
    out
}

/// The outputs at t = 0 and after each of `steps` steps of a fresh instance with `seed`.
fn noisy_run(seed: i32, steps: usize) -> Vec<f64> {
    let mut fmu = noisy(seed);
    let mut out = fmu.get_real(&OUTPUTS).unwrap();
    out.extend(run(&mut fmu, 0, steps));
    out
}

#[test]
fn without_noise_the_outputs_are_the_state_bit_for_bit() {
    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(fmu.get_real(&NOISE).unwrap(), vec![0.0, 0.0]);
    assert_eq!(fmu.get_integer(&SEED).unwrap(), vec![0]);
    assert_eq!(fmu.exit_initialization_mode(), Fmi2Status::Ok);
    let mut direct = Plant::default();
    assert_eq!(
        bits(&fmu.get_real(&OUTPUTS).unwrap()),
        bits(&direct.state.to_array())
    );
    for k in 0..500 {
        assert_eq!(fmu.set_real(&TAU, &torque(k)), Fmi2Status::Ok);
        assert_eq!(fmu.do_step(k as f64 * 1e-3, 1e-3), Fmi2Status::Ok);
        direct.do_step(torque(k), 1e-3).unwrap();
        assert_eq!(
            bits(&fmu.get_real(&OUTPUTS).unwrap()),
            bits(&direct.state.to_array()),
            "step {k}"
        );
    }
    // One level zero: those outputs stay exact while the others are noisy.
    let mut rates_only = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    initialize_with_noise(&mut rates_only, 0.0, QD_NOISE, 3);
    let mut direct = Plant::default();
    for k in 0..100 {
        let out = rates_only.get_real(&OUTPUTS).unwrap();
        assert_eq!(bits(&out[..3]), bits(&direct.state.q), "step {k}");
        assert!(out[3..].iter().zip(direct.state.qd).all(|(m, x)| *m != x));
        rates_only.set_real(&TAU, &torque(k));
        assert_eq!(rates_only.do_step(k as f64 * 1e-3, 1e-3), Fmi2Status::Ok);
        direct.do_step(torque(k), 1e-3).unwrap();
    }
}

#[test]
fn the_noise_is_on_the_outputs_only_and_has_the_requested_size() {
    const STEPS: usize = 4000;
    let mut fmu = noisy(11);
    let mut direct = Plant::default();
    let mut noise: [Vec<f64>; 6] = Default::default();
    for k in 0..=STEPS {
        let out = fmu.get_real(&OUTPUTS).unwrap();
        for (i, (m, x)) in out.iter().zip(direct.state.to_array()).enumerate() {
            noise[i].push(m - x);
        }
        // x, y, z and der(q_i) are the true state's: the noise never reaches the state.
        assert_eq!(
            fmu.get_real(&XYZ).unwrap(),
            direct.platform_position().unwrap().to_vec()
        );
        let der_q = [Vr::DerQ1 as u32, Vr::DerQ2 as u32, Vr::DerQ3 as u32];
        assert_eq!(fmu.get_real(&der_q).unwrap(), direct.state.qd.to_vec());
        if k < STEPS {
            fmu.set_real(&TAU, &torque(k));
            assert_eq!(fmu.do_step(k as f64 * 1e-3, 1e-3), Fmi2Status::Ok);
            direct.do_step(torque(k), 1e-3).unwrap();
        }
    }
    let n = (STEPS + 1) as f64;
    for (i, e) in noise.iter().enumerate() {
        let want = if i < 3 { Q_NOISE } else { QD_NOISE };
        let mean = e.iter().sum::<f64>() / n;
        let std = (e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        println!(
            "output {}: sample std {std:.4e} (wanted {want:.1e}, ratio {:.4}), mean {mean:.2e}",
            OUTPUTS[i],
            std / want
        );
        assert!((std / want - 1.0).abs() < 0.10, "output {i}: std {std}");
        // Five standard errors of the mean.
        assert!(
            mean.abs() < 5.0 * want / n.sqrt(),
            "output {i}: mean {mean}"
        );
    }
    // The six channels are not copies of each other.
    assert_ne!(bits(&noise[0]), bits(&noise[1]));
}

#[test]
fn the_first_communication_point_is_noisy_and_reads_are_stable_between_steps() {
    let mut fmu = noisy(5);
    let at_start = fmu.get_real(&OUTPUTS).unwrap();
    let state = PlantState::default().to_array();
    assert!(at_start.iter().zip(state).all(|(m, x)| m != &x));
    for k in 0..50 {
        let first = fmu.get_real(&OUTPUTS).unwrap();
        fmu.get_real(&XYZ).unwrap();
        let second = fmu.get_real(&OUTPUTS).unwrap();
        // One at a time, in another order.
        let third: Vec<f64> = OUTPUTS
            .iter()
            .rev()
            .map(|&vr| fmu.get_real(&[vr]).unwrap()[0])
            .rev()
            .collect();
        assert_eq!(bits(&first), bits(&second), "step {k}");
        assert_eq!(bits(&first), bits(&third), "step {k}");
        // Setting the torque is no communication point either.
        fmu.set_real(&TAU, &torque(k));
        assert_eq!(bits(&first), bits(&fmu.get_real(&OUTPUTS).unwrap()));
        assert_eq!(fmu.do_step(k as f64 * 1e-3, 1e-3), Fmi2Status::Ok);
        assert_ne!(bits(&first), bits(&fmu.get_real(&OUTPUTS).unwrap()));
    }
}

#[test]
fn a_seed_gives_the_same_bits_in_two_instances_on_two_threads_and_after_reset() {
    let first = noisy_run(7, 300);
    let other = std::thread::spawn(|| noisy_run(7, 300)).join().unwrap();
    assert_eq!(bits(&first), bits(&other));
    // fmi2Reset goes back to the start values (no noise); the same parameters again give the
    // same run, because leaving initialization re-seeds.
    let mut fmu = noisy(7);
    run(&mut fmu, 0, 123);
    assert_eq!(fmu.reset(), Fmi2Status::Ok);
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(fmu.get_real(&NOISE).unwrap(), vec![0.0, 0.0]);
    assert_eq!(fmu.get_integer(&SEED).unwrap(), vec![0]);
    // Set in initialization mode this time (a parameter's start value is exact).
    assert_eq!(fmu.set_real(&NOISE, &[Q_NOISE, QD_NOISE]), Fmi2Status::Ok);
    assert_eq!(fmu.set_integer(&SEED, &[7]), Fmi2Status::Ok);
    assert_eq!(fmu.exit_initialization_mode(), Fmi2Status::Ok);
    let mut again = fmu.get_real(&OUTPUTS).unwrap();
    again.extend(run(&mut fmu, 0, 300));
    assert_eq!(bits(&first), bits(&again));
}

#[test]
fn two_seeds_give_different_noise() {
    let a = noisy_run(7, 100);
    let b = noisy_run(8, 100);
    let same = a.iter().zip(&b).filter(|(x, y)| x == y).count();
    assert_eq!(same, 0, "{same} of {} outputs equal", a.len());
}

#[test]
fn fmu_states_continue_the_identical_noise_sequence() {
    let reference = noisy_run(9, 300);
    let mut a = noisy(9);
    run(&mut a, 0, 100);
    let saved_outputs = a.get_real(&OUTPUTS).unwrap();
    let bytes = a.serialize_state().unwrap();
    // The instance itself goes on as the uninterrupted run.
    let later = run(&mut a, 100, 300);
    assert_eq!(bits(&later), bits(&reference[101 * 6..]));
    // Restored into the same instance (fmi2DeSerializeFMUstate, fmi2SetFMUstate): the reading
    // of the saved communication point and then the same sequence again.
    assert_eq!(a.restore_serialized(&bytes), Fmi2Status::Ok);
    assert_eq!(bits(&a.get_real(&OUTPUTS).unwrap()), bits(&saved_outputs));
    assert_eq!(bits(&run(&mut a, 100, 300)), bits(&later));
    // Restored into a fresh instance, which never saw a seed.
    let mut b = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    assert_eq!(b.restore_serialized(&bytes), Fmi2Status::Ok);
    assert_eq!(b.get_real(&NOISE).unwrap(), vec![Q_NOISE, QD_NOISE]);
    assert_eq!(b.get_integer(&SEED).unwrap(), vec![9]);
    assert_eq!(bits(&b.get_real(&OUTPUTS).unwrap()), bits(&saved_outputs));
    assert_eq!(bits(&run(&mut b, 100, 300)), bits(&later));
}

#[test]
fn model_exchange_outputs_stay_the_state() {
    let mut fmu = InProcess::<DeltaRobot>::instantiate(false, false).unwrap();
    initialize_with_noise(&mut fmu, Q_NOISE, QD_NOISE, 7);
    assert_eq!(fmu.enter_continuous_time_mode(), Fmi2Status::Ok);
    let x0 = fmu.get_continuous_states(6).unwrap();
    assert_eq!(bits(&x0), bits(&PlantState::default().to_array()));
    assert_eq!(bits(&fmu.get_real(&OUTPUTS).unwrap()), bits(&x0));
    let state = PlantState {
        q: [0.3, 0.35, 0.28],
        qd: [0.1, -0.2, 0.05],
    };
    for t in [1e-3, 2e-3] {
        assert_eq!(fmu.set_time(t), Fmi2Status::Ok);
        assert_eq!(fmu.set_continuous_states(&state.to_array()), Fmi2Status::Ok);
        assert_eq!(
            bits(&fmu.get_real(&OUTPUTS).unwrap()),
            bits(&state.to_array())
        );
        let dx = fmu.get_derivatives(6).unwrap();
        let want = Plant::default().derivatives(&state, [0.0; 3]).unwrap();
        assert_eq!(bits(&dx), bits(&want));
    }
}

#[test]
fn noise_parameters_are_checked_naming_them() {
    let cases: &[(Vr, f64, &str)] = &[
        (Vr::QNoise, -1e-4, "q_noise"),
        (Vr::QdNoise, -2e-2, "qd_noise"),
        (Vr::QNoise, f64::INFINITY, "q_noise"),
        (Vr::QdNoise, f64::NAN, "qd_noise"),
    ];
    for &(v, x, name) in cases {
        let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
        assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
        assert_eq!(fmu.set_real(&[v as u32], &[x]), Fmi2Status::Error, "{name}");
        let msg = fmu.last_message();
        assert!(msg.contains(name), "{name} = {x}: {msg}");
        // The old value stays.
        assert_eq!(fmu.get_real(&[v as u32]).unwrap(), vec![0.0]);
    }
    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    assert_eq!(fmu.set_integer(&SEED, &[-3]), Fmi2Status::Error);
    let msg = fmu.last_message();
    assert!(msg.contains("seed"), "{msg}");
    assert_eq!(fmu.get_integer(&SEED).unwrap(), vec![0]);
    // Zero and the largest seed are fine; after initialization the noise is fixed.
    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    initialize_with_noise(&mut fmu, 0.0, 0.0, i32::MAX);
    assert_eq!(fmu.set_real(&NOISE, &[1e-3, 1e-3]), Fmi2Status::Error);
}
