//! The test-only Model Exchange FMU `events`: a bouncing ball (state events at analytic bounce
//! times), a stair (time events), a step event at each apex of the ball and, on request, a
//! terminate request at a chosen bounce. It checks the master's Model Exchange import
//! (docs/model-exchange.md 5); it is built and packed only by tests
//! (`fmu_pack::build_and_pack_one`), never with the project's FMUs. The one FFI line is
//! [`fmi2_export::export_fmi2!`] at the end.

pub mod model;
pub mod vars;

pub use model::{Events, analytic_bounces};

fmi2_export::export_fmi2!(Events);
