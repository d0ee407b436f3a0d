//! Logging through the importer's `fmi2CallbackLogger`, per instance (no process-global logger).
//!
//! Categories (declared in every modelDescription.xml, controlled by `fmi2SetDebugLogging`):
//! - `logEvents`: state changes (initialization, steps that changed mode, reset, terminate);
//! - `logCalls`: every FMI call with its arguments (the first thing to switch on when debugging);
//! - `logStatusWarning`, `logStatusDiscard`, `logStatusError`, `logStatusFatal`: the reasons for
//!   non-OK statuses;
//! - `logAll`: all of the above.
//!
//! Policy: `logStatusError` and `logStatusFatal` are on from instantiation whatever `loggingOn`
//! says (an importer must be able to learn why a call failed); the other categories follow
//! `loggingOn` of `fmi2Instantiate` and can be switched one by one with `fmi2SetDebugLogging`,
//! which with `nCategories = 0` (or the name `logAll`) switches them all; only naming
//! `logStatusError` or `logStatusFatal` switches those off.

use std::ffi::CString;

use crate::types::{Fmi2CallbackLogger, Fmi2ComponentEnvironment, Fmi2Status};

/// A log category.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Category {
    /// `logEvents`
    Events,
    /// `logCalls`
    Calls,
    /// `logStatusWarning`
    StatusWarning,
    /// `logStatusDiscard`
    StatusDiscard,
    /// `logStatusError`
    StatusError,
    /// `logStatusFatal`
    StatusFatal,
}

impl Category {
    /// The categories in declaration order, with their descriptions.
    pub const ALL: &'static [(Category, &'static str)] = &[
        (Category::Events, "State changes of the instance"),
        (
            Category::Calls,
            "Every FMI function call with its arguments",
        ),
        (Category::StatusWarning, "Reasons for fmi2Warning"),
        (Category::StatusDiscard, "Reasons for fmi2Discard"),
        (Category::StatusError, "Reasons for fmi2Error"),
        (Category::StatusFatal, "Reasons for fmi2Fatal"),
    ];

    /// The name in the modelDescription.xml.
    pub const fn name(self) -> &'static str {
        match self {
            Category::Events => "logEvents",
            Category::Calls => "logCalls",
            Category::StatusWarning => "logStatusWarning",
            Category::StatusDiscard => "logStatusDiscard",
            Category::StatusError => "logStatusError",
            Category::StatusFatal => "logStatusFatal",
        }
    }

    /// The name `logAll`, which stands for every category.
    pub const ALL_NAME: &'static str = "logAll";

    const fn bit(self) -> u8 {
        1 << (self as u8)
    }

    /// The category that reports a status, if any.
    pub fn for_status(status: Fmi2Status) -> Option<Category> {
        match status {
            Fmi2Status::Warning => Some(Category::StatusWarning),
            Fmi2Status::Discard => Some(Category::StatusDiscard),
            Fmi2Status::Error => Some(Category::StatusError),
            Fmi2Status::Fatal => Some(Category::StatusFatal),
            Fmi2Status::Ok | Fmi2Status::Pending => None,
        }
    }
}

/// The logger of one instance: the callback, its environment, the instance name and which
/// categories are on.
#[derive(Debug)]
pub struct Logger {
    callback: Fmi2CallbackLogger,
    environment: Fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: u8,
}

// SAFETY: the environment pointer is only ever handed back to the importer's own callback; the
// standard lets an importer call an instance from any thread (one call at a time), so the
// importer's callback and environment must tolerate that.
unsafe impl Send for Logger {}

impl Logger {
    /// A logger with the categories of `fmi2Instantiate(..., loggingOn)`.
    pub fn new(
        callback: Fmi2CallbackLogger,
        environment: Fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        let mut logger = Logger {
            callback,
            environment,
            instance_name: to_cstring(instance_name),
            enabled: 0,
        };
        logger.set_all(logging_on);
        logger
    }

    /// The instance name.
    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// Switches every category; error and fatal stay on when switching off is asked for by
    /// `loggingOn = false` at instantiation (see the module docs).
    pub fn set_all(&mut self, on: bool) {
        self.enabled = if on {
            0xff
        } else {
            Category::StatusError.bit() | Category::StatusFatal.bit()
        };
    }

    /// Switches the category named `name` (`logAll` switches all); false if the name is unknown.
    pub fn set_category(&mut self, name: &str, on: bool) -> bool {
        if name == Category::ALL_NAME {
            self.set_all(on);
            return true;
        }
        match Category::ALL.iter().find(|(c, _)| c.name() == name) {
            Some((c, _)) => {
                if on {
                    self.enabled |= c.bit();
                } else {
                    self.enabled &= !c.bit();
                }
                true
            }
            None => false,
        }
    }

    /// Whether a category is on.
    #[inline]
    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled & category.bit() != 0 && self.callback.is_some()
    }

    /// Sends `message` with `status` under `category`, if that category is on.
    pub fn log(&self, status: Fmi2Status, category: Category, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        let Some(callback) = self.callback else {
            return;
        };
        let category = to_cstring(category.name());
        // The message is the format string itself, with every '%' doubled and no variadic
        // argument: printf-style loggers print it unchanged, and so do loggers that ignore
        // the variadic part and print the format (as some importers do).
        let format = to_cstring(&message.replace('%', "%%"));
        // SAFETY: the callback was given by the importer in fmi2Instantiate with the
        // fmi2CallbackLogger signature; every string passed is a valid NUL-terminated C string
        // that outlives the call, and the format has no conversion (only "%%"), so it reads
        // no variadic argument.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                category.as_ptr(),
                format.as_ptr(),
            );
        }
    }

    /// Reports the reason of a non-OK status under that status's category.
    pub fn status(&self, status: Fmi2Status, message: &str) {
        if let Some(category) = Category::for_status(status) {
            self.log(status, category, message);
        }
    }
}

/// A C string of `s`, with any interior NUL replaced so that nothing is lost silently.
pub fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', "\\0")).unwrap_or_default()
}
