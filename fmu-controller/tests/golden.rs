//! The reference response of the control law, computed by the `it2-fuzzy` library directly and
//! committed as tests/data/controller_reference.csv, which the Python suite replays through the
//! packed FMU with fmpy (tau must match to 1e-12, the integrator included).
//!
//! The file is compared bit for bit here (shortest round-trip number text); run with
//! `UPDATE_GOLDEN=1` to rewrite it after a deliberate change of the law.

use std::fmt::Write as _;
use std::path::Path;

use it2_fuzzy::controller::{ControllerInputs, ControllerParams, SampledController};

/// The parameters of the reference run: the defaults of docs/model.md 4.1 with a stronger
/// integral and a torque limit that is reached, so that the integrator and the clamp both show.
pub fn reference_params() -> ControllerParams {
    ControllerParams {
        ki: 3.0,
        tau_max: 2.0,
        ..ControllerParams::default()
    }
}

fn inputs_at(k: usize) -> ControllerInputs {
    let t = k as f64 * 1e-3;
    ControllerInputs {
        q_ref: [
            0.3 + 0.1 * (2.0 * t).sin(),
            0.32 - 0.05 * t,
            0.28 + 0.02 * (3.0 * t).cos(),
        ],
        qd_ref: [0.2 * (2.0 * t).cos(), -0.05, -0.06 * (3.0 * t).sin()],
        q: [
            0.31 + 0.08 * (2.1 * t).sin(),
            0.3 + 0.03 * (7.0 * t).sin(),
            0.29 - 0.02 * t,
        ],
        qd: [0.05 * t, -0.1 * t, 0.2 * (5.0 * t).sin()],
    }
}

fn render() -> String {
    let mut c = SampledController::new(reference_params()).unwrap();
    let mut out = String::from(
        "time,q_ref_1,q_ref_2,q_ref_3,qd_ref_1,qd_ref_2,qd_ref_3,q_1,q_2,q_3,qd_1,qd_2,qd_3,tau_1,tau_2,tau_3,U_1,U_2,U_3\n",
    );
    let h = 1e-3;
    for k in 0..2000 {
        let i = inputs_at(k);
        let o = c.sample(&i, h).unwrap();
        let _ = write!(out, "{:?}", k as f64 * h);
        for x in i
            .q_ref
            .iter()
            .chain(&i.qd_ref)
            .chain(&i.q)
            .chain(&i.qd)
            .chain(&o.tau)
            .chain(&o.u)
        {
            let _ = write!(out, ",{x:?}");
        }
        out.push('\n');
    }
    out
}

#[test]
fn committed_reference_response_is_the_library_output() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/controller_reference.csv");
    let text = render();
    if std::env::var_os("UPDATE_GOLDEN").is_some_and(|v| v == "1") {
        std::fs::write(&path, &text).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap();
    assert!(
        committed == text,
        "{} is stale: run with UPDATE_GOLDEN=1",
        path.display()
    );
    // The run exercises both the clamp and the integrator.
    let p = reference_params();
    assert!(
        text.lines()
            .skip(1)
            .any(|l| l.split(',').nth(14) == Some(&format!("{:?}", p.tau_max)))
    );
}
