//! The direct closed loop (three controllers, the plant's RK4, the trajectory) against a frozen
//! copy of its trajectories made before the arithmetic was optimised (`golden/frozen_loops.txt`,
//! written by the code of main at 58788fc): at several parameter sets (alpha 0, 0.5, 0.55, 1,
//! saturating torques, a loop that leaves its workspace, the PID mode) every recorded value
//! must lie within 1e-12 of the frozen one relative to its column's magnitude, f1 and f2 within
//! 1e-12 relative, and the test says which loops are bit for bit the frozen ones.
//!
//! `FROZEN_LOOPS_WRITE=1 cargo test -p master --test frozen_loops` rewrites the file from the
//! current code (only to be done with the code the copy is meant to freeze).

use std::fmt::Write as _;

use it2_fuzzy::controller::{ControllerMode, ControllerParams};
use master::direct::DirectLoop;
use master::objectives::{self, ObjectiveColumns};

const FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/frozen_loops.txt");
/// Every this many rows of a loop is stored (and row N).
const STRIDE: usize = 50;

fn cases() -> Vec<(&'static str, DirectLoop)> {
    let fuzzy = |alpha: f64, ku: f64, kp: f64, kd: f64, ki: f64, ka: f64| DirectLoop {
        controller: ControllerParams {
            alpha,
            ku,
            kp,
            kd,
            ki,
            ka,
            ..ControllerParams::default()
        },
        ..DirectLoop::default()
    };
    vec![
        ("default", DirectLoop::default()),
        ("alpha0_type1", fuzzy(0.0, 273.7, 70.0, 0.1492, 5.0, 4.999)),
        ("alpha0.5_ku44", fuzzy(0.5, 44.0, 70.0, 2.961, 5.0, 5.0)),
        (
            "alpha0.55_ku368",
            fuzzy(0.55, 368.3, 19.19, 0.09039, 4.888, 5.0),
        ),
        ("alpha1_ku5000", fuzzy(1.0, 5000.0, 1.0, 1.0, 0.0, 1.0)),
        (
            "step1_alpha0.5_ku655",
            fuzzy(0.5, 655.2, 1.0, 1.0, 0.0, 1.0),
        ),
        ("saturating_ku2000", fuzzy(0.3, 2000.0, 70.0, 5.0, 5.0, 5.0)),
        ("sagging_ku1", fuzzy(0.5, 1.0, 1.0, 1.0, 0.0, 1.0)),
        ("unstable_ku1e4", fuzzy(0.0, 1e4, 70.0, 5.0, 5.0, 5.0)),
        (
            "pid",
            DirectLoop {
                controller: ControllerParams {
                    mode: ControllerMode::Pid,
                    pid_kp: 2e4,
                    pid_ki: 8e4,
                    pid_kd: 36.28,
                    ..ControllerParams::default()
                },
                ..DirectLoop::default()
            },
        ),
    ]
}

/// FNV-1a over the bits of every value.
fn digest(data: &[f64]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for v in data {
        for b in v.to_bits().to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

struct Loop {
    name: String,
    complete: bool,
    rows: usize,
    digest: u64,
    f1: f64,
    f2: f64,
    /// `(row index, the row's values)`.
    samples: Vec<(usize, Vec<f64>)>,
}

fn run(name: &str, l: &DirectLoop) -> Loop {
    let r = l.run();
    let width = r.columns.len();
    let rows = r.data.len() / width;
    let c = ObjectiveColumns::find(&r.columns).unwrap();
    let o = objectives::compute(&r, &c);
    let samples = (0..rows)
        .filter(|k| k % STRIDE == 0 || *k + 1 == rows)
        .map(|k| (k, r.data[k * width..(k + 1) * width].to_vec()))
        .collect();
    Loop {
        name: name.to_string(),
        complete: r.complete,
        rows,
        digest: digest(&r.data),
        f1: o.f1,
        f2: o.f2,
        samples,
    }
}

fn render(loops: &[Loop]) -> String {
    let mut s = String::new();
    for l in loops {
        let _ = writeln!(
            s,
            "loop {} complete {} rows {} digest {:016x} f1 {:016x} f2 {:016x}",
            l.name,
            l.complete,
            l.rows,
            l.digest,
            l.f1.to_bits(),
            l.f2.to_bits()
        );
        for (k, row) in &l.samples {
            let _ = write!(s, "{k}");
            for v in row {
                let _ = write!(s, " {:016x}", v.to_bits());
            }
            s.push('\n');
        }
    }
    s
}

fn parse(text: &str) -> Vec<Loop> {
    let mut loops: Vec<Loop> = Vec::new();
    let hex = |w: &str| f64::from_bits(u64::from_str_radix(w, 16).unwrap());
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        if w[0] == "loop" {
            loops.push(Loop {
                name: w[1].to_string(),
                complete: w[3] == "true",
                rows: w[5].parse().unwrap(),
                digest: u64::from_str_radix(w[7], 16).unwrap(),
                f1: hex(w[9]),
                f2: hex(w[11]),
                samples: Vec::new(),
            });
        } else {
            let row = w[1..].iter().map(|v| hex(v)).collect();
            loops
                .last_mut()
                .unwrap()
                .samples
                .push((w[0].parse().unwrap(), row));
        }
    }
    loops
}

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    if a.to_bits() == b.to_bits() {
        0.0
    } else {
        (a - b).abs() / scale
    }
}

#[test]
fn direct_loops_within_1e_12_of_the_frozen_copy() {
    let now: Vec<Loop> = cases().iter().map(|(n, l)| run(n, l)).collect();
    if std::env::var_os("FROZEN_LOOPS_WRITE").is_some() {
        std::fs::write(FILE, render(&now)).unwrap();
        return;
    }
    let frozen = parse(&std::fs::read_to_string(FILE).unwrap());
    assert_eq!(frozen.len(), now.len());
    for (n, f) in now.iter().zip(&frozen) {
        assert_eq!(n.name, f.name);
        assert_eq!((n.complete, n.rows), (f.complete, f.rows), "{}", n.name);
        let width = f.samples[0].1.len();
        let mut worst = 0.0f64;
        for col in 0..width {
            let scale = f
                .samples
                .iter()
                .map(|(_, r)| r[col].abs())
                .fold(f64::MIN_POSITIVE, f64::max);
            for ((kn, rn), (kf, rf)) in n.samples.iter().zip(&f.samples) {
                assert_eq!(kn, kf);
                worst = worst.max(rel(rn[col], rf[col], scale));
            }
        }
        let df1 = rel(n.f1, f.f1, f.f1.abs());
        let df2 = rel(n.f2, f.f2, f.f2.abs());
        eprintln!(
            "{}: {} ; rows {worst:.1e}, f1 {df1:.1e}, f2 {df2:.1e} relative",
            n.name,
            if n.digest == f.digest {
                "bit for bit"
            } else {
                "moved"
            }
        );
        assert!(worst <= 1e-12, "{}: rows moved by {worst:e}", n.name);
        assert!(
            df1 <= 1e-12 && df2 <= 1e-12,
            "{}: f1 {df1:e}, f2 {df2:e}",
            n.name
        );
    }
}
