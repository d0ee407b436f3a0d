//! The test-only FMU `faulty`: a pass-through `y = u` (direct feedthrough) that injects a fault
//! on request, for the master's fault-isolation tests. It is built and packed only by those
//! tests (`fmu_pack::build_and_pack_one`), never with the project's FMUs. The one FFI line is
//! [`fmi2_export::export_fmi2!`] at the end.

pub mod model;
pub mod vars;

pub use model::{Fault, Faulty};

fmi2_export::export_fmi2!(Faulty);
