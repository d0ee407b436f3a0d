//! Robot parameters (the table of docs/model.md section 2.3) and their validation.

use core::fmt;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::kinematics::{Kinematics, KinematicsError};

/// The nominal start of the paper's trajectory (Eq. 16 at t = 0), in metres.
///
/// [`RobotParams::validate`] requires the geometry to reach it.
pub const TRAJECTORY_START: [f64; 3] = [0.0, 0.0, -0.6769];

/// Physical parameters of the Delta robot (docs/model.md 2.3).
///
/// Field names are the names of docs/model.md 2.3 in snake case; [`RobotParams::NAMES`],
/// [`RobotParams::get`] and [`RobotParams::set`] use those names exactly (`R_base`, `I_arm`, `Fv`,
/// ...), which are also the plant FMU's parameter names. Serde uses those names as well.
///
/// All torques, inertias and friction are joint side (after the reducer).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotParams {
    /// `R_base` (m): base radius, centre to shoulder axis.
    #[serde(rename = "R_base")]
    pub r_base: f64,
    /// `r_platform` (m): platform radius, centre to rod joint.
    #[serde(rename = "r_platform")]
    pub r_platform: f64,
    /// `l_arm` (m): active arm length `la`.
    #[serde(rename = "l_arm")]
    pub l_arm: f64,
    /// `l_rod` (m): passive rod length `lb`.
    #[serde(rename = "l_rod")]
    pub l_rod: f64,
    /// `m_arm` (kg): one active arm.
    #[serde(rename = "m_arm")]
    pub m_arm: f64,
    /// `l_arm_com` (m): arm centre of mass from the joint axis.
    #[serde(rename = "l_arm_com")]
    pub l_arm_com: f64,
    /// `I_arm` (kg m^2): arm about the joint axis.
    #[serde(rename = "I_arm")]
    pub i_arm: f64,
    /// `I_motor` (kg m^2): rotor and reducer reflected to the joint.
    #[serde(rename = "I_motor")]
    pub i_motor: f64,
    /// `m_rod` (kg): one of the six rods.
    #[serde(rename = "m_rod")]
    pub m_rod: f64,
    /// `rod_lump_elbow` (-): share of each rod's mass lumped at the elbow.
    #[serde(rename = "rod_lump_elbow")]
    pub rod_lump_elbow: f64,
    /// `m_platform` (kg): travelling plate and gripper.
    #[serde(rename = "m_platform")]
    pub m_platform: f64,
    /// `m_payload` (kg): payload.
    #[serde(rename = "m_payload")]
    pub m_payload: f64,
    /// `Fv` (N m s/rad): viscous friction per joint (Eq. 7).
    #[serde(rename = "Fv")]
    pub fv: f64,
    /// `Fc` (N m): Coulomb friction per joint (Eq. 7).
    #[serde(rename = "Fc")]
    pub fc: f64,
    /// `eps_sgn` (rad/s): width of the smoothed sign, `sgn(qd) ~ tanh(qd / eps_sgn)`;
    /// `eps_sgn <= 0` selects the pure sign.
    #[serde(rename = "eps_sgn")]
    pub eps_sgn: f64,
    /// `g` (m/s^2): gravity, acting along -z.
    #[serde(rename = "g")]
    pub g: f64,
}

impl Default for RobotParams {
    /// The defaults of docs/model.md 2.3.
    fn default() -> Self {
        Self {
            r_base: 0.200,
            r_platform: 0.045,
            l_arm: 0.350,
            l_rod: 0.750,
            m_arm: 0.80,
            l_arm_com: 0.15,
            i_arm: 0.026,
            i_motor: 0.036,
            m_rod: 0.100,
            rod_lump_elbow: 0.5,
            m_platform: 0.50,
            m_payload: 1.00,
            fv: 0.25,
            fc: 0.45,
            eps_sgn: 0.01,
            g: 9.81,
        }
    }
}

/// Why a [`RobotParams`] is rejected. Every variant names the parameter(s) by their FMU variable
/// names.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamError {
    /// The parameter is NaN or infinite.
    NotFinite {
        /// FMU variable name of the parameter.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A length or mass that must be strictly positive is zero or negative.
    NotPositive {
        /// FMU variable name of the parameter.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// An inertia, friction coefficient, payload or gravity that must not be negative is negative.
    Negative {
        /// FMU variable name of the parameter.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The parameter lies outside its closed admissible interval.
    OutOfRange {
        /// FMU variable name of the parameter.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// Lower bound (inclusive).
        min: f64,
        /// Upper bound (inclusive).
        max: f64,
    },
    /// The geometry (`R_base`, `r_platform`, `l_arm`, `l_rod`) gives no robot: the trajectory start
    /// [`TRAJECTORY_START`] is not an admissible (reachable, non-singular) platform position.
    NoWorkspace {
        /// Distance from a shoulder axis to its platform rod joint at the trajectory start (m).
        distance: f64,
        /// `l_arm` (m).
        l_arm: f64,
        /// `l_rod` (m).
        l_rod: f64,
        /// What the kinematics reported.
        source: KinematicsError,
    },
    /// The joint end stops enclose no angle: `q_min >= q_max` (see [`crate::EndStops`]).
    EmptyStopRange {
        /// `q_min` (rad).
        q_min: f64,
        /// `q_max` (rad).
        q_max: f64,
    },
}

impl ParamError {
    /// FMU variable name(s) of the rejected parameter(s).
    pub fn name(&self) -> &'static str {
        match self {
            ParamError::NotFinite { name, .. }
            | ParamError::NotPositive { name, .. }
            | ParamError::Negative { name, .. }
            | ParamError::OutOfRange { name, .. } => name,
            ParamError::NoWorkspace { .. } => "R_base, r_platform, l_arm, l_rod",
            ParamError::EmptyStopRange { .. } => "q_min, q_max",
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamError::NotFinite { name, value } => {
                write!(f, "parameter {name} = {value:?} is not a finite number")
            }
            ParamError::NotPositive { name, value } => {
                write!(f, "parameter {name} = {value:?} must be > 0")
            }
            ParamError::Negative { name, value } => {
                write!(f, "parameter {name} = {value:?} must be >= 0")
            }
            ParamError::OutOfRange {
                name,
                value,
                min,
                max,
            } => write!(
                f,
                "parameter {name} = {value:?} must lie in [{min:?}, {max:?}]"
            ),
            ParamError::NoWorkspace {
                distance,
                l_arm,
                l_rod,
                source,
            } => {
                let [x, y, z] = TRAJECTORY_START;
                write!(
                    f,
                    "geometry (R_base, r_platform, l_arm, l_rod) makes no robot: the trajectory \
                     start ({x}, {y}, {z}) m is not an admissible platform position ({source})"
                )?;
                if *distance > l_arm + l_rod {
                    write!(
                        f,
                        "; the rods are too short: shoulder-to-rod-joint distance {distance:.6} m > \
                         l_arm + l_rod = {:.6} m",
                        l_arm + l_rod
                    )
                } else if *distance < (l_rod - l_arm).abs() {
                    write!(
                        f,
                        "; shoulder-to-rod-joint distance {distance:.6} m < |l_rod - l_arm| = {:.6} m",
                        (l_rod - l_arm).abs()
                    )
                } else {
                    Ok(())
                }
            }
            ParamError::EmptyStopRange { q_min, q_max } => write!(
                f,
                "parameters q_min = {q_min:?} rad and q_max = {q_max:?} rad: the joint end stops \
                 need q_min < q_max"
            ),
        }
    }
}

impl std::error::Error for ParamError {}

/// Error of [`RobotParams::set`] / [`RobotParams::get`]: no parameter of that name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownParam(pub String);

impl fmt::Display for UnknownParam {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown robot parameter {:?}", self.0)
    }
}

impl std::error::Error for UnknownParam {}

impl RobotParams {
    /// The parameter names of docs/model.md 2.3, in table order.
    pub const NAMES: [&'static str; 16] = [
        "R_base",
        "r_platform",
        "l_arm",
        "l_rod",
        "m_arm",
        "l_arm_com",
        "I_arm",
        "I_motor",
        "m_rod",
        "rod_lump_elbow",
        "m_platform",
        "m_payload",
        "Fv",
        "Fc",
        "eps_sgn",
        "g",
    ];

    /// Units of [`RobotParams::NAMES`], same order (FMI unit spelling).
    pub const UNITS: [&'static str; 16] = [
        "m",
        "m",
        "m",
        "m",
        "kg",
        "m",
        "kg.m2",
        "kg.m2",
        "kg",
        "1",
        "kg",
        "kg",
        "N.m.s/rad",
        "N.m",
        "rad/s",
        "m/s2",
    ];

    fn slot(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "R_base" => &mut self.r_base,
            "r_platform" => &mut self.r_platform,
            "l_arm" => &mut self.l_arm,
            "l_rod" => &mut self.l_rod,
            "m_arm" => &mut self.m_arm,
            "l_arm_com" => &mut self.l_arm_com,
            "I_arm" => &mut self.i_arm,
            "I_motor" => &mut self.i_motor,
            "m_rod" => &mut self.m_rod,
            "rod_lump_elbow" => &mut self.rod_lump_elbow,
            "m_platform" => &mut self.m_platform,
            "m_payload" => &mut self.m_payload,
            "Fv" => &mut self.fv,
            "Fc" => &mut self.fc,
            "eps_sgn" => &mut self.eps_sgn,
            "g" => &mut self.g,
            _ => return None,
        })
    }

    /// Value of the parameter with FMU variable name `name`.
    pub fn get(&self, name: &str) -> Option<f64> {
        let mut copy = *self;
        copy.slot(name).map(|v| *v)
    }

    /// Sets the parameter with FMU variable name `name` (no validation; call
    /// [`RobotParams::validate`]).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), UnknownParam> {
        match self.slot(name) {
            Some(v) => {
                *v = value;
                Ok(())
            }
            None => Err(UnknownParam(name.to_owned())),
        }
    }

    /// Mass lumped at one elbow: `m_elbow = 2 rod_lump_elbow m_rod` (kg; two rods per chain).
    pub fn m_elbow(&self) -> f64 {
        2.0 * self.rod_lump_elbow * self.m_rod
    }

    /// Platform-side lumped mass `m_n = m_platform + m_payload + 6 (1 - rod_lump_elbow) m_rod` (kg),
    /// the paper's `mn` (Eq. 2-6).
    pub fn m_n(&self) -> f64 {
        self.m_platform + self.m_payload + 6.0 * (1.0 - self.rod_lump_elbow) * self.m_rod
    }

    /// Joint-side inertia of one actuated chain `I_L = I_motor + I_arm + m_elbow l_arm^2`
    /// (kg m^2), the paper's `I_L` (Eq. 2-3).
    pub fn i_l(&self) -> f64 {
        self.i_motor + self.i_arm + self.m_elbow() * self.l_arm * self.l_arm
    }

    /// Gravity moment coefficient of one arm, `m_arm l_arm_com + m_elbow l_arm` (kg m), so that
    /// `G_L,i = coefficient * g * cos q_i` (Eq. 6).
    pub fn arm_moment(&self) -> f64 {
        self.m_arm * self.l_arm_com + self.m_elbow() * self.l_arm
    }

    /// Checks that the parameters describe a robot.
    ///
    /// Rules (the first violation is reported, in table order):
    /// * every parameter finite;
    /// * lengths `R_base`, `r_platform`, `l_arm`, `l_rod`, `l_arm_com` and masses `m_arm`, `m_rod`,
    ///   `m_platform` strictly positive;
    /// * `m_payload`, `I_arm`, `I_motor`, `Fv`, `Fc`, `g` non-negative (no payload, a massless
    ///   rotor, no friction and zero gravity are ordinary test cases);
    /// * `rod_lump_elbow` in [0, 1]; `eps_sgn` any finite value (`<= 0` is the pure sign);
    /// * workspace: the geometry must admit the paper's trajectory start [`TRAJECTORY_START`]
    ///   as a regular configuration, i.e. its inverse kinematics (elbow out) exists and is
    ///   neither serially nor parallel singular by the docs/model.md 2.2 thresholds. Since regular
    ///   configurations form an open set, a reachable neighbourhood of the start then exists.
    ///   For each chain this needs `|l_rod - l_arm| < d < l_arm + l_rod` with `d` the distance
    ///   from the shoulder to the rod joint at the start (0.6944 m with the defaults); rods too
    ///   short to reach are the typical failure.
    pub fn validate(&self) -> Result<(), ParamError> {
        let mut copy = *self;
        for name in Self::NAMES {
            let value = *copy.slot(name).expect("name from NAMES");
            if !value.is_finite() {
                return Err(ParamError::NotFinite { name, value });
            }
            let positive = matches!(
                name,
                "R_base"
                    | "r_platform"
                    | "l_arm"
                    | "l_rod"
                    | "l_arm_com"
                    | "m_arm"
                    | "m_rod"
                    | "m_platform"
            );
            let non_negative =
                matches!(name, "m_payload" | "I_arm" | "I_motor" | "Fv" | "Fc" | "g");
            if positive && value <= 0.0 {
                return Err(ParamError::NotPositive { name, value });
            }
            if non_negative && value < 0.0 {
                return Err(ParamError::Negative { name, value });
            }
            if name == "rod_lump_elbow" && !(0.0..=1.0).contains(&value) {
                return Err(ParamError::OutOfRange {
                    name,
                    value,
                    min: 0.0,
                    max: 1.0,
                });
            }
        }
        let kin = Kinematics::new(self);
        let start = Vector3::from(TRAJECTORY_START);
        if let Err(source) = kin.inverse_configuration(&start) {
            // Chain 1 lies in the y = 0 plane; by symmetry of the start point on the z axis all
            // three chains see the same distance.
            let a = start.x + self.r_platform - self.r_base;
            let distance = (a * a + start.z * start.z).sqrt();
            return Err(ParamError::NoWorkspace {
                distance,
                l_arm: self.l_arm,
                l_rod: self.l_rod,
                source,
            });
        }
        Ok(())
    }
}
