//! The paper's closed loop through FMI against the same loop calling the libraries directly.

mod common;

use std::sync::Arc;

use cosim::runner::{ParamValue, Runner, StepControl, System};
use it2_fuzzy::TypeReducer;
use master::direct::DirectLoop;
use master::objectives::{self, ObjectiveColumns};

fn paper_system() -> Arc<System> {
    Arc::new(System::new(master::paper_system::paper(&common::fmu_dir())).unwrap())
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn fmi_loop_equals_direct_loop_to_1e_12() {
    let system = paper_system();
    let mut runner = Runner::new(Arc::clone(&system)).unwrap();
    let fmi = runner.run(&[], &mut |_, _| StepControl::Continue);
    assert!(fmi.complete, "{:?}", fmi.error);
    let direct = DirectLoop::default().run();
    assert!(direct.complete, "{:?}", direct.error);
    assert_eq!(fmi.columns, direct.columns);
    assert_eq!(fmi.n_rows(), 4001);
    let d = max_diff(&fmi.data, &direct.data);
    eprintln!("FMI loop vs direct loop, default parameters: max |difference| = {d:e}");
    assert!(d <= 1e-12, "FMI and direct loops differ by {d}");

    // With other gains, another reducer and alpha, through parameters set per run.
    let set = [
        (
            system.parameter("controller.alpha").unwrap(),
            ParamValue::Real(0.3),
        ),
        (
            system.parameter("controller.Kp").unwrap(),
            ParamValue::Real(20.0),
        ),
        (
            system.parameter("controller.Ki").unwrap(),
            ParamValue::Real(1.0),
        ),
        (
            system.parameter("controller.type_reducer").unwrap(),
            ParamValue::Integer(2),
        ),
    ];
    let fmi = runner.run(&set, &mut |_, _| StepControl::Continue);
    let mut direct = DirectLoop::default();
    direct.controller.alpha = 0.3;
    direct.controller.kp = 20.0;
    direct.controller.ki = 1.0;
    direct.controller.type_reducer = TypeReducer::Eiasc;
    let direct = direct.run();
    let d = max_diff(&fmi.data, &direct.data);
    assert!(
        d <= 1e-12,
        "FMI and direct loops differ by {d} with modified parameters"
    );
}

#[test]
fn reset_between_runs_reproduces_the_run_and_threads_do_not_interfere() {
    let system = paper_system();
    let mut runner = Runner::new(Arc::clone(&system)).unwrap();
    let first = runner.run(&[], &mut |_, _| StepControl::Continue);
    let again = runner.run(&[], &mut |_, _| StepControl::Continue);
    assert_eq!(first.data, again.data);
    let kp = system.parameter("controller.Kp").unwrap();
    let handles: Vec<_> = [10.0, 30.0]
        .into_iter()
        .map(|k| {
            let system = Arc::clone(&system);
            std::thread::spawn(move || {
                let mut r = Runner::new(system).unwrap();
                r.run(&[(kp, ParamValue::Real(k))], &mut |_, _| {
                    StepControl::Continue
                })
                .data
            })
        })
        .collect();
    let parallel: Vec<Vec<f64>> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    let seq30 = runner.run(&[(kp, ParamValue::Real(30.0))], &mut |_, _| {
        StepControl::Continue
    });
    let seq10 = runner.run(&[(kp, ParamValue::Real(10.0))], &mut |_, _| {
        StepControl::Continue
    });
    assert_eq!(parallel[0], seq10.data);
    assert_eq!(parallel[1], seq30.data);
    assert_ne!(seq10.data, seq30.data);
}

#[test]
fn the_paper_loop_tracks_with_the_default_gains() {
    let system = paper_system();
    let mut runner = Runner::new(system).unwrap();
    let run = runner.run(&[], &mut |_, _| StepControl::Continue);
    let c = ObjectiveColumns::find(&run.columns).unwrap();
    let worst = objectives::max_error_after(&run, &c, 0.5);
    assert!(worst < 0.05, "joint error after 0.5 s: {worst} rad");
    let o = objectives::compute(&run, &c);
    // The magnitudes of the paper's Table 2 (its plant differs: not the same numbers).
    assert!(o.f1 > 0.0 && o.f1 < 10.0, "{o:?}");
    assert!(o.f2 > 5.0 && o.f2 < 20.0, "{o:?}");
}

#[test]
fn an_observer_can_stop_a_run_early() {
    let system = paper_system();
    let mut runner = Runner::new(system).unwrap();
    let run = runner.run(&[], &mut |k, _| {
        if k == 99 {
            StepControl::Stop
        } else {
            StepControl::Continue
        }
    });
    assert!(!run.complete && run.stopped_by_observer && run.error.is_none());
    assert_eq!(run.n_rows(), 100);
}

#[test]
fn jacobi_applies_the_torque_one_step_later() {
    let system = paper_system();
    let mut config = system.config().clone();
    config.algorithm = cosim::system::Algorithm::Jacobi;
    let jacobi = Arc::new(System::new(config).unwrap());
    let gs = Runner::new(system)
        .unwrap()
        .run(&[], &mut |_, _| StepControl::Continue);
    let j = Runner::new(jacobi)
        .unwrap()
        .run(&[], &mut |_, _| StepControl::Continue);
    assert!(j.complete);
    let c = gs.columns.iter().position(|c| c == "q_1").unwrap();
    // Same start, then the loops drift apart a little but both track.
    assert_eq!(gs.row(0)[c], j.row(0)[c]);
    assert_ne!(gs.row(10)[c], j.row(10)[c]);
    let cols = ObjectiveColumns::find(&j.columns).unwrap();
    assert!(objectives::max_error_after(&j, &cols, 0.5) < 0.05);
}

#[test]
fn a_system_recording_fewer_columns_records_the_same_bits() {
    let system = paper_system();
    let full = Runner::new(Arc::clone(&system))
        .unwrap()
        .run(&[], &mut |_, _| StepControl::Continue);
    // Out of the system's order, and without the columns that alone need x, y, z and U read.
    let names = ["tau_2", "q_ref_1", "q_1"];
    let fewer = Arc::new(system.recording(&names).unwrap());
    assert_eq!(fewer.columns(), names);
    let run = Runner::new(fewer)
        .unwrap()
        .run(&[], &mut |_, _| StepControl::Continue);
    assert!(run.complete, "{:?}", run.error);
    assert_eq!(run.columns, ["time", "tau_2", "q_ref_1", "q_1"]);
    for name in run.columns.clone() {
        assert_eq!(run.column(&name), full.column(&name), "column {name}");
    }
    let e = system.recording(&["q_1", "nope"]).unwrap_err().to_string();
    assert!(e.contains("records no column \"nope\""), "{e}");
}

#[test]
fn an_evaluation_scores_the_same_bits_as_the_fully_recorded_run() {
    // The evaluator runs the system recording only the objectives' columns (docs/model.md 4.4).
    let system = paper_system();
    let evaluator = master::experiments::Evaluator::new(Arc::clone(&system), None).unwrap();
    let h = master::experiments::ControllerHandles::new(&evaluator).unwrap();
    let settings = h.fuzzy(Some(0.5), 44.0, [10.2423, 0.2419, 0.3440, 0.7715]);
    let outcome = evaluator.evaluate(&settings);
    let full = evaluator.simulate(&settings).unwrap();
    assert_eq!(full.columns.len(), 19, "simulate records every column");
    let c = ObjectiveColumns::find(&full.columns).unwrap();
    let o = objectives::compute(&full, &c);
    assert_eq!(outcome.objectives.f1.to_bits(), o.f1.to_bits());
    assert_eq!(outcome.objectives.f2.to_bits(), o.f2.to_bits());
    assert_eq!(outcome.objectives.rows, 4001);
    let worst = objectives::max_error_after(&full, &c, f64::NEG_INFINITY);
    assert_eq!(outcome.max_abs_error.to_bits(), worst.to_bits());
}
