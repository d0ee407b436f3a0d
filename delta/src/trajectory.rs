//! The paper's desired platform trajectory (docs/model.md 3.1, Eq. 16) and the joint reference
//! derived from it:
//!
//! ```text
//! x(t) = 0.1 cos(pi/2 t + pi) + 0.1    y(t) = 0.1 sin(pi/2 t + pi)    z(t) = -0.025 sin(2 pi t) - 0.6769
//! q_ref = IK(X),   qd_ref = J^-1 Xdot,   qdd_ref = J^-1 (Xdd - Jdot qd_ref)
//! ```
//! The formulas are evaluated for any `t` (they are periodic; no clamping to `[0, tf]`).

use core::f64::consts::{FRAC_PI_2, PI, TAU};

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::kinematics::{Configuration, Kinematics, KinematicsError};

/// Communication step of the experiment, `h = 1 ms` (docs/model.md 3.1).
pub const STEP: f64 = 1e-3;
/// Number of communication steps, `N = 4000` (docs/model.md 3.1).
pub const N_STEPS: usize = 4000;

/// Desired platform position, velocity and acceleration at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatformReference {
    /// `X` (m).
    pub x: Vector3<f64>,
    /// `Xdot` (m/s).
    pub xd: Vector3<f64>,
    /// `Xdd` (m/s^2).
    pub xdd: Vector3<f64>,
}

/// Desired joint angles, rates and accelerations at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointReference {
    /// `q_ref` (rad).
    pub q: Vector3<f64>,
    /// `qd_ref` (rad/s).
    pub qd: Vector3<f64>,
    /// `qdd_ref` (rad/s^2).
    pub qdd: Vector3<f64>,
}

/// The trajectory of Eq. 16, generalised to a circle of `radius` in the xy plane at angular rate
/// `omega` and phase `phase` around `centre`, plus a vertical sine of `z_amplitude` at `z_omega`:
///
/// `X(t) = centre + (radius cos(omega t + phase), radius sin(omega t + phase), -z_amplitude sin(z_omega t))`.
///
/// [`Default`] is the paper's: radius 0.1 m, omega pi/2 rad/s, phase pi, centre (0.1, 0, -0.6769) m,
/// z_amplitude 0.025 m, z_omega 2 pi rad/s, tf 4 s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PaperTrajectory {
    /// Circle radius (m).
    pub radius: f64,
    /// Circle angular rate (rad/s).
    pub omega: f64,
    /// Circle phase (rad).
    pub phase: f64,
    /// Centre of the motion (m).
    pub centre: [f64; 3],
    /// Amplitude of the vertical sine (m).
    pub z_amplitude: f64,
    /// Angular rate of the vertical sine (rad/s).
    pub z_omega: f64,
    /// Final time `tf` (s).
    pub tf: f64,
}

impl Default for PaperTrajectory {
    fn default() -> Self {
        Self {
            radius: 0.1,
            omega: FRAC_PI_2,
            phase: PI,
            centre: [0.1, 0.0, -0.6769],
            z_amplitude: 0.025,
            z_omega: TAU,
            tf: 4.0,
        }
    }
}

impl PaperTrajectory {
    /// Desired platform position `X(t)` (m), Eq. 16.
    pub fn position(&self, t: f64) -> Vector3<f64> {
        self.platform_reference(t).x
    }

    /// Desired platform velocity `Xdot(t)` (m/s), Eq. 16 differentiated.
    pub fn velocity(&self, t: f64) -> Vector3<f64> {
        self.platform_reference(t).xd
    }

    /// Desired platform acceleration `Xdd(t)` (m/s^2), Eq. 16 differentiated twice.
    pub fn acceleration(&self, t: f64) -> Vector3<f64> {
        self.platform_reference(t).xdd
    }

    /// Position, velocity and acceleration of the platform at `t` (analytic).
    pub fn platform_reference(&self, t: f64) -> PlatformReference {
        let (s, c) = (self.omega * t + self.phase).sin_cos();
        let (sz, cz) = (self.z_omega * t).sin_cos();
        let (r, w) = (self.radius, self.omega);
        let (a, wz) = (self.z_amplitude, self.z_omega);
        let [cx, cy, cz0] = self.centre;
        PlatformReference {
            x: Vector3::new(r * c + cx, r * s + cy, -a * sz + cz0),
            xd: Vector3::new(-r * w * s, r * w * c, -a * wz * cz),
            xdd: Vector3::new(-r * w * w * c, -r * w * w * s, a * wz * wz * sz),
        }
    }

    /// Joint reference at `t`: `q = IK(X)`, `qd = J^-1 Xdot`, `qdd = J^-1 (Xdd - Jdot qd)`.
    pub fn joint_reference(
        &self,
        kinematics: &Kinematics,
        t: f64,
    ) -> Result<JointReference, KinematicsError> {
        self.joint_reference_with_configuration(kinematics, t)
            .map(|(r, _)| r)
    }

    /// [`PaperTrajectory::joint_reference`] together with the configuration at `q_ref(t)`.
    pub fn joint_reference_with_configuration(
        &self,
        kinematics: &Kinematics,
        t: f64,
    ) -> Result<(JointReference, Configuration), KinematicsError> {
        let p = self.platform_reference(t);
        let c = kinematics.inverse_configuration(&p.x)?;
        let qd = c.joint_velocity(&p.xd);
        let qdd = c.joint_velocity(&(p.xdd - c.jacobian_dot_times(&qd)));
        Ok((JointReference { q: c.q, qd, qdd }, c))
    }

    /// What the closed loop reads of the reference at `t` (docs/model.md 3.1, 4.3): the
    /// desired platform centre `X`, `q_ref = IK(X)` and `qd_ref = J^-1 Xdot`, bit for bit those
    /// of [`PaperTrajectory::position`] and [`PaperTrajectory::joint_reference`], from one
    /// evaluation of the path and without `qdd_ref` (which only the inverse-dynamics check
    /// needs).
    pub fn loop_reference(
        &self,
        kinematics: &Kinematics,
        t: f64,
    ) -> Result<[Vector3<f64>; 3], KinematicsError> {
        let p = self.platform_reference(t);
        let c = kinematics.inverse_configuration(&p.x)?;
        Ok([p.x, c.q, c.joint_velocity(&p.xd)])
    }

    /// The sample times `t_k = k h`, `k = 0..=n` with `n = round(tf / h)` (docs/model.md 3.1:
    /// 4001 samples for the default `tf` and `h = 1 ms`).
    pub fn sample_times(&self, h: f64) -> impl Iterator<Item = f64> + use<> {
        let n = (self.tf / h).round() as usize;
        (0..=n).map(move |k| k as f64 * h)
    }
}
