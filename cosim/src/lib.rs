//! # cosim: a generic FMI 2.0 co-simulation core
//!
//! It knows no model: it loads FMI 2.0 Co-Simulation FMUs with rust-fmi
//! ([`fmu::FmuArchive`]), drives their instances with errors that name the FMU, the call and
//! what the FMU logged ([`fmu::Slave`], [`logcapture`]), and writes result files atomically
//! ([`output`]), reads system descriptions ([`system`]) and runs them with Gauss-Seidel or
//! Jacobi stepping and recording ([`runner`]). The master's experiments and the packer's
//! cross-check runs are built on it.
pub mod error;
mod file;
pub mod fmu;
pub mod logcapture;
pub mod me;
pub mod output;
pub mod runner;
pub mod ssp;
pub mod system;
pub mod unpack;
pub use error::{Error, Result};
