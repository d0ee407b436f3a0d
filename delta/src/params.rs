//! Robot parameters (the table of docs/model.md section 2.3) and their validation.

use core::fmt;

use serde::{Deserialize, Serialize};

use crate::kinematics::Geometry;

/// Physical parameters of the Delta robot (docs/model.md 2.3).
///
/// Field names are the names of docs/model.md 2.3 in snake case; [`RobotParams::NAMES`],
/// [`RobotParams::get`] and [`RobotParams::set`] use those names exactly (`R_base`, `I_arm`, `Fv`,
/// ...), which are also the plant FMU's parameter names. The geometry (`R_base`, `r_platform`,
/// `l_arm`, `l_rod`) is the kinematics' [`Geometry`]. Serde writes all sixteen parameters flat,
/// under those names and in table order (the geometry is not nested).
///
/// All torques, inertias and friction are joint side (after the reducer).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "FlatRobotParams", into = "FlatRobotParams")]
pub struct RobotParams {
    /// `R_base`, `r_platform`, `l_arm`, `l_rod`.
    pub geometry: Geometry,
    /// `m_arm` (kg): one active arm.
    pub m_arm: f64,
    /// `l_arm_com` (m): arm centre of mass from the joint axis.
    pub l_arm_com: f64,
    /// `I_arm` (kg m^2): arm about the joint axis.
    pub i_arm: f64,
    /// `I_motor` (kg m^2): rotor and reducer reflected to the joint.
    pub i_motor: f64,
    /// `m_rod` (kg): one of the six rods.
    pub m_rod: f64,
    /// `rod_lump_elbow` (-): share of each rod's mass lumped at the elbow.
    pub rod_lump_elbow: f64,
    /// `m_platform` (kg): travelling plate and gripper.
    pub m_platform: f64,
    /// `m_payload` (kg): payload.
    pub m_payload: f64,
    /// `Fv` (N m s/rad): viscous friction per joint (Eq. 7).
    pub fv: f64,
    /// `Fc` (N m): Coulomb friction per joint (Eq. 7).
    pub fc: f64,
    /// `eps_sgn` (rad/s): width of the smoothed sign, `sgn(qd) ~ tanh(qd / eps_sgn)`;
    /// `eps_sgn <= 0` selects the pure sign.
    pub eps_sgn: f64,
    /// `g` (m/s^2): gravity, acting along -z.
    pub g: f64,
}

/// The serde form of [`RobotParams`]: the sixteen parameters flat, in table order, under their
/// names (as before the geometry had a type of its own, so stored FMU states and files read).
#[derive(Serialize, Deserialize)]
struct FlatRobotParams {
    #[serde(rename = "R_base")]
    r_base: f64,
    r_platform: f64,
    l_arm: f64,
    l_rod: f64,
    m_arm: f64,
    l_arm_com: f64,
    #[serde(rename = "I_arm")]
    i_arm: f64,
    #[serde(rename = "I_motor")]
    i_motor: f64,
    m_rod: f64,
    rod_lump_elbow: f64,
    m_platform: f64,
    m_payload: f64,
    #[serde(rename = "Fv")]
    fv: f64,
    #[serde(rename = "Fc")]
    fc: f64,
    eps_sgn: f64,
    g: f64,
}

impl From<FlatRobotParams> for RobotParams {
    fn from(p: FlatRobotParams) -> Self {
        Self {
            geometry: Geometry {
                r_base: p.r_base,
                r_platform: p.r_platform,
                l_arm: p.l_arm,
                l_rod: p.l_rod,
            },
            m_arm: p.m_arm,
            l_arm_com: p.l_arm_com,
            i_arm: p.i_arm,
            i_motor: p.i_motor,
            m_rod: p.m_rod,
            rod_lump_elbow: p.rod_lump_elbow,
            m_platform: p.m_platform,
            m_payload: p.m_payload,
            fv: p.fv,
            fc: p.fc,
            eps_sgn: p.eps_sgn,
            g: p.g,
        }
    }
}

impl From<RobotParams> for FlatRobotParams {
    fn from(p: RobotParams) -> Self {
        let Geometry {
            r_base,
            r_platform,
            l_arm,
            l_rod,
        } = p.geometry;
        Self {
            r_base,
            r_platform,
            l_arm,
            l_rod,
            m_arm: p.m_arm,
            l_arm_com: p.l_arm_com,
            i_arm: p.i_arm,
            i_motor: p.i_motor,
            m_rod: p.m_rod,
            rod_lump_elbow: p.rod_lump_elbow,
            m_platform: p.m_platform,
            m_payload: p.m_payload,
            fv: p.fv,
            fc: p.fc,
            eps_sgn: p.eps_sgn,
            g: p.g,
        }
    }
}

impl Default for RobotParams {
    /// The defaults of docs/model.md 2.3.
    fn default() -> Self {
        Self {
            geometry: Geometry::default(),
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

    fn slot(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "R_base" => &mut self.geometry.r_base,
            "r_platform" => &mut self.geometry.r_platform,
            "l_arm" => &mut self.geometry.l_arm,
            "l_rod" => &mut self.geometry.l_rod,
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
        self.i_motor + self.i_arm + self.m_elbow() * self.geometry.l_arm * self.geometry.l_arm
    }

    /// Gravity moment coefficient of one arm, `m_arm l_arm_com + m_elbow l_arm` (kg m), so that
    /// `G_L,i = coefficient * g * cos q_i` (Eq. 6).
    pub fn arm_moment(&self) -> f64 {
        self.m_arm * self.l_arm_com + self.m_elbow() * self.geometry.l_arm
    }

    /// Checks that the parameters describe a robot.
    ///
    /// Rules (the first violation is reported, in table order):
    /// * every parameter finite;
    /// * lengths `R_base`, `r_platform`, `l_arm`, `l_rod`, `l_arm_com` and masses `m_arm`, `m_rod`,
    ///   `m_platform` strictly positive;
    /// * `m_payload`, `I_arm`, `I_motor`, `Fv`, `Fc`, `g` non-negative (no payload, a massless
    ///   rotor, no friction and zero gravity are ordinary test cases);
    /// * `rod_lump_elbow` in [0, 1]; `eps_sgn` any finite value (`<= 0` is the pure sign).
    ///
    /// Whether the robot assembles at a given state, or reaches a given path, is a question of
    /// that state or path, not of the parameters: the plant checks its initial state
    /// ([`crate::Plant::check_state`]), the reference its path points.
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
        Ok(())
    }
}
