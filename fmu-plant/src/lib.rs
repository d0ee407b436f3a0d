//! The plant FMU `delta_robot` (docs/model.md sections 2 and 4.1): the Delta robot's lumped-mass
//! dynamics with friction, as one FMU with both FMI 2.0 interfaces. Co-Simulation integrates
//! each communication step with fixed-step RK4 sub-steps of at most `h_max` (the `delta` crate's
//! [`delta::Plant::do_step`]) and reads the joints through the sensor model
//! [`delta::sensor`] (Gaussian noise `q_noise`, `qd_noise` from `seed`, off by default); Model
//! Exchange exposes the states q, qd and their derivatives to the importer's solver. The model
//! code lives in `delta`; the one FFI line is [`fmi2_export::export_fmi2!`] at the end.

pub mod model;
pub mod vars;

pub use model::DeltaRobot;

fmi2_export::export_fmi2!(DeltaRobot);
