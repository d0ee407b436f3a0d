//! Faulty FMUs: the test-only `faulty` FMU (fmu-faulty) inserted between controller.tau_1 and
//! plant.tau_1 of the paper's loop fails, hangs or crashes at a chosen step; `master simulate`
//! reports what happened and fails, and an isolated `master tune` survives crashing candidates.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;
use std::sync::OnceLock;

use common::{fmu_dir, scratch};

/// The faulty FMU, built and packed once into a scratch folder (never into the FMU directory).
fn faulty_fmu() -> PathBuf {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let dir = scratch("faulty-fmu");
        fmu_pack::build_and_pack_one("faulty", "fmu-faulty", &dir).expect("packing faulty.fmu")
    })
    .clone()
}

/// The paper's loop with `faulty` (these parameters) passing controller.tau_1 to plant.tau_1.
fn faulty_system(dir: &Path, parameters: &str) -> PathBuf {
    let fmus = fmu_dir();
    let mut text = master::paper_system::PAPER_SYSTEM.to_string();
    for id in ["it2flc_controller", "delta_robot", "delta_trajectory"] {
        let from = format!("path = \"{id}.fmu\"");
        let to = format!(
            "path = {:?}",
            fmus.join(format!("{id}.fmu")).display().to_string()
        );
        assert!(text.contains(&from));
        text = text.replace(&from, &to);
    }
    let plant = "[[fmu]]\nname = \"plant\"";
    let block = format!(
        "[[fmu]]\nname = \"faulty\"\npath = {:?}\n[fmu.parameters]\n{parameters}\n\n{plant}",
        faulty_fmu().display().to_string()
    );
    assert!(text.contains(plant));
    text = text.replacen(plant, &block, 1);
    let tau = "from = \"controller.tau_1\"\nto = \"plant.tau_1\"";
    assert!(text.contains(tau));
    text = text.replace(
        tau,
        "from = \"controller.tau_1\"\nto = \"faulty.u\"\n\n[[connection]]\nfrom = \"faulty.y\"\nto = \"plant.tau_1\"",
    );
    let path = dir.join("system.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn master(args: &[&str], out: &Path) -> Output {
    common::master_command(args, out).output().unwrap()
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// No temporary file is left in `dir`, and the JSON summary (if any) is whole.
fn no_half_written_files(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().to_string();
        assert!(!name.contains(".tmp"), "left over: {name}");
        if name.ends_with(".json") {
            let t = std::fs::read_to_string(dir.join(&name)).unwrap();
            serde_json::from_str::<serde_json::Value>(&t).unwrap();
        }
    }
}

/// `master simulate` of the faulty loop: fails, and its output contains every `expect`.
fn simulate_fault(name: &str, parameters: &str, extra: &[&str], expect: &[&str]) {
    let dir = scratch(&format!("faulty-simulate-{name}"));
    let system = faulty_system(&dir, parameters);
    let csv = dir.join("run.csv");
    let mut args = vec!["simulate", "--system", system.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = master(&args, &csv);
    let all = text(&o);
    assert!(!o.status.success(), "{name}: {all}");
    for e in expect {
        assert!(all.contains(e), "{name}: no {e:?} in:\n{all}");
    }
    no_half_written_files(&dir);
    if let Ok(summary) = std::fs::read_to_string(dir.join("run.csv.json")) {
        let v: serde_json::Value = serde_json::from_str(&summary).unwrap();
        assert_eq!(v["complete"], false, "{name}");
        assert!(v["error"].is_string(), "{name}");
    }
}

#[test]
fn error_fault_names_the_fmu_the_call_and_the_step() {
    simulate_fault(
        "error",
        "fault = 1\nfault_step = 1000",
        &[],
        &[
            "FMU \"faulty\": fmi2DoStep returned fmi2Error at t = 1",
            "injected fault at step 1000",
        ],
    );
}

#[test]
fn discard_with_terminated_ends_the_run_cleanly_and_fails_a_tuning_run() {
    // The layer discards the step and says fmi2Terminated: the FMU asks to end the simulation
    // (FMI 2.0 section 4.2.3). `simulate` ends there, as fmpy does, and says who ended it.
    let dir = scratch("faulty-simulate-discard");
    let system = faulty_system(&dir, "fault = 2\nfault_step = 1000");
    let csv = dir.join("run.csv");
    let o = master(&["simulate", "--system", system.to_str().unwrap()], &csv);
    let all = text(&o);
    assert!(o.status.success(), "{all}");
    assert!(
        all.contains("the FMU faulty asked to end the simulation at t = 1 s"),
        "{all}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.csv.json")).unwrap()).unwrap();
    assert_eq!(v["complete"], false);
    assert_eq!(v["terminated_by"], serde_json::json!(["faulty", 1.0]));
    assert_eq!(v["rows"], 1001);
    no_half_written_files(&dir);
    // A run that ended before the stop time is no score: a problem's tuning counts it failed.
    let problem = dir.join("problem.toml");
    std::fs::write(
        &problem,
        "[[variable]]\nvar = \"controller.Kp\"\nlower = 10.0\nupper = 70.0\n\
         [[objective]]\nmeasure = \"iae\"\nsignal = [\"plant.q_1\"]\nreference = [\"trajectory.q_ref_1\"]\n",
    )
    .unwrap();
    let out = dir.join("tuned");
    let o = master(
        &[
            "tune",
            "--problem",
            problem.to_str().unwrap(),
            "--system",
            system.to_str().unwrap(),
            "--pop",
            "4",
            "--gen",
            "1",
            "--quiet",
        ],
        &out,
    );
    let all = text(&o);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("problem_summary.json")).unwrap())
            .unwrap_or_else(|e| panic!("{e}: {all}"));
    assert_eq!(summary["failures"], 4, "{summary}");
    let reasons = summary["failure_reasons"].to_string();
    assert!(reasons.contains("asked to end the simulation"), "{reasons}");
}

#[test]
fn nan_output_is_refused_by_the_layer_and_reported_by_get_real() {
    simulate_fault(
        "nan",
        "fault = 3\nfault_step = 1000",
        &[],
        &["FMU \"faulty\": fmi2GetReal returned fmi2Error", "\"y\""],
    );
}

#[test]
fn hang_is_killed_at_the_run_timeout() {
    let start = std::time::Instant::now();
    simulate_fault(
        "sleep",
        "fault = 4\nfault_step = 10\nsleep_seconds = 60.0",
        &["--run-timeout", "3"],
        &["no result within the run timeout of 3 s"],
    );
    assert!(start.elapsed().as_secs_f64() < 30.0);
}

#[test]
fn abort_is_reported_with_the_signal_and_the_step() {
    simulate_fault(
        "abort",
        "fault = 5\nfault_step = 1000",
        &[],
        &[
            "killed by signal 6 (SIGABRT) in communication step 1000",
            "FMUs not built by this project: faulty",
        ],
    );
}

#[test]
fn segfault_is_reported_with_the_signal_and_the_step() {
    simulate_fault(
        "segfault",
        "fault = 6\nfault_step = 1000",
        &[],
        &[
            "killed by signal 11 (SIGSEGV) in communication step 1000",
            "FMUs not built by this project: faulty",
        ],
    );
}

#[test]
fn isolated_and_in_process_simulate_give_identical_csvs() {
    let dir = scratch("faulty-identical");
    let runs = [
        ("in.csv", vec!["simulate"]),
        ("iso.csv", vec!["simulate", "--isolate"]),
    ];
    for (file, args) in &runs {
        let o = master(args, &dir.join(file));
        assert!(o.status.success(), "{}", text(&o));
    }
    let a = std::fs::read(dir.join("in.csv")).unwrap();
    let b = std::fs::read(dir.join("iso.csv")).unwrap();
    assert!(a == b, "the CSVs differ");
    // The clean pass-through changes nothing either (isolated by default: not ours).
    let system = faulty_system(&dir, "fault = 0");
    let o = master(
        &["simulate", "--system", system.to_str().unwrap()],
        &dir.join("pass.csv"),
    );
    assert!(o.status.success(), "{}", text(&o));
    let c = std::fs::read(dir.join("pass.csv")).unwrap();
    assert!(a == c, "the pass-through changes the run");
}

/// A small isolated tuning of the faulty loop; returns its summary. It runs with a temporary
/// folder of its own, which must be empty at the end: the FMUs that the master and its workers
/// (also those killed by a signal) unpacked are removed.
fn tune(name: &str, parameters: &str, mode: &[&str]) -> serde_json::Value {
    let dir = scratch(&format!("faulty-tune-{name}"));
    let system = faulty_system(&dir, parameters);
    let out = dir.join("out");
    let tmp = dir.join("tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    let mut args = vec!["tune", "--system", system.to_str().unwrap()];
    args.extend(mode);
    args.extend([
        "--pop",
        "8",
        "--gen",
        "2",
        "--alpha",
        "0.5",
        "--ku",
        "44",
        "--threads",
        "2",
        "--quiet",
    ]);
    let mut child = common::master_command(&args, &out)
        .env("TMPDIR", &tmp)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // A tuning that ignores its run timeout would hang here for as long as its FMU sleeps.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(240);
    while child.try_wait().unwrap().is_none() {
        if std::time::Instant::now() > deadline {
            child.kill().unwrap();
            let o = child.wait_with_output().unwrap();
            panic!("{name}: no end after 240 s: {}", text(&o));
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{name}: {}", text(&o));
    let left: Vec<_> = std::fs::read_dir(&tmp)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(
        left.is_empty(),
        "{name}: left in the temporary folder: {left:?}"
    );
    let s = std::fs::read_to_string(out.join("it2_summary.json")).unwrap();
    serde_json::from_str(&s).unwrap()
}

/// The runs of a tuning summary that failed for a reason containing `text`.
fn failures_of(summary: &serde_json::Value, text: &str) -> u64 {
    summary["failure_reasons"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["reason"].as_str().unwrap().contains(text))
        .map(|r| r["count"].as_u64().unwrap())
        .sum()
}

/// From step 10 on, the faulty FMU fires when |tau_1| reaches 6.8 N m: 3 of the 16 candidates
/// of this tuning (the most aggressive gains) do, the others never.
const THRESHOLD: &str = "threshold = 6.8\nfault_step = 10";

#[test]
fn isolated_tuning_survives_crashing_candidates() {
    let crashing = tune(
        "segfault",
        &format!("fault = 6\n{THRESHOLD}"),
        &["--isolate"],
    );
    // The same candidates fail cleanly (fmi2Error at the same step) in process.
    let failing = tune(
        "error",
        &format!("fault = 1\n{THRESHOLD}"),
        &["--in-process"],
    );
    let reasons = crashing["failure_reasons"].as_array().unwrap();
    let crashed = failures_of(&crashing, "SIGSEGV");
    let evaluations = crashing["evaluations"].as_u64().unwrap();
    assert!(
        crashed > 0 && crashed < evaluations,
        "{crashed} of {evaluations} crashed: {reasons:?}"
    );
    let example = reasons[0]["examples"][0][1].as_str().unwrap();
    assert!(example.contains("in communication step"), "{example}");
    let failed: u64 = failing["failure_reasons"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["count"].as_u64().unwrap())
        .sum();
    assert_eq!(crashed, failed);
    assert_eq!(crashing["failures"], failing["failures"]);
    assert_eq!(crashing["pareto"], failing["pareto"]);
    assert_eq!(crashing["hypervolume"], failing["hypervolume"]);
    assert!(!crashing["pareto"].as_array().unwrap().is_empty());
}

/// `--run-timeout` (like `--isolate` and `--in-process`) holds for a tuning too: the candidates
/// whose runs hang are killed at 2 s and fail, instead of running through their 60 s sleep
/// (the evaluators were once made before the command's isolation settings were applied).
#[test]
fn a_tuning_kills_hanging_runs_at_its_run_timeout() {
    let start = std::time::Instant::now();
    let hanging = tune(
        "sleep",
        &format!("fault = 4\nsleep_seconds = 60.0\n{THRESHOLD}"),
        &["--run-timeout", "2"],
    );
    let elapsed = start.elapsed().as_secs_f64();
    let timed_out = failures_of(&hanging, "run timeout of 2 s");
    assert!(
        timed_out > 0,
        "no run timed out: {:?}",
        hanging["failure_reasons"]
    );
    assert!(elapsed < 50.0, "the tuning took {elapsed} s");
}

/// A robust tuning's summary says why its runs failed, as the nominal one does (it had no
/// `failure_reasons` while they were patched into the nominal summary after the fact).
#[test]
fn a_robust_tuning_summary_has_the_failure_reasons_of_its_scenarios() {
    let dir = scratch("faulty-robust-reasons");
    let scenarios = dir.join("scenarios.toml");
    std::fs::write(
        &scenarios,
        "[[scenario]]\nid = \"nominal\"\nname = \"nominal\"\nset = []\n\n\
         [[scenario]]\nid = \"short-rods\"\nname = \"rods too short to reach\"\n\
         set = [\"plant.l_rod=0.3\"]\n",
    )
    .unwrap();
    let out = dir.join("out");
    let o = master(
        &[
            "tune",
            "--scenarios",
            scenarios.to_str().unwrap(),
            "--pop",
            "4",
            "--gen",
            "1",
            "--alpha",
            "0.5",
            "--ku",
            "44",
            "--set",
            "master.stop_time=0.5",
            "--quiet",
        ],
        &out,
    );
    let all = text(&o);
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("it2_robust_summary.json"))
            .unwrap_or_else(|e| panic!("{e}: {all}")),
    )
    .unwrap();
    let reasons = summary["failure_reasons"]
        .as_array()
        .unwrap_or_else(|| panic!("{summary}"));
    assert!(!reasons.is_empty(), "{summary}");
    let counted: u64 = reasons.iter().map(|r| r["count"].as_u64().unwrap()).sum();
    assert!(
        counted >= 4,
        "every candidate failed in the short-rods scenario: {summary}"
    );
}
