//! The controller FMU `it2flc_controller` (docs/model.md section 4.1): three PID-type IT2
//! fuzzy controllers (or plain PIDs, `mode = 1`) as one sampled FMI 2.0 Co-Simulation slave with
//! zero-order hold. The control law lives in the `it2-fuzzy` crate; this crate only maps the
//! FMU's variables onto it (and the Integer codes and variable names onto the library's types,
//! [`params`]). The one FFI line is [`fmi2_export::export_fmi2!`] at the end.

pub mod model;
pub mod params;
pub mod vars;

pub use model::Controller;

fmi2_export::export_fmi2!(Controller);
