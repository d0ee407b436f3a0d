//! The co-simulation error type: every failure names the file, FMU, call or variable involved.

use std::path::PathBuf;

/// What went wrong.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The .fmu archive is missing, corrupt or not what the master can run.
    #[error("{path}: {message}")]
    Fmu {
        /// The archive.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// An FMU function returned fmi2Discard, fmi2Error or fmi2Fatal.
    #[error("FMU \"{fmu}\": {call} returned {status} at t = {time}{}", messages_suffix(.messages))]
    FmuCall {
        /// The FMU's name in the system.
        fmu: String,
        /// The FMI function.
        call: &'static str,
        /// The status name.
        status: &'static str,
        /// Communication time of the call.
        time: f64,
        /// What the FMU logged about it.
        messages: Vec<String>,
    },
    /// The Model Exchange integration of an FMU failed: a value the FMU gave cannot be
    /// integrated (a derivative or event indicator that is not finite), the step size fell
    /// under the solver's minimum, or the event iteration did not settle (docs/model-exchange.md).
    #[error("FMU \"{fmu}\": {call} at t = {time}: {message}")]
    Solver {
        /// The FMU's name in the system.
        fmu: String,
        /// The FMI function (or solver stage) involved.
        call: &'static str,
        /// The time of the failure.
        time: f64,
        /// What happened.
        message: String,
    },
    /// The system description is invalid.
    #[error("{origin}: {message}")]
    Config {
        /// The file (or "embedded default system", or "--set").
        origin: String,
        /// Why.
        message: String,
    },
}

fn messages_suffix(messages: &[String]) -> String {
    if messages.is_empty() {
        String::new()
    } else {
        format!("; the FMU logged:\n  {}", messages.join("\n  "))
    }
}

/// Result with the master's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// A configuration error.
    pub fn config(origin: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Config {
            origin: origin.into(),
            message: message.into(),
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}

/// A number in short form for messages: `1e-300`, `1e12`, `0.001`, `4` (the shortest text that
/// reads back to the same value, in exponent form outside 1e-4 to 1e6).
pub fn short(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn status_name(e: &fmi::fmi2::Fmi2Error) -> &'static str {
    match e {
        fmi::fmi2::Fmi2Error::Discard => "fmi2Discard",
        fmi::fmi2::Fmi2Error::Error => "fmi2Error",
        fmi::fmi2::Fmi2Error::Fatal => "fmi2Fatal",
        _ => "an unexpected status",
    }
}

/// The error of an FMI call that returned `e`, with what the instance logged.
pub(crate) fn call_error(
    fmu: &str,
    instance_name: &str,
    call: &'static str,
    e: &fmi::fmi2::Fmi2Error,
    time: f64,
) -> Error {
    Error::FmuCall {
        fmu: fmu.to_string(),
        call,
        status: status_name(e),
        time,
        messages: crate::logcapture::take(instance_name),
    }
}
