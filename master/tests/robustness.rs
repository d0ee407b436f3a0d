//! The robustness study (docs/model.md 3.7) on small settings: one row per controller and
//! scenario; a scenario that cannot run is marked failed and never scored; `master robustness`
//! reads the controllers of a finished tuning folder.

mod common;

use master::experiments::Context;
use master::experiments::robustness::{self, Controller, Gains, Scenario};

#[test]
fn the_scenarios_are_those_of_the_model() {
    let base = master::paper_system::paper(&common::fmu_dir());
    let all = robustness::scenarios(&base);
    let ids: Vec<&str> = all.iter().map(|s| s.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "nominal",
            "payload-0kg",
            "payload-2kg",
            "payload-3kg",
            "friction-x2",
            "friction-x4",
            "geometry",
            "noise",
            "delay",
            "sampling-2ms"
        ]
    );
    let friction = &all[5].set;
    assert!(
        friction.contains(&"plant.Fv=1.0".to_string()),
        "{friction:?}"
    );
    assert!(
        friction.contains(&"plant.Fc=1.8".to_string()),
        "{friction:?}"
    );
    let err = robustness::select(&all, &["no-such".to_string()]).unwrap_err();
    assert!(err.to_string().contains("unknown scenario"), "{err}");
    let some = robustness::select(&all, &["delay".to_string()]).unwrap();
    assert_eq!(some.len(), 2, "the nominal one always runs");
}

#[test]
fn a_failed_scenario_is_marked_failed_not_scored() {
    let base = master::paper_system::paper(&common::fmu_dir());
    let controllers = vec![
        Controller {
            name: robustness::IT2_MIN_F1.into(),
            gains: Gains::Fuzzy {
                alpha: Some(0.5),
                ku: 300.0,
                x: [30.0, 0.3, 3.0, 2.0],
            },
            fmu: None,
        },
        Controller {
            name: robustness::PSO_PID.into(),
            gains: Gains::Pid {
                gains: [15000.0, 20000.0, 150.0],
            },
            fmu: None,
        },
    ];
    let all = robustness::scenarios(&base);
    let mut scenarios = robustness::select(&all, &["payload-2kg".to_string()]).unwrap();
    scenarios.push(Scenario {
        id: "broken".into(),
        name: "a parameter the plant lacks".into(),
        set: vec!["plant.no_such_parameter=1".into()],
        algorithm: None,
    });
    let r = robustness::run(&base, &controllers, &scenarios, &Context::silent()).unwrap();
    let dir = common::scratch("robustness-failed");
    let layout = master::artifacts::Layout::new(&dir);
    master::artifacts::robustness::write(&layout, &r).unwrap();
    assert_eq!(r.rows.len(), controllers.len() * scenarios.len());
    for ctrl in &controllers {
        let nominal = r.row(&ctrl.name, "nominal").unwrap();
        assert!(nominal.completed);
        assert_eq!(nominal.f1_ratio, Some(1.0));
        let payload = r.row(&ctrl.name, "payload-2kg").unwrap();
        assert!(payload.completed && payload.f1.unwrap() > 0.0);
        let broken = r.row(&ctrl.name, "broken").unwrap();
        assert!(!broken.completed);
        assert!(
            broken
                .failure
                .as_deref()
                .unwrap()
                .contains("no_such_parameter")
        );
        assert_eq!(
            (broken.f1, broken.f2, broken.max_abs_error, broken.f1_ratio),
            (None, None, None, None)
        );
        let d = r
            .degradation
            .iter()
            .find(|d| d.controller == ctrl.name)
            .unwrap();
        assert_eq!((d.scenarios, d.failed), (2, 1));
        assert_eq!(d.worst_ratio, None, "a failed run is an unbounded ratio");
    }
    // The type-1 FLC is missing: no verdict is made up.
    assert_eq!(r.claim_holds, None);
    let csv = std::fs::read_to_string(layout.path("robustness.csv")).unwrap();
    for line in csv.lines().filter(|l| l.starts_with("broken,")) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[2], "false");
        assert!(f[3..7].iter().all(|v| v.is_empty()), "{line}");
    }
    let section = master::artifacts::robustness::report_section(&r, "");
    assert_eq!(section.matches("**failed**").count(), controllers.len());
    assert!(!section.contains("| 0.0000 |"), "a failed run shown as 0");
}

#[test]
fn robustness_command_reads_a_tuning_folder() {
    let out = common::scratch("robustness-cli");
    let run = |args: &[&str]| {
        let o = common::master_command(args, &out)
            .arg("--quiet")
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let nothing = common::master_command(&["robustness", "--quiet"], &out)
        .output()
        .unwrap();
    assert!(!nothing.status.success());
    assert!(String::from_utf8_lossy(&nothing.stderr).contains("no controllers"));
    run(&[
        "tune", "--pop", "10", "--gen", "2", "--alpha", "0.5", "--ku", "300",
    ]);
    let stdout = run(&["robustness", "--scenarios", "payload-3kg,delay"]);
    assert!(stdout.contains("verdict"), "{stdout}");
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("robustness.json")).unwrap())
            .unwrap();
    let controllers = r["controllers"].as_array().unwrap().len();
    assert!(controllers >= 1);
    assert_eq!(r["scenarios"].as_array().unwrap().len(), 3);
    assert_eq!(r["rows"].as_array().unwrap().len(), 3 * controllers);
    let md = std::fs::read_to_string(out.join("robustness.md")).unwrap();
    assert!(md.contains("![f1 / nominal f1 per scenario](robustness_f1_ratio.svg)"));
    assert!(out.join("robustness_f1_ratio.svg").is_file());
}
