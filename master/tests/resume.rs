//! `tune --resume` after a SIGKILL at several moments ends at the front and the statistics
//! (evaluations, early stops, failures, steps) of an uninterrupted run, with no temporary left;
//! resuming a finished run rewrites every file identically.

mod common;

use std::collections::BTreeMap;
use std::path::Path;
use std::time::{Duration, Instant};

const ARGS: [&str; 9] = [
    "tune", "--pop", "12", "--gen", "6", "--alpha", "0.5", "--ku", "4",
];

fn tune(out: &Path, resume: bool) {
    let mut args = ARGS.to_vec();
    if resume {
        args.push("--resume");
    }
    let o = common::master_command(&args, out)
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn statistics(out: &Path) -> serde_json::Value {
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("it2_summary.json")).unwrap())
            .unwrap();
    serde_json::json!({
        "evaluations": s["evaluations"],
        "early_stops": s["early_stops"],
        "failures": s["failures"],
        "steps": s["steps"],
        "hypervolume": s["hypervolume"],
    })
}

fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

fn checkpoint_generation(out: &Path) -> Option<u64> {
    let text = std::fs::read_to_string(out.join("it2_checkpoint.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v["state"]["generation"].as_u64()
}

#[test]
fn sigkill_then_resume_keeps_the_front_and_every_statistic() {
    let full = common::scratch("resume-full");
    tune(&full, false);
    let want = statistics(&full);
    // Ku 4 is weak: some runs stop early, so every counter is exercised.
    assert!(want["early_stops"].as_u64().unwrap() > 0, "{want}");
    assert_eq!(want["evaluations"], 72);
    let front = std::fs::read(full.join("it2_pareto.csv")).unwrap();
    // Resuming the finished run changes nothing.
    let before = files(&full);
    tune(&full, true);
    assert_eq!(
        files(&full),
        before,
        "resuming a finished run rewrote a file differently"
    );
    for after in [1, 3, 5] {
        let out = common::scratch(&format!("resume-kill-{after}"));
        let mut child = common::master_command(&ARGS, &out)
            .arg("--quiet")
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let started = Instant::now();
        let killed_at = loop {
            if let Some(g) = checkpoint_generation(&out).filter(|&g| g >= after) {
                child.kill().unwrap(); // SIGKILL
                break g;
            }
            if let Some(status) = child.try_wait().unwrap() {
                panic!("the run ended ({status}) before generation {after} was seen");
            }
            assert!(
                started.elapsed() < Duration::from_secs(120),
                "no checkpoint"
            );
            std::thread::sleep(Duration::from_millis(2));
        };
        child.wait().unwrap();
        let seen = checkpoint_generation(&out).unwrap();
        assert!(seen >= killed_at, "{seen} {killed_at}");
        tune(&out, true);
        assert_eq!(
            std::fs::read(out.join("it2_pareto.csv")).unwrap(),
            front,
            "killed after generation {seen}"
        );
        assert_eq!(statistics(&out), want, "killed after generation {seen}");
        for name in files(&out).keys() {
            assert!(!name.ends_with(".tmp"), "{name} left after the resume");
        }
    }
}
