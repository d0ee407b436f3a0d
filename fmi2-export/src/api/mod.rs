//! The bodies of every FMI 2.0 function, generic over the model. The exported `extern "C"`
//! shims of [`export_fmi2!`](crate::export_fmi2) call these and nothing else.
//!
//! Every function here:
//! 1. rejects a null or foreign instance pointer with `fmi2Error`;
//! 2. runs its body inside `catch_unwind`: a panic is logged, poisons the instance (only
//!    `fmi2Reset`, `fmi2FreeInstance` and `fmi2SetDebugLogging` work afterwards) and returns
//!    `fmi2Error`, so no panic ever crosses the C ABI;
//! 3. checks the state machine ([`crate::state::allowed`]) and the interface of the instance;
//! 4. checks null pointers and counts before it reads or writes any array;
//! 5. logs the reason of every non-OK status through the instance's logger, and moves the
//!    instance to the `error` state on `fmi2Error` (the standard's rule).
//!
//! By concern: [`common`] (no instance, and the functions of both interfaces), [`get_set`]
//! (variable values), [`fmu_state`] (FMU states), [`model_exchange`], [`co_simulation`]; all
//! go through [`boundary`]. Every function is also available at this module's root.

mod boundary;
pub mod co_simulation;
pub mod common;
pub mod fmu_state;
pub mod get_set;
pub mod model_exchange;

pub use co_simulation::*;
pub use common::*;
pub use fmu_state::*;
pub use get_set::*;
pub use model_exchange::*;
