//! Delta parallel robot model for the reproduction of Lu & Liu (2016), "Optimal Design and
//! Tuning of PID-type Interval Type-2 Fuzzy Logic Controllers for Delta Parallel Robots".
//!
//! Pure Rust (nalgebra fixed-size types, no heap allocation on the simulation path):
//!
//! * [`params`]: [`RobotParams`] (docs/model.md 2.3 table), validation, lumped quantities
//!   `m_elbow`, `m_n`, `I_L`;
//! * [`kinematics`]: closed-form inverse (elbow out) and forward (three-sphere intersection,
//!   lower root) kinematics, Jacobian `J` (`Xdot = J qd`) and `Jdot`, singularity checks;
//! * [`dynamics`]: the Codourey lumped-mass model of the paper's Eq. 1-7,
//!   `tau = A qdd + Tcc qd + Tg + Fv qd + Fc sgn(qd)`, inverse and forward dynamics, energies;
//! * [`trajectory`]: the paper's desired trajectory (Eq. 16) and its joint reference;
//! * [`stops`]: [`EndStops`], the joint end stops (one-sided spring-dampers outside
//!   `[q_min, q_max]`) that catch the arms when no torque holds them;
//! * [`plant`]: the fixed-step RK4 simulation core shared by the plant FMU and direct masters.
//!
//! Frames (docs/model.md 2.1): base centre at the origin, z up, gravity along -z; chains at
//! `phi_i = 0, 120, 240` degrees about z, joint 1 on +x; `q_i` is the angle of arm `i` below
//! the base plane (0 horizontal outwards, positive downwards). See `README.md` for the
//! derivations, the parameter table and the integrator accuracy.
//!
//! ```
//! use delta::{Kinematics, PaperTrajectory, Plant};
//! let kin = Kinematics::default();
//! let r = PaperTrajectory::default().joint_reference(&kin, 0.0).unwrap();
//! assert!((r.q[0] - 0.3120666288116536).abs() < 1e-12);
//! let mut plant = Plant::default();
//! let tau = delta::Dynamics::default()
//!     .inverse_dynamics(&r.q, &r.qd, &r.qdd)
//!     .unwrap();
//! plant.do_step([tau.x, tau.y, tau.z], 1e-3).unwrap();
//! let [_x, _y, z] = plant.platform_position().unwrap();
//! assert!((z + 0.6769).abs() < 1e-3);
//! ```

#![forbid(unsafe_code)]
#![warn(missing_docs)]
// Guards are written `if !(x > 0.0)` on purpose: the negation also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod dynamics;
pub mod kinematics;
pub mod params;
pub mod plant;
pub mod sensor;
pub mod stops;
pub mod trajectory;

pub use nalgebra;

pub use dynamics::{DynamicTerms, Dynamics, DynamicsError};
pub use kinematics::{
    Configuration, Geometry, Kinematics, KinematicsError, Target, Unreachability,
};
pub use params::{ParamError, RobotParams, UnknownParam};
pub use plant::{
    CheckedConfiguration, DEFAULT_H_MAX, DEFAULT_Q0, H_MAX_FLOOR, MAX_SUB_STEPS, Plant, PlantError,
    PlantState, check_h_max, sub_steps,
};
pub use stops::EndStops;
pub use trajectory::{JointReference, PaperTrajectory, PlatformReference};
