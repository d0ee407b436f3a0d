//! Collects what FMUs log. rust-fmi's callback forwards every FMU message to the `log` facade
//! with the instance name as target; this logger keeps the last messages of each instance so
//! that an error can show them, and prints them when `--verbose` asked for it.

use std::collections::{HashMap, VecDeque};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};

const KEEP: usize = 32;

struct Capture {
    messages: Mutex<HashMap<String, VecDeque<String>>>,
    echo: AtomicBool,
}

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }

    fn log(&self, record: &log::Record) {
        // Only FMU messages (rust-fmi logs them with module path "logger").
        if record.module_path() != Some("logger") {
            if self.echo.load(Ordering::Relaxed) && record.level() <= log::Level::Warn {
                eprintln!("[{}] {}", record.level(), record.args());
            }
            return;
        }
        let text = format!("[{}] {}", record.level(), record.args());
        if self.echo.load(Ordering::Relaxed) {
            eprintln!("{}: {text}", record.target());
        }
        if let Ok(mut map) = self.messages.lock() {
            let q = map.entry(record.target().to_string()).or_default();
            if q.len() == KEEP {
                q.pop_front();
            }
            q.push_back(text);
        }
    }

    fn flush(&self) {}
}

fn capture() -> &'static Capture {
    static CAPTURE: OnceLock<Capture> = OnceLock::new();
    CAPTURE.get_or_init(|| Capture {
        messages: Mutex::new(HashMap::new()),
        echo: AtomicBool::new(false),
    })
}

/// Installs the capturing logger (once per process; later calls do nothing).
pub fn install() {
    static INSTALLED: OnceLock<()> = OnceLock::new();
    INSTALLED.get_or_init(|| {
        if log::set_logger(capture()).is_ok() {
            log::set_max_level(log::LevelFilter::Info);
        }
    });
}

/// Also prints every FMU message to stderr.
pub fn set_echo(on: bool) {
    capture().echo.store(on, Ordering::Relaxed);
}

/// A process-unique instance name for the FMU called `fmu` in a system.
pub fn unique_instance_name(fmu: &str) -> String {
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    format!("{fmu}#{}", NEXT.fetch_add(1, Ordering::Relaxed))
}

/// Takes the messages logged so far by the instance `instance_name`.
pub fn take(instance_name: &str) -> Vec<String> {
    capture()
        .messages
        .lock()
        .ok()
        .and_then(|mut m| m.remove(instance_name))
        .map(Vec::from)
        .unwrap_or_default()
}

/// Forgets the messages of `instance_name` (when it is freed).
pub fn forget(instance_name: &str) {
    if let Ok(mut m) = capture().messages.lock() {
        m.remove(instance_name);
    }
}
