//! The reference FMU `delta_trajectory`: the paper's desired platform path (Eq. 16) and the
//! joint reference the controllers track, `q_ref = IK(X)` (closed form, elbow out) and
//! `qd_ref = J^-1 Xdot` (analytic), as an FMI 2.0 Co-Simulation slave without inputs. The
//! outputs are exact at every communication point: the start time in Initialization Mode,
//! `t + h` after `fmi2DoStep(t, h)`. The formulas live in the `delta` crate
//! ([`delta::PaperTrajectory`], [`delta::Kinematics`]), the same calls the master's built-in
//! reference makes; the one FFI line is [`fmi2_export::export_fmi2!`] at the end.

pub mod model;
pub mod vars;

pub use model::DeltaTrajectory;

fmi2_export::export_fmi2!(DeltaTrajectory);
