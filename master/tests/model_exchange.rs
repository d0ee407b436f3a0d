//! Model Exchange in the master (docs/model-exchange.md): the test-only `events` FMU
//! (fmu-events: bouncing ball, stair, apex step events) against its analytic event times with
//! every solver, its terminate request and faults, and the paper's loop with the plant as
//! Model Exchange against the Co-Simulation loop.

mod common;

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use common::{fmu_dir, scratch};
use cosim::runner::{RunResult, Runner, StepControl, System};
use cosim::system::{Origin, SystemConfig};

/// The events FMU, built and packed once into a scratch folder.
fn events_fmu() -> PathBuf {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let dir = scratch("events-fmu");
        fmu_pack::build_and_pack_one("events", "fmu-events", &dir).expect("packing events.fmu")
    })
    .clone()
}

const G: f64 = 9.81;
const E: f64 = 0.7;
const H0: f64 = 1.0;
const V_MIN: f64 = 0.1;
const STAIR: f64 = 0.2505;

/// The analytic bounces from rest at H0: (time, upward speed after it), the last one resting.
fn analytic_bounces() -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut v = (2.0 * G * H0).sqrt();
    let mut t = v / G;
    loop {
        let after = E * v;
        if after < V_MIN {
            out.push((t, 0.0));
            return out;
        }
        out.push((t, after));
        t += 2.0 * after / G;
        v = after;
    }
}

/// A system of the events FMU alone with these `[[fmu]]` keys and parameters.
fn events_system(keys: &str, parameters: &str, stop: f64) -> SystemConfig {
    let text = format!(
        "stop_time = {stop}\nstep = 0.001\n\n[[fmu]]\nname = \"ball\"\npath = {:?}\n{keys}\n\
         [fmu.parameters]\nstair_period = {STAIR}\n{parameters}\n\n\
         [[record]]\nvar = \"ball.h\"\n[[record]]\nvar = \"ball.v\"\n\
         [[record]]\nvar = \"ball.bounces\"\n[[record]]\nvar = \"ball.bounce_time\"\n\
         [[record]]\nvar = \"ball.bounce_speed\"\n[[record]]\nvar = \"ball.stair\"\n\
         [[record]]\nvar = \"ball.stair_time\"\n[[record]]\nvar = \"ball.apexes\"\n",
        events_fmu().display().to_string()
    );
    SystemConfig::parse(
        &text,
        Origin {
            label: "events test system".into(),
            base_dir: PathBuf::new(),
        },
    )
    .unwrap()
}

fn run(config: SystemConfig) -> RunResult {
    let system = Arc::new(System::new(config).unwrap());
    let mut runner = Runner::new(system).unwrap();
    runner.run(&[], &mut |_, _| StepControl::Continue)
}

/// Each bounce as the FMU recorded it: (time, speed after), read from the rows where the
/// bounce count grows; and the largest errors against the analytic bounces.
fn bounce_errors(r: &RunResult) -> (usize, f64, f64) {
    let count = r.column("ball.bounces").unwrap();
    let time = r.column("ball.bounce_time").unwrap();
    let speed = r.column("ball.bounce_speed").unwrap();
    let exact = analytic_bounces();
    let (mut n, mut dt, mut dv) = (0, 0.0_f64, 0.0_f64);
    for k in 1..count.len() {
        if count[k] > count[k - 1] {
            assert_eq!(
                count[k],
                count[k - 1] + 1.0,
                "two bounces in one step at row {k}"
            );
            let (t, v) = exact[n];
            dt = dt.max((time[k] - t).abs());
            dv = dv.max((speed[k] - v).abs());
            n += 1;
        }
    }
    (n, dt, dv)
}

/// The stair: its time events are reached exactly, and every row shows the steps due at or
/// before its time (an event between two rows shows in the next).
fn check_stair(r: &RunResult) {
    let t = r.column("time").unwrap();
    let stair = r.column("ball.stair").unwrap();
    let stair_time = r.column("ball.stair_time").unwrap();
    for k in 0..t.len() {
        // The steps due at or before the row's time, in the FMU's arithmetic (k * period).
        let mut due = 0.0;
        while (due + 1.0) * STAIR <= t[k] {
            due += 1.0;
        }
        assert_eq!(stair[k], due, "stair at t = {}", t[k]);
        if due > 0.0 {
            assert!(
                (stair_time[k] - due * STAIR).abs() < 1e-12,
                "stair event {due} at {} instead of {}",
                stair_time[k],
                due * STAIR
            );
        }
    }
}

#[test]
fn bounce_and_stair_events_match_the_analytic_times_with_every_solver() {
    let exact = analytic_bounces();
    assert_eq!(exact.len(), 11);
    for (keys, tol_t, tol_v) in [
        // RK4 is exact on the parabola, so only the root location errs.
        (
            "interface = \"model-exchange\"\nsolver = \"rk4\"\nh_max = 0.001",
            1e-9,
            1e-9,
        ),
        (
            "solver = \"tsit45\"\nrtol = 1e-10\natol = 1e-10",
            1e-9,
            1e-8,
        ),
        // The default: tsit45 at rtol 1e-8.
        ("", 1e-8, 1e-7),
        // Euler is first order: only the count and a coarse agreement.
        ("solver = \"euler\"\nh_max = 0.0001", 1e-2, 1e-2),
    ] {
        let r = run(events_system(keys, "", 4.0));
        assert!(r.complete, "{keys}: {:?}", r.error);
        let (n, dt, dv) = bounce_errors(&r);
        println!("{keys:?}: {n} bounces, time error {dt:e} s, speed error {dv:e} m/s");
        assert_eq!(n, exact.len(), "{keys}");
        assert!(dt < tol_t, "{keys}: bounce time error {dt:e}");
        assert!(dv < tol_v, "{keys}: bounce speed error {dv:e}");
        check_stair(&r);
        // The ball rests after the last bounce.
        let h = r.column("ball.h").unwrap();
        assert_eq!(*h.last().unwrap(), 0.0, "{keys}");
        // One step event per apex (each bounce but the last, whose apex comes before 4 s).
        let apexes = r.column("ball.apexes").unwrap();
        assert_eq!(*apexes.last().unwrap(), (exact.len() - 1) as f64, "{keys}");
    }
}

#[test]
fn the_states_between_events_follow_the_parabola() {
    let r = run(events_system("solver = \"rk4\"", "", 1.0));
    assert!(r.complete);
    let exact = analytic_bounces();
    let (t1, v1) = exact[0];
    let t = r.column("time").unwrap();
    let h = r.column("ball.h").unwrap();
    let v = r.column("ball.v").unwrap();
    for k in 0..t.len() {
        let (he, ve) = if t[k] < t1 {
            (H0 - 0.5 * G * t[k] * t[k], -G * t[k])
        } else {
            let s = t[k] - t1;
            (v1 * s - 0.5 * G * s * s, v1 - G * s)
        };
        assert!((h[k] - he).abs() < 1e-9, "h at {}: {} vs {he}", t[k], h[k]);
        assert!((v[k] - ve).abs() < 1e-9, "v at {}: {} vs {ve}", t[k], v[k]);
    }
}

#[test]
fn a_terminate_request_ends_the_run_cleanly() {
    let exact = analytic_bounces();
    for solver in ["rk4", "tsit45"] {
        let r = run(events_system(
            &format!("solver = \"{solver}\""),
            "max_bounces = 3",
            4.0,
        ));
        assert!(r.error.is_none(), "{:?}", r.error);
        assert!(!r.complete);
        let (fmu, t) = r.terminated_by.clone().unwrap();
        assert_eq!(fmu, "ball");
        // The step from t holds the third bounce.
        let t3 = exact[2].0;
        assert!(
            t < t3 && t3 <= t + 0.001 + 1e-12,
            "{solver}: ended at {t}, bounce at {t3}"
        );
        assert_eq!(r.n_rows(), (t / 0.001).round() as usize + 1);
    }
}

fn error_of(config: SystemConfig) -> String {
    match System::new(config) {
        Err(e) => e.to_string(),
        Ok(system) => {
            let mut runner = Runner::new(Arc::new(system)).unwrap();
            let r = runner.run(&[], &mut |_, _| StepControl::Continue);
            r.error.expect("the run should fail").to_string()
        }
    }
}

#[test]
fn errors_name_the_fmu_the_call_and_the_time() {
    let e = error_of(events_system("interface = \"co-simulation\"", "", 1.0));
    assert!(
        e.contains("FMU \"ball\"") && e.contains("does not offer") && e.contains("co-simulation"),
        "{e}"
    );
    let e = error_of(events_system("", "endless_events = 1", 1.0));
    assert!(
        e.contains("FMU \"ball\": fmi2NewDiscreteStates at t = 0")
            && e.contains("did not settle")
            && e.contains("100 iterations"),
        "{e}"
    );
    // The adaptive solver cannot follow 1 / (0.5 - t)^2 near t = 0.5.
    let e = error_of(events_system("", "singular_at = 0.5", 1.0));
    assert!(
        e.contains("FMU \"ball\"") && e.contains("at t = 0.49"),
        "{e}"
    );
    assert!(e.contains("fmi2GetDerivatives"), "{e}");
    // A fixed step lands on t = 0.5 itself, where the FMU refuses the infinite derivative.
    let e = error_of(events_system("solver = \"rk4\"", "singular_at = 0.5", 1.0));
    assert!(
        e.contains("FMU \"ball\": fmi2GetDerivatives returned fmi2Error at t = 0.5"),
        "{e}"
    );
    // Settings that do not apply are refused naming the key.
    let bad = SystemConfig::parse(
        &format!(
            "stop_time = 1\nstep = 0.001\n[[fmu]]\nname = \"ball\"\npath = {:?}\n\
             solver = \"rk4\"\nrtol = 1e-6\n",
            events_fmu().display().to_string()
        ),
        Origin::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(bad.contains("rtol applies to the adaptive solver"), "{bad}");
}

/// The paper's loop (embedded system) with the plant's `[[fmu]]` given these keys.
fn paper_loop(dir: &Path, plant_keys: &str) -> SystemConfig {
    let fmus = fmu_dir();
    let mut text = master::paper_system::PAPER_SYSTEM.to_string();
    for id in ["it2flc_controller", "delta_robot", "delta_trajectory"] {
        let from = format!("path = \"{id}.fmu\"");
        let to = format!(
            "path = {:?}",
            fmus.join(format!("{id}.fmu")).display().to_string()
        );
        text = text.replace(&from, &to);
    }
    let plant = format!(
        "path = {:?}",
        fmus.join("delta_robot.fmu").display().to_string()
    );
    assert!(text.contains(&plant));
    text = text.replacen(&plant, &format!("{plant}\n{plant_keys}"), 1);
    let path = dir.join("system.toml");
    std::fs::write(&path, &text).unwrap();
    SystemConfig::from_file(&path).unwrap()
}

fn q_columns(r: &RunResult) -> Vec<Vec<f64>> {
    let names: Vec<String> = r
        .columns
        .iter()
        .filter(|c| c.starts_with("plant.q_") || c.starts_with("q_"))
        .cloned()
        .collect();
    assert!(
        !names.is_empty(),
        "no joint angle columns in {:?}",
        r.columns
    );
    names.iter().map(|c| r.column(c).unwrap()).collect()
}

fn largest_difference(a: &RunResult, b: &RunResult) -> f64 {
    let (qa, qb) = (q_columns(a), q_columns(b));
    assert_eq!(qa.len(), qb.len());
    let mut d = 0.0_f64;
    for (x, y) in qa.iter().zip(&qb) {
        assert_eq!(x.len(), y.len());
        for (u, v) in x.iter().zip(y) {
            d = d.max((u - v).abs());
        }
    }
    d
}

#[test]
fn the_paper_loop_with_the_plant_as_model_exchange_equals_the_co_simulation_loop() {
    let dir = scratch("me-paper-loop");
    let cs = run(paper_loop(&dir, ""));
    assert!(cs.complete, "{:?}", cs.error);
    let rk4 = run(paper_loop(
        &dir,
        "interface = \"model-exchange\"\nsolver = \"rk4\"\nh_max = 0.001",
    ));
    assert!(rk4.complete, "{:?}", rk4.error);
    let d_rk4 = largest_difference(&cs, &rk4);
    let tsit = run(paper_loop(
        &dir,
        "interface = \"model-exchange\"\nrtol = 1e-10\natol = 1e-10",
    ));
    assert!(tsit.complete, "{:?}", tsit.error);
    let d_tsit = largest_difference(&cs, &tsit);
    // The converged reference: rk4 at a tenth of the step, and tsit45 ten times tighter.
    let fine = run(paper_loop(
        &dir,
        "interface = \"model-exchange\"\nsolver = \"rk4\"\nh_max = 0.0001",
    ));
    assert!(fine.complete, "{:?}", fine.error);
    let tight = run(paper_loop(
        &dir,
        "interface = \"model-exchange\"\nrtol = 1e-12\natol = 1e-12",
    ));
    assert!(tight.complete, "{:?}", tight.error);
    let (d_fine_cs, d_fine_tsit, d_tight_tsit) = (
        largest_difference(&cs, &fine),
        largest_difference(&fine, &tsit),
        largest_difference(&tight, &tsit),
    );
    println!(
        "ME rk4 vs CS: {d_rk4:e} rad; ME tsit45 rtol 1e-10 vs CS: {d_tsit:e} rad; \
         rk4 h_max 0.1 ms vs CS: {d_fine_cs:e}; vs tsit45 rtol 1e-10: {d_fine_tsit:e}; \
         tsit45 rtol 1e-12 vs 1e-10: {d_tight_tsit:e}"
    );
    // rk4 at the plant's own h_max is the Co-Simulation loop, to the bit.
    assert!(d_rk4 <= 1e-12, "rk4: {d_rk4:e} rad");
    // The adaptive solver converges: at rtol 1e-10 it is within 1e-9 rad of rk4 at a tenth
    // of the step and of itself at rtol 1e-12.
    assert!(
        d_fine_tsit <= 1e-9,
        "tsit45 vs rk4 at 0.1 ms: {d_fine_tsit:e} rad"
    );
    assert!(
        d_tight_tsit <= 1e-9,
        "tsit45 1e-10 vs 1e-12: {d_tight_tsit:e} rad"
    );
    // What separates it from the Co-Simulation loop is that loop's own RK4 truncation error at
    // 1 ms (about 2.8e-7 rad in the closed loop, docs/model-exchange.md 6), not the solver.
    assert!(d_tsit <= 1e-6, "tsit45: {d_tsit:e} rad");
    assert!((d_tsit - d_fine_cs).abs() <= 1e-9);
    assert!(d_tsit > 0.0);
}
