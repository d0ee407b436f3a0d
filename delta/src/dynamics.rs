//! Rigid-body dynamics of the Delta robot (docs/model.md 2.3; paper Eq. 1-7), Codourey's
//! lumped-mass virtual-work model with joint friction:
//!
//! ```text
//! tau = A(q) qdd + Tcc(q, qd) qd + Tg(q) + Fv qd + Fc sgn(qd)              (Eq. 3, 7)
//! A   = I_L Id3 + m_n J^T J                                                  (Eq. 4)
//! Tcc = m_n J^T Jdot                                                         (Eq. 5)
//! Tg  = -J^T G_n - G_L,  G_n = (0, 0, -m_n g),  G_L,i = (m_arm l_arm_com + m_elbow la) g cos q_i   (Eq. 6)
//! ```
//! with `sgn` smoothed to `tanh(qd / eps_sgn)` (pure sign for `eps_sgn <= 0`).
//! The passive-arm term of Eq. 7 vanishes: the rods are two point masses each, their rotational
//! inertia neglected.

use core::fmt;

use nalgebra::{Matrix3, Vector3};

use crate::kinematics::{Configuration, Kinematics, KinematicsError};
use crate::params::RobotParams;

/// Solves `a x = b` for a symmetric 3x3 `a` by its adjugate; `None` unless `a` is positive
/// definite by Sylvester's criterion (leading minors > 0).
#[inline]
fn solve_spd(a: &Matrix3<f64>, b: &Vector3<f64>) -> Option<Vector3<f64>> {
    let (a00, a01, a02) = (a[(0, 0)], a[(0, 1)], a[(0, 2)]);
    let (a11, a12, a22) = (a[(1, 1)], a[(1, 2)], a[(2, 2)]);
    let c00 = a11 * a22 - a12 * a12;
    let c01 = a02 * a12 - a01 * a22;
    let c02 = a01 * a12 - a02 * a11;
    let c11 = a00 * a22 - a02 * a02;
    let c12 = a01 * a02 - a00 * a12;
    let c22 = a00 * a11 - a01 * a01;
    let det = a00 * c00 + a01 * c01 + a02 * c02;
    if !(a00 > 0.0 && c22 > 0.0 && det > 0.0 && det.is_finite()) {
        return None;
    }
    let inv = 1.0 / det;
    Some(Vector3::new(
        (c00 * b.x + c01 * b.y + c02 * b.z) * inv,
        (c01 * b.x + c11 * b.y + c12 * b.z) * inv,
        (c02 * b.x + c12 * b.y + c22 * b.z) * inv,
    ))
}

/// Why a dynamics evaluation failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DynamicsError {
    /// The joint angles are not a regular configuration.
    Kinematics(KinematicsError),
    /// The inertia matrix `A` is not positive definite (only with degenerate parameters).
    SingularInertia {
        /// Joint angles (rad).
        q: [f64; 3],
    },
    /// A non-finite input or result; `what` names it (`"qd"`, `"qdd"`, `"tau"`).
    NonFinite {
        /// The offending quantity.
        what: &'static str,
    },
}

impl fmt::Display for DynamicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DynamicsError::Kinematics(e) => e.fmt(f),
            DynamicsError::SingularInertia { q } => write!(
                f,
                "inertia matrix A(q) is not positive definite at q = {q:?} rad"
            ),
            DynamicsError::NonFinite { what } => write!(f, "{what} is not finite"),
        }
    }
}

impl std::error::Error for DynamicsError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            DynamicsError::Kinematics(e) => Some(e),
            _ => None,
        }
    }
}

impl From<KinematicsError> for DynamicsError {
    fn from(e: KinematicsError) -> Self {
        DynamicsError::Kinematics(e)
    }
}

/// The terms of Eq. 7 at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicTerms {
    /// The kinematic configuration at `q`.
    pub configuration: Configuration,
    /// Inertia matrix `A(q)` (kg m^2), Eq. 4.
    pub a: Matrix3<f64>,
    /// Coriolis/centripetal torque `Tcc qd` (N m), Eq. 5.
    pub tcc_qd: Vector3<f64>,
    /// Gravity torque `Tg` (N m), Eq. 6.
    pub tg: Vector3<f64>,
    /// Friction torque `Fv qd + Fc sgn(qd)` (N m), Eq. 7.
    pub friction: Vector3<f64>,
}

impl DynamicTerms {
    /// Everything but the inertial term: `Tcc qd + Tg + friction`.
    #[inline]
    pub fn bias(&self) -> Vector3<f64> {
        self.tcc_qd + self.tg + self.friction
    }
}

/// The lumped model of a [`RobotParams`]; cheap to build (a few flops), holds no state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dynamics {
    /// The geometry.
    pub kinematics: Kinematics,
    /// `I_L = I_motor + I_arm + m_elbow la^2` (kg m^2).
    pub i_l: f64,
    /// Platform-side lumped mass `m_n` (kg).
    pub m_n: f64,
    /// `m_arm l_arm_com + m_elbow la` (kg m).
    pub arm_moment: f64,
    /// `Fv` (N m s/rad).
    pub fv: f64,
    /// `Fc` (N m).
    pub fc: f64,
    /// `eps_sgn` (rad/s).
    pub eps_sgn: f64,
    /// `g` (m/s^2).
    pub g: f64,
}

impl Default for Dynamics {
    fn default() -> Self {
        Self::new(&RobotParams::default())
    }
}

impl Dynamics {
    /// The lumped model of `params` (not validated; see [`RobotParams::validate`]).
    pub fn new(params: &RobotParams) -> Self {
        Self {
            kinematics: Kinematics::new(&params.geometry),
            i_l: params.i_l(),
            m_n: params.m_n(),
            arm_moment: params.arm_moment(),
            fv: params.fv,
            fc: params.fc,
            eps_sgn: params.eps_sgn,
            g: params.g,
        }
    }

    /// Inertia matrix `A = I_L Id3 + m_n J^T J` (Eq. 4).
    #[inline]
    pub fn mass_matrix(&self, c: &Configuration) -> Matrix3<f64> {
        let j = &c.jacobian;
        Matrix3::from_diagonal_element(self.i_l) + j.tr_mul(j) * self.m_n
    }

    /// Coriolis/centripetal torque `Tcc qd = m_n J^T (Jdot qd)` (Eq. 5).
    #[inline]
    pub fn coriolis_centripetal(&self, c: &Configuration, qd: &Vector3<f64>) -> Vector3<f64> {
        c.jacobian.tr_mul(&c.jacobian_dot_times(qd)) * self.m_n
    }

    /// Gravity torque `Tg = -J^T G_n - G_L` (Eq. 6), `G_n = (0, 0, -m_n g)`,
    /// `G_L,i = (m_arm l_arm_com + m_elbow la) g cos q_i`.
    #[inline]
    pub fn gravity(&self, c: &Configuration) -> Vector3<f64> {
        let j = &c.jacobian;
        let mg = self.m_n * self.g;
        let k = self.arm_moment * self.g;
        Vector3::from_fn(|i, _| mg * j[(2, i)] - k * c.cos_q[i])
    }

    /// Joint friction `Fv qd + Fc sgn(qd)` (Eq. 7), `sgn(v) = tanh(v / eps_sgn)` or, for
    /// `eps_sgn <= 0`, the pure sign (0 at 0).
    #[inline]
    pub fn friction(&self, qd: &Vector3<f64>) -> Vector3<f64> {
        qd.map(|v| {
            let sgn = if self.eps_sgn > 0.0 {
                (v / self.eps_sgn).tanh()
            } else if v > 0.0 {
                1.0
            } else if v < 0.0 {
                -1.0
            } else {
                0.0
            };
            self.fv * v + self.fc * sgn
        })
    }

    /// All terms of Eq. 7 at `(q, qd)`.
    pub fn terms(
        &self,
        q: &Vector3<f64>,
        qd: &Vector3<f64>,
    ) -> Result<DynamicTerms, DynamicsError> {
        let configuration = self.kinematics.configuration(q)?;
        self.terms_at(configuration, qd)
    }

    /// All terms of Eq. 7 at an already computed configuration.
    #[inline]
    pub fn terms_at(
        &self,
        configuration: Configuration,
        qd: &Vector3<f64>,
    ) -> Result<DynamicTerms, DynamicsError> {
        if !qd.iter().all(|v| v.is_finite()) {
            return Err(DynamicsError::NonFinite { what: "qd" });
        }
        Ok(DynamicTerms {
            a: self.mass_matrix(&configuration),
            tcc_qd: self.coriolis_centripetal(&configuration, qd),
            tg: self.gravity(&configuration),
            friction: self.friction(qd),
            configuration,
        })
    }

    /// Inverse dynamics (Eq. 7): `tau = A qdd + Tcc qd + Tg + Fv qd + Fc sgn(qd)` (N m).
    pub fn inverse_dynamics(
        &self,
        q: &Vector3<f64>,
        qd: &Vector3<f64>,
        qdd: &Vector3<f64>,
    ) -> Result<Vector3<f64>, DynamicsError> {
        if !qdd.iter().all(|v| v.is_finite()) {
            return Err(DynamicsError::NonFinite { what: "qdd" });
        }
        let t = self.terms(q, qd)?;
        Ok(t.a * qdd + t.bias())
    }

    /// Forward dynamics: `qdd = A^-1 (tau - Tcc qd - Tg - friction)` (rad/s^2), solving the
    /// symmetric positive definite 3x3 system (Sylvester-checked, by its adjugate; `A` is well
    /// conditioned, `cond(A) <= 1 + m_n |J|^2 / I_L`), never forming a general inverse.
    pub fn forward_dynamics(
        &self,
        q: &Vector3<f64>,
        qd: &Vector3<f64>,
        tau: &Vector3<f64>,
    ) -> Result<Vector3<f64>, DynamicsError> {
        let c = self.kinematics.configuration(q)?;
        self.forward_dynamics_at(c, qd, tau)
    }

    /// [`Dynamics::forward_dynamics`] at an already computed configuration.
    #[inline]
    pub fn forward_dynamics_at(
        &self,
        c: Configuration,
        qd: &Vector3<f64>,
        tau: &Vector3<f64>,
    ) -> Result<Vector3<f64>, DynamicsError> {
        self.forward_dynamics_in(&c, qd, tau)
    }

    /// [`Dynamics::forward_dynamics_at`] by reference: the same operations in the same order
    /// (so the same bits), without copying the configuration into [`DynamicTerms`].
    #[inline]
    pub fn forward_dynamics_in(
        &self,
        c: &Configuration,
        qd: &Vector3<f64>,
        tau: &Vector3<f64>,
    ) -> Result<Vector3<f64>, DynamicsError> {
        if !tau.iter().all(|v| v.is_finite()) {
            return Err(DynamicsError::NonFinite { what: "tau" });
        }
        if !qd.iter().all(|v| v.is_finite()) {
            return Err(DynamicsError::NonFinite { what: "qd" });
        }
        let a = self.mass_matrix(c);
        // `DynamicTerms::bias`: Tcc qd + Tg + friction
        let bias = self.coriolis_centripetal(c, qd) + self.gravity(c) + self.friction(qd);
        let q = c.q;
        let qdd = solve_spd(&a, &(tau - bias))
            .ok_or(DynamicsError::SingularInertia { q: [q.x, q.y, q.z] })?;
        if !qdd.iter().all(|v| v.is_finite()) {
            return Err(DynamicsError::NonFinite { what: "qdd" });
        }
        Ok(qdd)
    }

    /// Kinetic energy `1/2 qd^T A qd = 1/2 I_L |qd|^2 + 1/2 m_n |J qd|^2` (J).
    pub fn kinetic_energy(
        &self,
        q: &Vector3<f64>,
        qd: &Vector3<f64>,
    ) -> Result<f64, DynamicsError> {
        let c = self.kinematics.configuration(q)?;
        Ok(0.5 * qd.dot(&(self.mass_matrix(&c) * qd)))
    }

    /// Potential energy `V = -sum_i (m_arm l_arm_com + m_elbow la) g sin q_i + m_n g z` (J),
    /// zero with the arms horizontal and the platform at z = 0; `Tg = dV/dq`.
    pub fn potential_energy(&self, q: &Vector3<f64>) -> Result<f64, DynamicsError> {
        let c = self.kinematics.configuration(q)?;
        Ok(self.potential_energy_at(&c))
    }

    /// [`Dynamics::potential_energy`] at an already computed configuration.
    pub fn potential_energy_at(&self, c: &Configuration) -> f64 {
        let arms: f64 = c.sin_q.sum();
        -self.arm_moment * self.g * arms + self.m_n * self.g * c.x.z
    }

    /// Total mechanical energy `T + V` (J).
    pub fn energy(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Result<f64, DynamicsError> {
        let c = self.kinematics.configuration(q)?;
        Ok(0.5 * qd.dot(&(self.mass_matrix(&c) * qd)) + self.potential_energy_at(&c))
    }
}
