//! Closed-form kinematics of the Delta robot (docs/model.md 2.1, 2.2): inverse kinematics (elbow
//! out), forward kinematics (three-sphere intersection, lower root), the Jacobian `J` with
//! `Xdot = J qdot` and its time derivative `Jdot` with `Xdd = J qdd + Jdot qd`.
//!
//! Frames: base centre at the origin, z up. Chain `i` (0-based here, `q_{i+1}` in the FMU variable
//! names) is rotated by `phi_i = 0, 120, 240` degrees about z. In the chain frame the shoulder
//! axis passes through `(R, 0, 0)` (parallel to the chain's y axis), the elbow is at
//! `(R + la cos q, 0, -la sin q)` (q = 0 horizontal outwards, positive downwards) and the rods of
//! length `lb` join the elbow to the platform rod joint at `X + (r, 0, 0)`. The parallelograms
//! keep the platform parallel to the base, so only its centre `X` is a coordinate.
//!
//! Loop-closure constraint per chain, with the rod vector `s_i = X + Rz(phi_i)(r, 0, 0) - E_i(q_i)`:
//! `|s_i|^2 = lb^2`. Differentiating, `s_i . Xdot = (s_i . t_i) qd_i` with
//! `t_i = dE_i/dq_i`, i.e. `M Xdot = D qd` with `M` the matrix of rows `s_i^T` and
//! `D = diag(s_i . t_i)`, hence `J = M^-1 D` (paper's `J`, Eq. 2-6).
//! Differentiating once more: `Jdot = M^-1 (Ddot - Mdot J)`.

use core::fmt;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Parallel (type II) singularity threshold on `|det(unit rod vectors)|` (docs/model.md 2.2).
pub const PARALLEL_SINGULARITY_THRESHOLD: f64 = 1e-6;
/// Serial (type I) singularity threshold on `|s_i . t_i| / (la lb)` (docs/model.md 2.2).
pub const SERIAL_SINGULARITY_THRESHOLD: f64 = 1e-6;

/// Chain angles `phi_i` about the base z axis (rad): 0, 120, 240 degrees.
pub const PHI: [f64; 3] = [
    0.0,
    2.0 * core::f64::consts::FRAC_PI_3,
    4.0 * core::f64::consts::FRAC_PI_3,
];
const HALF_SQRT3: f64 = 0.866_025_403_784_438_6;
const COS_PHI: [f64; 3] = [1.0, -0.5, -0.5];
const SIN_PHI: [f64; 3] = [0.0, HALF_SQRT3, -HALF_SQRT3];

/// What a kinematic computation was asked about.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// A platform centre position `X` (m), for inverse kinematics.
    Platform([f64; 3]),
    /// Joint angles `q` (rad), for forward kinematics.
    Joints([f64; 3]),
}

/// Why a point or joint vector is [`KinematicsError::Unreachable`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unreachability {
    /// Inverse kinematics: the chain's elbow circle and rod sphere do not meet.
    OutOfReach,
    /// Inverse kinematics: every chain reaches the point, but only with the platform in the
    /// upper assembly mode (mirrored above the plane of the three rod-sphere centres), which
    /// the robot cannot reach from its working (lower) mode without crossing a parallel
    /// singularity; forward kinematics would return the lower root instead.
    UpperAssemblyMode,
    /// Forward kinematics: the three rod spheres have no common point.
    NoIntersection,
    /// The triangle of the rod-sphere centres `C_i = E_i - Rz(phi_i)(r, 0, 0)` (the elbows
    /// shifted by the platform radius) is vertical or faces down (normal `n_z <= 0`), so "the
    /// lower root" is not the working assembly mode; far outside any useful workspace.
    OverturnedElbows,
    /// Forward kinematics: chain `chain` is on the elbow-in branch (`s_i . t_i < 0`), i.e. it
    /// has crossed a serial singularity out of the working (elbow-out) branch.
    ElbowIn,
    /// Forward kinematics: a joint angle lies outside `[-pi, pi]` (an arm cannot turn over;
    /// inverse kinematics returns angles in `(-pi, pi]`).
    AngleOutOfRange,
    /// An input is NaN or infinite.
    NotFinite,
}

/// Why a kinematic computation has no regular answer. Joint and chain indices are 0-based;
/// `Display` prints the 1-based FMU variable names (`q_1` ..).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KinematicsError {
    /// No assembly for the point ([`Target::Platform`]) or joint angles ([`Target::Joints`]).
    Unreachable {
        /// The point or joint vector asked about.
        target: Target,
        /// The chain that fails, when one can be named.
        chain: Option<usize>,
        /// Why.
        reason: Unreachability,
    },
    /// Parallel (type II) singularity: `|det(s_1, s_2, s_3) / lb^3| < 1e-6` (rods coplanar);
    /// the platform is not held and `J` is unbounded.
    ParallelSingularity {
        /// `det` of the unit rod vectors.
        det: f64,
    },
    /// Serial (type I) singularity at joint `joint`: `|s_i . t_i| / (la lb) < 1e-6` (arm and rod
    /// aligned, workspace boundary); `J^-1` is unbounded.
    SerialSingularity {
        /// 0-based joint index.
        joint: usize,
        /// `|s_i . t_i| / (la lb)`.
        measure: f64,
    },
}

impl fmt::Display for KinematicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            KinematicsError::Unreachable {
                target,
                chain,
                reason,
            } => {
                match target {
                    Target::Platform(x) => write!(
                        f,
                        "platform position ({}, {}, {}) m is unreachable: ",
                        x[0], x[1], x[2]
                    )?,
                    Target::Joints(q) => write!(
                        f,
                        "joint angles ({}, {}, {}) rad admit no platform position: ",
                        q[0], q[1], q[2]
                    )?,
                }
                match (reason, chain) {
                    (Unreachability::OutOfReach, Some(i)) => write!(
                        f,
                        "chain {} (joint q_{}) cannot reach it, its elbow circle and rod sphere \
                         do not meet",
                        i + 1,
                        i + 1
                    ),
                    (Unreachability::OutOfReach, None) => write!(f, "out of reach"),
                    (Unreachability::UpperAssemblyMode, _) => write!(
                        f,
                        "only the upper assembly mode (platform mirrored above the rod-sphere \
                         centres) reaches it"
                    ),
                    (Unreachability::NoIntersection, _) => {
                        write!(f, "the three rod spheres do not intersect")
                    }
                    (Unreachability::OverturnedElbows, _) => write!(
                        f,
                        "the triangle of the elbows (shifted by the platform radius) is vertical \
                         or overturned"
                    ),
                    (Unreachability::ElbowIn, i) => write!(
                        f,
                        "chain {} is on the elbow-in branch (it crossed a serial singularity)",
                        i.map_or(0, |i| i + 1)
                    ),
                    (Unreachability::AngleOutOfRange, i) => write!(
                        f,
                        "joint q_{} is outside [-pi, pi] rad",
                        i.map_or(0, |i| i + 1)
                    ),
                    (Unreachability::NotFinite, _) => write!(f, "input is not finite"),
                }
            }
            KinematicsError::ParallelSingularity { det } => write!(
                f,
                "parallel (type II) singularity: |det of the unit rod vectors| = {:.3e} < {:e}, \
                 the rods are (nearly) coplanar and the platform is not held",
                det.abs(),
                PARALLEL_SINGULARITY_THRESHOLD
            ),
            KinematicsError::SerialSingularity { joint, measure } => write!(
                f,
                "serial (type I) singularity at joint q_{}: arm and rod aligned, \
                 |s . t| / (l_arm l_rod) = {:.3e} < {:e} (workspace boundary)",
                joint + 1,
                measure,
                SERIAL_SINGULARITY_THRESHOLD
            ),
        }
    }
}

impl std::error::Error for KinematicsError {}

/// Rotation `Rz(phi_i) v` from chain frame `i` to the base frame.
#[inline]
fn from_chain(i: usize, v: &Vector3<f64>) -> Vector3<f64> {
    let (c, s) = (COS_PHI[i], SIN_PHI[i]);
    Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
}

/// Rotation `Rz(-phi_i) v` from the base frame to chain frame `i`.
#[inline]
fn to_chain(i: usize, v: &Vector3<f64>) -> Vector3<f64> {
    let (c, s) = (COS_PHI[i], SIN_PHI[i]);
    Vector3::new(c * v.x + s * v.y, -s * v.x + c * v.y, v.z)
}

#[inline]
fn sin_cos3(q: &Vector3<f64>) -> [(f64, f64); 3] {
    [q.x.sin_cos(), q.y.sin_cos(), q.z.sin_cos()]
}

/// Wraps an angle into (-pi, pi].
#[inline]
fn wrap(a: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    if a > PI {
        a - TAU
    } else if a <= -PI {
        a + TAU
    } else {
        a
    }
}

/// The geometry of the robot (docs/model.md 2.3): `R_base`, `r_platform`, `l_arm` (`la`),
/// `l_rod` (`lb`). Serde uses those names.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    /// `R_base` (m): base radius, centre to shoulder axis.
    #[serde(rename = "R_base")]
    pub r_base: f64,
    /// `r_platform` (m): platform radius, centre to rod joint.
    pub r_platform: f64,
    /// `l_arm` (m): active arm length `la`.
    pub l_arm: f64,
    /// `l_rod` (m): passive rod length `lb`.
    pub l_rod: f64,
}

impl Default for Geometry {
    /// The defaults of docs/model.md 2.3.
    fn default() -> Self {
        Self {
            r_base: 0.200,
            r_platform: 0.045,
            l_arm: 0.350,
            l_rod: 0.750,
        }
    }
}

/// The kinematics of one [`Geometry`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// The geometry.
    pub geometry: Geometry,
}

impl Default for Kinematics {
    fn default() -> Self {
        Self::new(&Geometry::default())
    }
}

/// A regular configuration: joint angles, platform position and everything the Jacobian needs.
///
/// Obtained from [`Kinematics::configuration`] (forward) or
/// [`Kinematics::inverse_configuration`] (inverse); it is checked against both singularities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Configuration {
    /// Joint angles `q` (rad).
    pub q: Vector3<f64>,
    /// Platform centre `X` (m).
    pub x: Vector3<f64>,
    /// Rod vectors `s_i` = platform rod joint minus elbow (m), base frame.
    pub rods: [Vector3<f64>; 3],
    /// Elbow tangents `t_i = dE_i/dq_i` (m/rad), base frame.
    pub tangents: [Vector3<f64>; 3],
    /// Arm vectors `E_i - S_i` (elbow minus shoulder, m), base frame; `dt_i/dq_i = -arm_i`.
    pub arms: [Vector3<f64>; 3],
    /// `sin q_i`.
    pub sin_q: Vector3<f64>,
    /// `cos q_i`.
    pub cos_q: Vector3<f64>,
    /// `D = diag(s_i . t_i)` (m^2/rad).
    pub d: Vector3<f64>,
    /// `M^-1`, `M` having rows `s_i^T`.
    pub m_inv: Matrix3<f64>,
    /// Jacobian `J = M^-1 D`, `Xdot = J qd`.
    pub jacobian: Matrix3<f64>,
    /// `det` of the unit rod vectors, `det(M) / lb^3`.
    pub det_unit_rods: f64,
}

impl Kinematics {
    /// The kinematics of `geometry`.
    pub fn new(geometry: &Geometry) -> Self {
        Self {
            geometry: *geometry,
        }
    }

    /// Shoulder point `S_i = Rz(phi_i) (R, 0, 0)` (m).
    pub fn shoulder(&self, i: usize) -> Vector3<f64> {
        from_chain(i, &Vector3::new(self.geometry.r_base, 0.0, 0.0))
    }

    /// Elbow point `E_i = Rz(phi_i) (R + la cos q_i, 0, -la sin q_i)` (m).
    pub fn elbow(&self, i: usize, q_i: f64) -> Vector3<f64> {
        let (s, c) = q_i.sin_cos();
        from_chain(
            i,
            &Vector3::new(
                self.geometry.r_base + self.geometry.l_arm * c,
                0.0,
                -self.geometry.l_arm * s,
            ),
        )
    }

    /// Inverse kinematics (elbow out): the joint angles that put the platform centre at `x`.
    ///
    /// Per chain, in the chain frame with the rod joint `P = (x', y', z) + (r, 0, 0)`: the rod
    /// reaches the arm plane y = 0 within the circle of radius `lb' = sqrt(lb^2 - y'^2)` around
    /// `(a, z) = (x' + r - R, z)` relative to the shoulder; the elbow lies on the circle of
    /// radius `la`. With `d = |(a, z)|`, `cos g = (la^2 + d^2 - lb'^2) / (2 la d)` and
    /// `q = atan2(-z, a) - g`, `g in [0, pi]`; the minus sign is the elbow-out branch (the
    /// elbow on the outer, upper side of the shoulder-to-rod-joint line). Result in (-pi, pi].
    pub fn inverse(&self, x: &Vector3<f64>) -> Result<Vector3<f64>, KinematicsError> {
        self.inverse_configuration(x).map(|c| c.q)
    }

    /// Inverse kinematics returning the full, singularity-checked [`Configuration`].
    pub fn inverse_configuration(
        &self,
        x: &Vector3<f64>,
    ) -> Result<Configuration, KinematicsError> {
        let target = Target::Platform([x.x, x.y, x.z]);
        if !x.iter().all(|v| v.is_finite()) {
            return Err(KinematicsError::Unreachable {
                target,
                chain: None,
                reason: Unreachability::NotFinite,
            });
        }
        let (la, lb) = (self.geometry.l_arm, self.geometry.l_rod);
        let mut q = Vector3::zeros();
        for i in 0..3 {
            let p = to_chain(i, x);
            let a = p.x + self.geometry.r_platform - self.geometry.r_base;
            let lb2 = lb * lb - p.y * p.y;
            let d2 = a * a + p.z * p.z;
            let d = d2.sqrt();
            let unreachable = KinematicsError::Unreachable {
                target,
                chain: Some(i),
                reason: Unreachability::OutOfReach,
            };
            if !(lb2 > 0.0 && d > 0.0) {
                return Err(unreachable);
            }
            let cos_g = (la * la + d2 - lb2) / (2.0 * la * d);
            if !(cos_g.abs() <= 1.0) {
                return Err(unreachable);
            }
            q[i] = wrap((-p.z).atan2(a) - cos_g.acos());
        }
        let c = self.assemble(q, &sin_cos3(&q), *x)?;
        // Assembly mode: with the rod-sphere centres C_i = X - s_i and
        // n = (C_2 - C_1) x (C_3 - C_1), det(s_1, s_2, s_3) = (X - C_1) . n; X is the root
        // forward kinematics returns iff n_z > 0 and det < 0.
        let [s1, s2, s3] = &c.rods;
        let n = (s1 - s2).cross(&(s1 - s3));
        if !(n.z > 0.0) {
            return Err(KinematicsError::Unreachable {
                target,
                chain: None,
                reason: Unreachability::OverturnedElbows,
            });
        }
        if !(c.det_unit_rods < 0.0) {
            return Err(KinematicsError::Unreachable {
                target,
                chain: None,
                reason: Unreachability::UpperAssemblyMode,
            });
        }
        Ok(c)
    }

    /// Forward kinematics: the platform centre for joint angles `q` (lower root, smaller z).
    pub fn forward(&self, q: &Vector3<f64>) -> Result<Vector3<f64>, KinematicsError> {
        self.configuration(q).map(|c| c.x)
    }

    /// Forward kinematics without the singularity checks: the lower intersection of the three
    /// spheres of radius `lb` around `C_i = E_i - Rz(phi_i)(r, 0, 0)` (trilateration in the
    /// frame of the three centres). Errors only for non-finite or out-of-range (`|q_i| > pi`)
    /// angles, spheres that do not meet, collinear centres (a parallel singularity) or an
    /// overturned centre triangle ([`Unreachability::OverturnedElbows`]).
    pub fn forward_unchecked(&self, q: &Vector3<f64>) -> Result<Vector3<f64>, KinematicsError> {
        self.trilaterate(q, &sin_cos3(q))
    }

    fn trilaterate(
        &self,
        q: &Vector3<f64>,
        sc: &[(f64, f64); 3],
    ) -> Result<Vector3<f64>, KinematicsError> {
        let target = Target::Joints([q.x, q.y, q.z]);
        if !q.iter().all(|v| v.is_finite()) {
            return Err(KinematicsError::Unreachable {
                target,
                chain: None,
                reason: Unreachability::NotFinite,
            });
        }
        if let Some(i) = q.iter().position(|v| v.abs() > core::f64::consts::PI) {
            return Err(KinematicsError::Unreachable {
                target,
                chain: Some(i),
                reason: Unreachability::AngleOutOfRange,
            });
        }
        let rr = self.geometry.r_base - self.geometry.r_platform;
        let centre = |i: usize| {
            let (s, c) = sc[i];
            from_chain(
                i,
                &Vector3::new(rr + self.geometry.l_arm * c, 0.0, -self.geometry.l_arm * s),
            )
        };
        let (c1, c2, c3) = (centre(0), centre(1), centre(2));
        let scale = self.geometry.r_base + self.geometry.r_platform + self.geometry.l_arm;
        let e12 = c2 - c1;
        let d = e12.norm();
        if !(d > 1e-12 * scale) {
            return Err(KinematicsError::ParallelSingularity { det: 0.0 });
        }
        let ex = e12 * (1.0 / d);
        let v = c3 - c1;
        let i = ex.dot(&v);
        let ey_raw = v - ex * i;
        let j = ey_raw.norm();
        if !(j > 1e-12 * scale) {
            return Err(KinematicsError::ParallelSingularity { det: 0.0 });
        }
        let ey = ey_raw * (1.0 / j);
        let ez = ex.cross(&ey);
        let px = 0.5 * d;
        let py = (i * i + j * j - 2.0 * i * px) * (0.5 / j);
        let h2 = self.geometry.l_rod * self.geometry.l_rod - px * px - py * py;
        if !(h2 >= 0.0) {
            return Err(KinematicsError::Unreachable {
                target,
                chain: None,
                reason: Unreachability::NoIntersection,
            });
        }
        // Only a centre triangle that faces up (n_z > 0) is accepted, so that the lower root
        // is `base - h ez` throughout: the working assembly mode det(s_1, s_2, s_3) < 0,
        // continuous in q (no jump between the roots where they have equal z).
        if !(ez.z > 0.0) {
            return Err(KinematicsError::Unreachable {
                target,
                chain: None,
                reason: Unreachability::OverturnedElbows,
            });
        }
        let base = c1 + ex * px + ey * py;
        Ok(base - ez * h2.sqrt())
    }

    /// Forward kinematics returning the full, singularity-checked [`Configuration`].
    pub fn configuration(&self, q: &Vector3<f64>) -> Result<Configuration, KinematicsError> {
        let sc = sin_cos3(q);
        let x = self.trilaterate(q, &sc)?;
        self.assemble(*q, &sc, x)
    }

    /// [`Kinematics::configuration`] written into `out` (the same bits, without moving the
    /// configuration through a `Result`); on error `out` holds no configuration.
    #[inline]
    pub fn configuration_into(
        &self,
        q: &Vector3<f64>,
        out: &mut Configuration,
    ) -> Result<(), KinematicsError> {
        let sc = sin_cos3(q);
        let x = self.trilaterate(q, &sc)?;
        self.assemble_into(*q, &sc, x, out)
    }

    /// Builds and checks the configuration of a consistent pair `(q, x)`.
    fn assemble(
        &self,
        q: Vector3<f64>,
        sc: &[(f64, f64); 3],
        x: Vector3<f64>,
    ) -> Result<Configuration, KinematicsError> {
        let mut c = Configuration::zeroed();
        self.assemble_into(q, sc, x, &mut c)?;
        Ok(c)
    }

    /// [`Kinematics::assemble`] into `out`.
    #[inline]
    fn assemble_into(
        &self,
        q: Vector3<f64>,
        sc: &[(f64, f64); 3],
        x: Vector3<f64>,
        out: &mut Configuration,
    ) -> Result<(), KinematicsError> {
        let (la, lb) = (self.geometry.l_arm, self.geometry.l_rod);
        // written in place: on error `out` holds no configuration
        for (i, &(s, c)) in sc.iter().enumerate() {
            let arm = from_chain(i, &Vector3::new(la * c, 0.0, -la * s));
            let elbow = from_chain(i, &Vector3::new(self.geometry.r_base, 0.0, 0.0)) + arm;
            let joint = x + from_chain(i, &Vector3::new(self.geometry.r_platform, 0.0, 0.0));
            let rod = joint - elbow;
            let tangent = from_chain(i, &Vector3::new(-la * s, 0.0, -la * c));
            out.d[i] = rod.dot(&tangent);
            out.rods[i] = rod;
            out.tangents[i] = tangent;
            out.arms[i] = arm;
        }
        // M^-1 by the cross-product (adjugate) formula: columns b x c, c x a, a x b over det.
        let (a, b, c) = (&out.rods[0], &out.rods[1], &out.rods[2]);
        let bc = b.cross(c);
        let det = a.dot(&bc);
        let det_unit = det / (lb * lb * lb);
        if !(det_unit.abs() >= PARALLEL_SINGULARITY_THRESHOLD) {
            return Err(KinematicsError::ParallelSingularity { det: det_unit });
        }
        for (i, di) in out.d.iter().enumerate() {
            let measure = di.abs() / (la * lb);
            if !(measure >= SERIAL_SINGULARITY_THRESHOLD) {
                return Err(KinematicsError::SerialSingularity { joint: i, measure });
            }
            // s_i . t_i = la d sin(g) > 0 on the elbow-out branch (g in (0, pi), see `inverse`).
            if *di < 0.0 {
                return Err(KinematicsError::Unreachable {
                    target: Target::Joints([q.x, q.y, q.z]),
                    chain: Some(i),
                    reason: Unreachability::ElbowIn,
                });
            }
        }
        let m_inv = Matrix3::from_columns(&[bc, c.cross(a), a.cross(b)]) * (1.0 / det);
        let d = out.d;
        out.jacobian = Matrix3::from_columns(&[
            m_inv.column(0) * d[0],
            m_inv.column(1) * d[1],
            m_inv.column(2) * d[2],
        ]);
        out.m_inv = m_inv;
        out.q = q;
        out.x = x;
        out.sin_q = Vector3::new(sc[0].0, sc[1].0, sc[2].0);
        out.cos_q = Vector3::new(sc[0].1, sc[1].1, sc[2].1);
        out.det_unit_rods = det_unit;
        Ok(())
    }

    /// Jacobian `J(q)`, `Xdot = J qd`.
    pub fn jacobian(&self, q: &Vector3<f64>) -> Result<Matrix3<f64>, KinematicsError> {
        self.configuration(q).map(|c| c.jacobian)
    }

    /// `Jdot(q, qd)`, `Xdd = J qdd + Jdot qd`.
    pub fn jacobian_dot(
        &self,
        q: &Vector3<f64>,
        qd: &Vector3<f64>,
    ) -> Result<Matrix3<f64>, KinematicsError> {
        self.configuration(q).map(|c| c.jacobian_dot(qd))
    }
}

impl Configuration {
    /// All zeros (a placeholder to be written by [`Kinematics::configuration_into`]).
    #[must_use]
    pub fn zeroed() -> Self {
        Self {
            q: Vector3::zeros(),
            x: Vector3::zeros(),
            rods: [Vector3::zeros(); 3],
            tangents: [Vector3::zeros(); 3],
            arms: [Vector3::zeros(); 3],
            sin_q: Vector3::zeros(),
            cos_q: Vector3::zeros(),
            d: Vector3::zeros(),
            m_inv: Matrix3::zeros(),
            jacobian: Matrix3::zeros(),
            det_unit_rods: 0.0,
        }
    }

    /// Platform velocity `Xdot = J qd`.
    #[inline]
    pub fn platform_velocity(&self, qd: &Vector3<f64>) -> Vector3<f64> {
        self.jacobian * qd
    }

    /// Joint rates for a platform velocity, `qd = J^-1 Xdot = D^-1 M Xdot`
    /// (`qd_i = s_i . Xdot / (s_i . t_i)`, no matrix inversion).
    #[inline]
    pub fn joint_velocity(&self, xdot: &Vector3<f64>) -> Vector3<f64> {
        Vector3::from_fn(|i, _| self.rods[i].dot(xdot) / self.d[i])
    }

    /// `J^-1 = D^-1 M`.
    pub fn jacobian_inverse(&self) -> Matrix3<f64> {
        Matrix3::from_rows(&[
            (self.rods[0] / self.d[0]).transpose(),
            (self.rods[1] / self.d[1]).transpose(),
            (self.rods[2] / self.d[2]).transpose(),
        ])
    }

    /// The rates `sdot_i = Xdot - t_i qd_i` and `Ddot_i = sdot_i . t_i + s_i . tdot_i`
    /// (`tdot_i = -arm_i qd_i`).
    #[inline]
    fn rates(&self, qd: &Vector3<f64>, xdot: &Vector3<f64>) -> ([Vector3<f64>; 3], Vector3<f64>) {
        let mut sdot = [Vector3::zeros(); 3];
        let mut ddot = Vector3::zeros();
        for i in 0..3 {
            sdot[i] = xdot - self.tangents[i] * qd[i];
            ddot[i] = sdot[i].dot(&self.tangents[i]) - self.rods[i].dot(&self.arms[i]) * qd[i];
        }
        (sdot, ddot)
    }

    /// `Jdot qd = M^-1 (Ddot qd - Mdot Xdot)` without forming `Jdot`.
    #[inline]
    pub fn jacobian_dot_times(&self, qd: &Vector3<f64>) -> Vector3<f64> {
        let xdot = self.jacobian * qd;
        let (sdot, ddot) = self.rates(qd, &xdot);
        let w = Vector3::from_fn(|i, _| ddot[i] * qd[i] - sdot[i].dot(&xdot));
        self.m_inv * w
    }

    /// `Jdot = M^-1 (Ddot - Mdot J)`, `Mdot` the matrix of rows `sdot_i^T`.
    pub fn jacobian_dot(&self, qd: &Vector3<f64>) -> Matrix3<f64> {
        let xdot = self.jacobian * qd;
        let (sdot, ddot) = self.rates(qd, &xdot);
        let mdot = Matrix3::from_rows(&[
            sdot[0].transpose(),
            sdot[1].transpose(),
            sdot[2].transpose(),
        ]);
        self.m_inv * (Matrix3::from_diagonal(&ddot) - mdot * self.jacobian)
    }

    /// Smallest `|s_i . t_i| / (la lb)` over the joints (serial singularity margin).
    pub fn serial_margin(&self, l_arm: f64, l_rod: f64) -> f64 {
        self.d.iter().fold(f64::INFINITY, |m, v| m.min(v.abs())) / (l_arm * l_rod)
    }
}
