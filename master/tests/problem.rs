//! The problem file (docs/problems.md): the shipped paper problems measure the paper's f1, f2 and
//! the largest joint error bit for bit as the hand-written objectives do, the early stop stops
//! at the same row, and a problem that cannot be evaluated is refused with its key and line.

mod common;

use std::sync::Arc;

use cosim::runner::{ParamValue, Runner, StepControl, System};
use master::experiments::Evaluator;
use master::objectives::{self, ItaeAccumulator, ObjectiveColumns};
use master::problem::{self, Measure, Problem, Scale};

fn paper_system() -> System {
    System::new(master::paper_system::paper(&common::fmu_dir())).unwrap()
}

fn refused(text: &str) -> String {
    match Problem::parse(text, "test.toml") {
        Ok(p) => panic!("accepted: {p:?}"),
        Err(e) => e.to_string(),
    }
}

const VARIABLE: &str = "[[variable]]\nvar = \"controller.Kp\"\nlower = 1.0\nupper = 2.0\n";

#[test]
fn the_paper_problems_read_as_the_paper_states_them() {
    let p = Problem::parse(problem::PAPER, "paper.toml").unwrap();
    let names: Vec<&str> = p.variables.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["Kp", "Kd", "Ki", "Ka"]);
    let bounds: Vec<(f64, f64)> = p.variables.iter().map(|v| (v.lower, v.upper)).collect();
    assert_eq!(bounds, [(10.0, 70.0), (0.0, 5.0), (0.0, 5.0), (0.0, 5.0)]);
    assert!(p.variables.iter().all(|v| v.scale == Scale::Linear));
    let objectives: Vec<(&str, Measure, Option<f64>)> = p
        .objectives
        .iter()
        .map(|o| (o.name.as_str(), o.measure, o.upper))
        .collect();
    assert_eq!(
        objectives,
        [
            ("f1", Measure::Itae, Some(10.0)),
            ("f2", Measure::MeanAbs, Some(20.0))
        ]
    );
    assert_eq!(p.n_constraints(), 2);
    let stop = p.early_stop.as_ref().unwrap();
    assert_eq!((stop.objective, stop.above), (0, 10.0));
    assert!(p.system.is_none());

    // The file and the paper's facts (master::paper) say the same.
    assert_eq!(names, master::paper::GAINS);
    let (lo, hi) = master::paper::GAIN_BOUNDS;
    assert_eq!(bounds, (0..4).map(|i| (lo[i], hi[i])).collect::<Vec<_>>());
    assert_eq!(
        p.objectives
            .iter()
            .map(|o| o.upper.unwrap())
            .collect::<Vec<_>>(),
        master::paper::LIMITS
    );
    assert_eq!(stop.above, master::paper::LIMITS[0]);

    let usable = Problem::parse(problem::PAPER_USABLE, "paper_usable.toml").unwrap();
    assert_eq!(usable.variables, p.variables);
    assert_eq!(usable.objectives, p.objectives);
    assert_eq!(usable.constraints.len(), 3);
    for (i, c) in usable.constraints.iter().enumerate() {
        assert_eq!(c.measure, Measure::MaxAbs);
        assert_eq!(c.signal, [format!("plant.q_{}", i + 1)]);
        assert_eq!(c.upper, Some(master::paper::USABLE_MAX_ERROR));
        assert_eq!(c.upper, Some(1f64.to_radians()));
    }
    assert_eq!(usable.n_constraints(), 5);
}

/// f1, f2 and the largest joint error of `run` by the problem and by the hand-written code.
fn compare(p: &Problem, resolved: &problem::Resolved, run: &cosim::runner::RunResult) {
    let columns = ObjectiveColumns::find(&run.columns).unwrap();
    let expected = objectives::compute(run, &columns);
    let measured = resolved.measure(run);
    assert_eq!(
        measured.objectives[0].to_bits(),
        expected.f1.to_bits(),
        "f1"
    );
    assert_eq!(
        measured.objectives[1].to_bits(),
        expected.f2.to_bits(),
        "f2"
    );
    let largest = measured.constraints.iter().copied().fold(0.0, f64::max);
    let max_error = objectives::max_error_after(run, &columns, 0.0);
    assert_eq!(largest.to_bits(), max_error.to_bits(), "max |e|");
    assert_eq!(measured.constraints.len(), 3);
    // The optimiser sees today's constraints [f1 - 10, f2 - 20] and then the usable ones.
    let e = p.evaluation(Some(&measured), 1.0, false);
    assert_eq!(e.f, vec![expected.f1, expected.f2]);
    assert_eq!(e.g[0].to_bits(), (expected.f1 - 10.0).to_bits());
    assert_eq!(e.g[1].to_bits(), (expected.f2 - 20.0).to_bits());
    for i in 0..3 {
        assert_eq!(e.g[2 + i], measured.constraints[i] - 1f64.to_radians());
    }
}

#[test]
fn the_paper_problem_measures_f1_f2_and_the_largest_error_bit_for_bit() {
    let system = paper_system();
    let p = Problem::parse(problem::PAPER_USABLE, "paper_usable.toml").unwrap();
    // Every signal of the paper problem is recorded already: the system is unchanged.
    let config = p.prepare(&system).unwrap();
    assert_eq!(&config, system.config());
    let resolved = p.resolve(&system).unwrap();
    let system = Arc::new(system);
    let mut runner = Runner::new(Arc::clone(&system)).unwrap();
    // The problem's evaluator, whose runs record only the columns the criteria read.
    let evaluator = Evaluator::for_problem(Arc::clone(&system), &p, false).unwrap();
    let handle = |n: &str| system.parameter(&format!("controller.{n}")).unwrap();
    // The default gains, a good compromise, and aggressive gains that fail the f1 limit.
    for gains in [
        None,
        Some([40.0, 1.0, 2.0, 0.5]),
        Some([70.0, 0.0, 5.0, 5.0]),
        Some([10.0, 5.0, 0.0, 0.0]),
    ] {
        let set: Vec<_> = gains
            .map(|g| {
                ["Kp", "Kd", "Ki", "Ka"]
                    .iter()
                    .zip(g)
                    .map(|(n, v)| (handle(n), ParamValue::Real(v)))
                    .collect()
            })
            .unwrap_or_default();
        let run = runner.run(&set, &mut |_, _| StepControl::Continue);
        assert!(run.complete, "{:?}: {:?}", gains, run.error);
        compare(&p, &resolved, &run);
        let scored = evaluator.evaluate_problem(&set);
        assert_eq!(scored.rows, 4001);
        let bits = |m: &problem::Measured| {
            let all = m.objectives.iter().chain(&m.constraints);
            all.map(|x| x.to_bits()).collect::<Vec<_>>()
        };
        let measured = scored.measured.expect("a complete run is measured");
        assert_eq!(bits(&measured), bits(&resolved.measure(&run)), "{gains:?}");

        // The early stop stops on the same row as the hand-written ITAE accumulator.
        let columns = ObjectiveColumns::find(&run.columns).unwrap();
        let mut by_hand = ItaeAccumulator::default();
        let mut by_problem = resolved.objectives[0].running();
        for k in 0..run.n_rows() {
            let row = run.row(k);
            let e: f64 = (0..3)
                .map(|i| (row[columns.q_ref[i]] - row[columns.q[i]]).abs())
                .sum();
            by_hand.push(row[0], e);
            by_problem.push(row);
            assert_eq!(
                by_hand.value.to_bits(),
                by_problem.value.to_bits(),
                "row {k}"
            );
        }
        // A partial run (as an early stop leaves it) is measured as the hand-written code does.
        let n = run.columns.len();
        let partial = cosim::runner::RunResult {
            columns: run.columns.clone(),
            data: run.data[..n * 1234].to_vec(),
            complete: false,
            stopped_by_observer: true,
            error: None,
            terminated_by: None,
        };
        compare(&p, &resolved, &partial);
    }
}

#[test]
fn scores_follow_the_paper_rules_for_failed_and_stopped_runs() {
    let p = Problem::parse(problem::PAPER, "paper.toml").unwrap();
    let failed = p.evaluation(None, 0.25, false);
    assert_eq!(failed.f, vec![1e6 * 1.75, 1e6]);
    assert_eq!(failed.g, vec![1000.0 * 1.75, 0.0]);
    let nan = problem::Measured {
        objectives: vec![f64::NAN, 1.0],
        constraints: vec![],
    };
    let (a, b) = (
        p.evaluation(Some(&nan), 1.0, false),
        p.evaluation(None, 1.0, false),
    );
    assert_eq!((a.f, a.g), (b.f, b.g));
    let stopped = problem::Measured {
        objectives: vec![10.5, 3.0],
        constraints: vec![],
    };
    let e = p.evaluation(Some(&stopped), 0.4, true);
    assert_eq!(e.g, vec![10.5 - 10.0 + 10.0 * (1.0 - 0.4), 3.0 - 20.0]);
}

#[test]
fn a_problem_that_cannot_be_evaluated_is_refused_naming_the_key_and_its_line() {
    let objective = "[[objective]]\nname = \"e\"\nmeasure = \"iae\"\nsignal = [\"plant.q_1\"]\n";
    // lower > upper, on line 3 of the text.
    let m = refused("[[variable]]\nvar = \"controller.Kp\"\nlower = 3.0\nupper = 2.0\n");
    assert!(
        m.contains("line 3, `lower`") && m.contains("above upper"),
        "{m}"
    );
    let m = refused(&format!("{VARIABLE}{objective}").replace("\"iae\"", "\"iea\""));
    assert!(
        m.contains("line 7, `measure`") && m.contains("unknown measure"),
        "{m}"
    );
    let m = refused(&format!("{VARIABLE}{objective}reference = [1.0, 2.0]\n"));
    assert!(
        m.contains("line 9, `reference`") && m.contains("2 references for 1"),
        "{m}"
    );
    let m = refused(&format!("{VARIABLE}{objective}upper = nan\n"));
    assert!(
        m.contains("line 9, `upper`") && m.contains("not a finite"),
        "{m}"
    );
    let m = refused(&format!(
        "{VARIABLE}{}\n[early_stop]\nobjective = \"e\"\nabove = 1.0\n",
        objective.replace("iae", "max_abs")
    ));
    assert!(
        m.contains("line 11, `objective`") && m.contains("can decrease"),
        "{m}"
    );
    let m = refused(&format!(
        "{VARIABLE}{objective}\n[early_stop]\nobjective = \"f\"\nabove = 1.0\n"
    ));
    assert!(m.contains("no objective is named \"f\""), "{m}");
    let log = VARIABLE
        .replace("upper = 2.0", "upper = 2.0\nscale = \"log\"")
        .replace("1.0", "0.0");
    let m = refused(&format!("{log}{objective}"));
    assert!(
        m.contains("line 3, `lower`") && m.contains("log scale"),
        "{m}"
    );
    let m = refused(&format!("{VARIABLE}{objective}tolerance = 1\n"));
    assert!(m.contains("tolerance") && m.contains("line 9"), "{m}");
    let m = refused(VARIABLE);
    assert!(m.contains("no [[objective]]"), "{m}");
    let m = refused(&format!(
        "{VARIABLE}{objective}[[constraint]]\nmeasure = \"max_abs\"\nsignal = [\"plant.q_1\"]\n"
    ));
    assert!(m.contains("neither upper nor lower"), "{m}");
}

#[test]
fn a_problem_is_checked_against_its_system_before_anything_runs() {
    let system = paper_system();
    let check = |variable: &str, signal: &str| {
        let text = format!(
            "[[variable]]\nvar = \"{variable}\"\nlower = 0.0\nupper = 1.0\n\
             [[objective]]\nmeasure = \"iae\"\nsignal = [\"{signal}\"]\n"
        );
        Problem::parse(&text, "t.toml")
            .unwrap()
            .prepare(&system)
            .map_err(|e| e.to_string())
    };
    let m = check("controller.Kq", "plant.q_1").unwrap_err();
    assert!(
        m.contains("controller.Kq") && m.contains("no variable named"),
        "{m}"
    );
    let m = check("regulator.Kp", "plant.q_1").unwrap_err();
    assert!(m.contains("no FMU named \"regulator\""), "{m}");
    let m = check("plant.q0_1", "plant.q_1").unwrap_err();
    assert!(
        m.contains("set by the connection from trajectory.q_ref_1"),
        "{m}"
    );
    let m = check("plant.q_1", "plant.q_1").unwrap_err();
    assert!(m.contains("not a parameter"), "{m}");
    let m = check("controller.Kp", "plant.qq").unwrap_err();
    assert!(m.contains("signal \"plant.qq\""), "{m}");
    // A signal that the system does not record is added to its recorded columns.
    let config = check("controller.Kp", "controller.qd_ref_1").unwrap();
    assert_eq!(config.record.len(), system.config().record.len() + 1);
    assert_eq!(config.record.last().unwrap().var, "controller.qd_ref_1");
}
