//! Bad input gets a clear error naming the file and the variable; an FMU failing mid-run stops
//! the run with its message and keeps the partial result, marked incomplete.

mod common;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use cosim::runner::{ParamValue, Runner, StepControl, System};
use cosim::system::{Interface, Origin, SystemConfig};

fn paper_with(edit: impl FnOnce(&mut SystemConfig)) -> SystemConfig {
    let mut c = master::paper_system::paper(&common::fmu_dir());
    edit(&mut c);
    c
}

fn error_of(config: SystemConfig) -> String {
    System::new(config)
        .map(|_| ())
        .expect_err("the system must be refused")
        .to_string()
}

/// Copies an .fmu, each entry passed through `entry(name, bytes)` (`None` leaves it out).
fn rewritten_fmu(src: &Path, dst: &Path, entry: impl Fn(&str, Vec<u8>) -> Option<Vec<u8>>) {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(src).unwrap()).unwrap();
    let mut out = zip::ZipWriter::new(std::fs::File::create(dst).unwrap());
    for i in 0..archive.len() {
        let mut f = archive.by_index(i).unwrap();
        let name = f.name().unwrap().to_string();
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut f, &mut bytes).unwrap();
        if let Some(bytes) = entry(&name, bytes) {
            out.start_file(name, zip::write::SimpleFileOptions::default())
                .unwrap();
            out.write_all(&bytes).unwrap();
        }
    }
    out.finish().unwrap();
}

/// Copies an .fmu with its modelDescription.xml passed through `edit`.
fn edited_fmu(src: &Path, dst: &Path, edit: impl Fn(String) -> String) {
    rewritten_fmu(src, dst, |name, bytes| {
        Some(if name == "modelDescription.xml" {
            edit(String::from_utf8(bytes).unwrap()).into_bytes()
        } else {
            bytes
        })
    });
}

fn with_plant_at(path: PathBuf) -> SystemConfig {
    paper_with(|c| c.fmu[1].path = path)
}

#[test]
fn missing_corrupt_and_wrong_fmus_are_refused_naming_the_file() {
    let dir = common::scratch("errors-fmus");
    let missing = dir.join("nowhere.fmu");
    let e = error_of(with_plant_at(missing.clone()));
    assert!(
        e.contains("nowhere.fmu") && e.contains("no such FMU file"),
        "{e}"
    );

    let corrupt = dir.join("corrupt.fmu");
    std::fs::write(&corrupt, b"this is not a zip archive").unwrap();
    let e = error_of(with_plant_at(corrupt));
    assert!(
        e.contains("corrupt.fmu") && e.contains("not a readable FMU archive"),
        "{e}"
    );

    let plant = common::fmu_dir().join("delta_robot.fmu");
    let no_description = dir.join("no_description.fmu");
    rewritten_fmu(&plant, &no_description, |name, bytes| {
        (name != "modelDescription.xml").then_some(bytes)
    });
    let e = error_of(with_plant_at(no_description));
    assert!(
        e.contains("no_description.fmu") && e.contains("no modelDescription.xml"),
        "{e}"
    );

    let fmi3 = dir.join("fmi3.fmu");
    edited_fmu(&plant, &fmi3, |x| {
        x.replace("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"")
    });
    let e = error_of(with_plant_at(fmi3));
    assert!(
        e.contains("fmi3.fmu") && e.contains("fmiVersion is \"3.0\""),
        "{e}"
    );

    // Without an element: an FMU that offers only Model Exchange runs as Model Exchange by
    // default (docs/model-exchange.md 1); asking it for Co-Simulation is refused naming the
    // file; an FMU that offers neither is refused when loaded.
    let without = |x: &str, element: &str| {
        let start = x.find(element).unwrap();
        let end = start + x[start..].find("/>").unwrap() + 2;
        format!("{}{}", &x[..start], &x[end..])
    };
    let me_only = dir.join("me_only.fmu");
    edited_fmu(&plant, &me_only, |x| without(&x, "<CoSimulation"));
    System::new(with_plant_at(me_only.clone()))
        .expect("a plant that offers only Model Exchange runs as Model Exchange");
    let e = error_of(paper_with(|c| {
        c.fmu[1].path = me_only;
        c.fmu[1].interface = Some(Interface::CoSimulation);
    }));
    assert!(
        e.contains("me_only.fmu")
            && e.contains(
                "interface = \"co-simulation\" was asked for, but the FMU does not offer it"
            ),
        "{e}"
    );
    let neither = dir.join("neither.fmu");
    edited_fmu(&plant, &neither, |x| {
        without(&without(&x, "<CoSimulation"), "<ModelExchange")
    });
    let e = error_of(with_plant_at(neither));
    assert!(
        e.contains("neither.fmu") && e.contains("offers neither Co-Simulation nor Model Exchange"),
        "{e}"
    );
}

#[test]
fn bad_connections_name_the_variable() {
    let e = error_of(paper_with(|c| {
        c.connection[0].to = "controller.q_ref_9".into()
    }));
    assert!(e.contains("has no variable named \"q_ref_9\""), "{e}");
    let e = error_of(paper_with(|c| c.connection[12].to = "plant.x".into()));
    assert!(
        e.contains("\"plant.x\" is a output variable, not an input or a parameter"),
        "{e}"
    );
    let e = error_of(paper_with(|c| {
        c.connection[6].from = "controller.q_1".into()
    }));
    assert!(
        e.contains("\"controller.q_1\" is a input variable, not an output")
            || e.contains("not an output"),
        "{e}"
    );
    let e = error_of(paper_with(|c| {
        c.fmu[0]
            .parameters
            .insert("mode".into(), toml::Value::Float(0.5));
    }));
    assert!(e.contains("controller.mode is of type Integer"), "{e}");
    let e = error_of(paper_with(|c| {
        c.connection[1].from = "plant.nonsense".into()
    }));
    assert!(e.contains("no variable named \"nonsense\""), "{e}");
    let e = error_of(paper_with(|c| c.connection[2].to = "robot.tau_1".into()));
    assert!(e.contains("no FMU named \"robot\""), "{e}");
    let e = error_of(paper_with(|c| {
        c.connection[3].to = "controller.q_ref_1".into()
    }));
    assert!(e.contains("connected twice"), "{e}");
    // A type mismatch between an output and an input of another type.
    let bad = "start_time = 0.0\nstop_time = 1.0\nstep = 0.001\n[[fmu]]\nname = \"c\"\npath = \"it2flc_controller.fmu\"\n[[fmu]]\nname = \"p\"\npath = \"delta_robot.fmu\"\n[[connection]]\nfrom = \"p.q_1\"\nto = \"c.mode\"\n";
    let config = SystemConfig::parse(
        bad,
        Origin {
            label: "bad.toml".into(),
            base_dir: common::fmu_dir(),
        },
    )
    .unwrap();
    let e = error_of(config);
    assert!(
        e.contains("bad.toml") && (e.contains("not an input") || e.contains("type")),
        "{e}"
    );
    // Syntax and unknown keys in a file are reported with the file name.
    let e = SystemConfig::parse(
        "stop_time = 1\nstep = 0.1\nfmus = []\n",
        Origin {
            label: "typo.toml".into(),
            base_dir: ".".into(),
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("typo.toml") && e.contains("fmus"), "{e}");
}

#[test]
fn an_fmu_error_mid_run_stops_with_its_message_and_keeps_the_partial_result() {
    let system = Arc::new(System::new(master::paper_system::paper(&common::fmu_dir())).unwrap());
    let l_rod = system.parameter("trajectory.l_rod").unwrap();
    let mut runner = Runner::new(Arc::clone(&system)).unwrap();
    // Rods too short for the path: the trajectory FMU cannot invert a point after about 0.95 s
    // and returns fmi2Error.
    let run = runner.run(&[(l_rod, ParamValue::Real(0.38))], &mut |_, _| {
        StepControl::Continue
    });
    assert!(!run.complete);
    let e = run.error.as_ref().unwrap().to_string();
    assert!(
        e.contains("FMU \"trajectory\": fmi2DoStep returned fmi2Error"),
        "{e}"
    );
    assert!(
        e.contains("cannot be reached"),
        "the FMU's message is shown: {e}"
    );
    assert!(run.n_rows() > 10 && run.n_rows() < 4001, "{}", run.n_rows());
    assert!(run.data.iter().all(|x| x.is_finite()));
    // The runner recovers with reset for the next run.
    let ok = runner.run(&[], &mut |_, _| StepControl::Continue);
    assert!(ok.complete, "{:?}", ok.error);
}

#[test]
fn the_command_line_marks_a_failed_run_incomplete_and_writes_whole_files() {
    let dir = common::scratch("errors-cli");
    let out = dir.join("run.csv");
    let status = common::master_command(&["simulate", "--set", "trajectory.l_rod=0.38"], &out)
        .output()
        .unwrap();
    assert!(!status.status.success());
    let stderr = String::from_utf8_lossy(&status.stderr);
    assert!(stderr.contains("fmi2DoStep returned fmi2Error"), "{stderr}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.csv.json")).unwrap()).unwrap();
    assert_eq!(summary["complete"], false);
    assert!(summary["error"].as_str().unwrap().contains("trajectory"));
    // A run that stopped has no objectives, in the file and on the screen.
    assert!(
        summary["f1"].is_null() && summary["f2"].is_null(),
        "{summary}"
    );
    let stdout = String::from_utf8_lossy(&status.stdout);
    assert!(!stdout.contains("f1 (ITAE)"), "{stdout}");
    let csv = std::fs::read_to_string(&out).unwrap();
    let rows = csv.lines().count() - 1;
    assert_eq!(rows as u64, summary["rows"].as_u64().unwrap());
    assert!(csv.ends_with('\n'));
    // No temporary files are left behind.
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
    // Unknown parameter names on the command line are named.
    let bad = common::master_command(
        &["simulate", "--set", "controller.Kq=3"],
        &dir.join("bad.csv"),
    )
    .output()
    .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("no variable named \"Kq\""));
}

#[test]
fn outside_its_workspace_the_master_never_builds_and_names_the_packing_command() {
    // An installed binary (here: run from a folder outside the workspace, without --fmu-dir)
    // looks for its FMUs in `fmu` beside the executable and, when they are missing, says how
    // to make them instead of running cargo on a source tree that may not exist.
    let outside = std::env::temp_dir().join(format!("master-outside-{}", std::process::id()));
    std::fs::create_dir_all(&outside).unwrap();
    let exe_fmu_dir = Path::new(env!("CARGO_BIN_EXE_master"))
        .parent()
        .unwrap()
        .join("fmu");
    assert!(
        !exe_fmu_dir.exists(),
        "{} must not exist for this test",
        exe_fmu_dir.display()
    );
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_master"))
        .args(["simulate", "--out"])
        .arg(outside.join("run.csv"))
        .current_dir(&outside)
        .output()
        .unwrap();
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("no such FMU file") && stderr.contains("cargo run --release -p fmu-pack"),
        "{stderr}"
    );
    assert!(!stderr.contains("building and packing"), "{stderr}");
    let pack = std::process::Command::new(env!("CARGO_BIN_EXE_master"))
        .args(["pack", "--fmu-dir"])
        .arg(outside.join("fmu"))
        .current_dir(&outside)
        .output()
        .unwrap();
    assert!(!pack.status.success());
    assert!(
        String::from_utf8_lossy(&pack.stderr).contains("packing needs the project's sources"),
        "{}",
        String::from_utf8_lossy(&pack.stderr)
    );
    assert!(!outside.join("fmu").exists() && !outside.join("run.csv").exists());
    std::fs::remove_dir_all(&outside).unwrap();
}

#[test]
fn non_finite_values_are_refused_before_anything_runs() {
    let dir = common::scratch("errors-nan");
    for (set, named) in [
        ("controller.Kp=NaN", "controller.Kp"),
        ("controller.Kp=inf", "controller.Kp"),
        ("plant.m_payload=-inf", "plant.m_payload"),
        ("master.step=nan", "master.step"),
    ] {
        let out = dir.join("run.csv");
        let run = common::master_command(&["simulate", "--set", set], &out)
            .output()
            .unwrap();
        assert!(!run.status.success(), "{set}");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(
            stderr.contains(named) && stderr.contains("not a finite number"),
            "{set}: {stderr}"
        );
        assert!(!out.exists() && !dir.join("run.csv.json").exists(), "{set}");
    }
    // The same in a system file.
    let mut c = master::paper_system::paper(&common::fmu_dir());
    c.fmu[0]
        .parameters
        .insert("Ki".into(), toml::Value::Float(f64::NAN));
    let text = toml::to_string(&c).unwrap();
    let e = SystemConfig::parse(
        &text,
        Origin {
            label: "nan.toml".into(),
            base_dir: common::fmu_dir(),
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("nan.toml") && e.contains("controller.Ki = NaN is not a finite number"),
        "{e}"
    );
}

#[test]
fn a_closed_stdout_ends_the_master_quietly() {
    // `master system | head -1`: the reader goes away after one line; the master stops without
    // a panic message and with success, as command-line tools do.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_master"))
        .arg("system")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{:?}: {stderr}", out.status);
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// A step or stop time that would give no step, a fraction of a step, or more steps than a run
/// may have is refused up front, in short numbers, by every command that takes one; nothing is
/// written.
#[test]
fn step_counts_out_of_bounds_are_refused_before_anything_runs() {
    let dir = common::scratch("errors-steps");
    for (args, expect) in [
        (
            vec!["simulate", "--set", "master.stop_time=1e12"],
            "1e15 communication steps of 0.001 s from 0 to 1e12 s: more than the 10000000",
        ),
        (
            vec!["simulate", "--set", "master.step=1e-300"],
            "steps of 1e-300 s from 0 to 4 s: more than the 10000000",
        ),
        (
            vec!["simulate", "--set", "master.step=10"],
            "step = 10 s is longer than the run from 0 to 4 s",
        ),
        (
            vec!["simulate", "--set", "master.step=0.0015"],
            "not a whole number of steps of 0.0015 s (2666.6666666666665); the nearest stop \
             times are 3.999 and 4.0005 s",
        ),
        (
            vec!["export-ssp", "--set", "master.step=1e-300"],
            "more than the 10000000",
        ),
        (
            vec![
                "evaluate",
                "--set",
                "master.step=2.5",
                "--candidates",
                "none.csv",
            ],
            "not a whole number of steps of 2.5 s",
        ),
        (
            vec!["reference", "--step", "1e-300"],
            "more than the 10000000",
        ),
    ] {
        let out = dir.join("out.file");
        let mut command = common::master_command(&args, &out);
        if args[0] == "reference" {
            // reference takes no --fmu-dir
            command = std::process::Command::new(env!("CARGO_BIN_EXE_master"));
            command.args(&args).arg("--out").arg(&out);
        }
        let run = command.output().unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "{args:?}");
        assert!(stderr.contains(expect), "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?}");
    }
}

/// Values that would be silently overridden, or that no run can use, are refused before
/// anything runs, naming what is wrong; nothing is written.
#[test]
fn values_that_would_be_ignored_or_cannot_run_are_refused_up_front() {
    let dir = common::scratch("errors-refused");
    let candidates = dir.join("candidates.csv");
    std::fs::write(&candidates, "Kp,Kd,Ki,Ka\n30,1,1,1\n").unwrap();
    let c = candidates.to_str().unwrap();
    let scenarios = dir.join("typo.toml");
    std::fs::write(
        &scenarios,
        "[[scenario]]\nid = \"a\"\nname = \"A\"\nsett = [\"plant.m_payload=2\"]\n",
    )
    .unwrap();
    let s = scenarios.to_str().unwrap();
    for (args, expect) in [
        (
            vec!["simulate", "--set", "plant.q0_1=0.5"],
            "plant.q0_1 is given a value, but the connection trajectory.q_ref_1 -> plant.q0_1",
        ),
        (
            vec!["evaluate", "--candidates", c, "--set", "controller.Kp=33"],
            "controller.Kp is given a value",
        ),
        (
            vec!["evaluate", "--candidates", c, "--set", "controller.Ku=100"],
            "controller.Ku is given a value",
        ),
        (
            vec!["evaluate", "--candidates", c, "--scenarios", s],
            "unknown field `sett`",
        ),
        (
            vec!["evaluate", "--candidates", c, "--alpha", "2"],
            "2 is outside [0, 1]",
        ),
        (
            vec!["evaluate", "--candidates", c, "--ku", "NaN"],
            "NaN must be a finite positive number",
        ),
        (
            vec!["tune", "--pop", "100000000000"],
            "100000000000 is outside 2 to 100000",
        ),
        (
            vec!["evaluate", "--candidates", c, "--threads", "0"],
            "0 is outside 1 to",
        ),
        (
            vec!["simulate", "--run-timeout", "1e300"],
            "1e300 is outside (0, 1e6] seconds",
        ),
    ] {
        let out = dir.join("out");
        let run = common::master_command(&args, &out).output().unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "{args:?}");
        assert!(stderr.contains(expect), "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

/// A tuning in which every closed loop failed has no result: it exits with an error that points
/// to the reasons in its summary.
#[test]
fn a_tuning_whose_every_run_failed_is_an_error() {
    let dir = common::scratch("errors-all-failed");
    let out = dir.join("out");
    let run = common::master_command(
        &[
            "tune",
            "--quiet",
            "--pop",
            "4",
            "--gen",
            "1",
            "--alpha",
            "0.5",
            "--ku",
            "44",
            "--set",
            "plant.l_rod=0.3",
        ],
        &out,
    )
    .output()
    .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success(), "{stderr}");
    assert!(
        stderr.contains("every one of the 4 closed loops failed")
            && stderr.contains("failure_reasons"),
        "{stderr}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("it2_summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["failures"], 4);
    assert!(!summary["failure_reasons"].as_array().unwrap().is_empty());
}

/// `tune` takes alpha and Ku from the sweep in --out only when that sweep was made for the same
/// system; for another one it refuses, instead of tuning another loop's Ku.
#[test]
fn tune_refuses_the_alpha_and_ku_of_a_sweep_of_another_system() {
    let dir = common::scratch("errors-sweep-system");
    let out = dir.join("out");
    let short = ["--set", "master.stop_time=0.5"];
    let mut sweep = vec!["sweep", "--alpha-step", "1"];
    sweep.extend(short);
    common::run_master(&sweep, &out);
    let mut same = vec!["tune", "--pop", "4", "--gen", "1"];
    same.extend(short);
    let said = common::run_master(&same, &out);
    assert!(said.contains("(from sweep.json)"), "{said}");
    let other = common::master_command(&["tune", "--quiet", "--pop", "4", "--gen", "1"], &out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&other.stderr);
    assert!(!other.status.success(), "{stderr}");
    assert!(
        stderr.contains("this sweep was made for another system"),
        "{stderr}"
    );
}
