//! The reference of docs/model.md 3.1 sampled at the communication points: q_ref by inverse kinematics,
//! qd_ref = J^-1 Xdot (analytic), from the `delta` crate's kinematics and trajectory (one
//! implementation for the co-simulation, the direct loop and `master reference`).

use delta::{Kinematics, PaperTrajectory, RobotParams};

use crate::error::{Error, Result};

/// `[q_ref_1..3, qd_ref_1..3]` at `t_k = t0 + k h`, k = 0..=n, for the geometry of `params`.
pub fn samples(params: &RobotParams, t0: f64, h: f64, n: usize) -> Result<Vec<[f64; 6]>> {
    let kin = Kinematics::new(&params.geometry);
    let traj = PaperTrajectory::default();
    (0..=n)
        .map(|k| {
            let t = t0 + k as f64 * h;
            traj.joint_reference(&kin, t)
                .map(|r| [r.q.x, r.q.y, r.q.z, r.qd.x, r.qd.y, r.qd.z])
                .map_err(|e| Error::config("reference trajectory", format!("at t = {t}: {e}")))
        })
        .collect()
}
