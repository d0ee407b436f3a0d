//! # master: an FMI 2.0 co-simulation master for the paper's closed loop and beyond
pub mod bench;
pub mod cosim;
pub mod direct;
pub mod error;
pub mod experiments;
pub mod fmu;
pub mod logcapture;
pub mod objectives;
pub mod output;
pub mod reference;
pub mod report;
pub mod system;
pub use error::{Error, Result};
