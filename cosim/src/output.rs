//! Result files, written atomically (temporary file, then rename): a failed run never leaves
//! a half-written file behind.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::error::{Error, Result};

/// Whether the process `pid` is alive on this machine (Linux: `/proc/<pid>` exists). Where
/// there is no `/proc`, every process counts as alive, so nothing of another process is removed.
pub(crate) fn process_alive(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.join("self").exists() || proc.join(pid.to_string()).exists()
}

/// Removes the temporaries `.<name>.<pid>.tmp` that a killed writer of `<name>` left in `dir`
/// (their process is gone); those of live processes stay. Returns how many were removed.
pub fn remove_stale_temporaries(dir: &Path, name: &str) -> usize {
    let prefix = format!(".{name}.");
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut removed = 0;
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = file
            .strip_prefix(&prefix)
            .and_then(|rest| rest.strip_suffix(".tmp"))
            .and_then(|pid| pid.parse::<u32>().ok())
        else {
            continue;
        };
        if pid != std::process::id()
            && !process_alive(pid)
            && std::fs::remove_file(entry.path()).is_ok()
        {
            removed += 1;
        }
    }
    removed
}

/// The files this process reads as inputs (system descriptions, FMUs, candidates), which no
/// result file may replace.
static INPUTS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Marks the existing file `path` as an input of this process: [`write_atomic`] refuses to
/// replace it (a mistyped `--out` must not destroy the system, an FMU or a candidates file).
pub fn protect_input(path: &Path) {
    if let (Ok(p), Ok(mut inputs)) = (path.canonicalize(), INPUTS.lock())
        && !inputs.contains(&p)
    {
        inputs.push(p);
    }
}

fn is_input(path: &Path) -> bool {
    let Ok(p) = path.canonicalize() else {
        return false; // not there yet: not an input
    };
    INPUTS.lock().is_ok_and(|inputs| inputs.contains(&p))
}

/// Writes `bytes` to `path` through a temporary file `.<name>.<pid>.tmp` in the same directory,
/// removed on every error; stale temporaries of `path` left by killed writers go first. A file
/// this process reads as an input ([`protect_input`]) is never replaced.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    if is_input(path) {
        return Err(Error::io(
            path,
            std::io::Error::other(
                "this file is an input of the run (a system, an FMU or a candidates file), \
                 so a result must not replace it: choose another output path",
            ),
        ));
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    remove_stale_temporaries(dir, &name);
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let write = || -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    };
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

/// A CSV with a header row and full-precision numbers (shortest text that reads back exactly).
pub fn csv_text(columns: &[String], data: &[f64]) -> String {
    let n = columns.len().max(1);
    let mut out = String::with_capacity(data.len() * 20);
    out.push_str(&columns.join(","));
    out.push('\n');
    for row in data.chunks(n) {
        for (j, x) in row.iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            out.push_str(&format!("{x:?}"));
        }
        out.push('\n');
    }
    out
}

/// Writes a CSV atomically.
pub fn write_csv(path: &Path, columns: &[String], data: &[f64]) -> Result<()> {
    write_atomic(path, csv_text(columns, data).as_bytes())
}

/// Writes pretty JSON atomically.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<()> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| Error::io(path, std::io::Error::other(e)))?;
    write_atomic(path, format!("{text}\n").as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_write_removes_the_stale_temporaries_of_dead_writers_only() {
        let dir = std::env::temp_dir().join(format!("cosim-output-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // A pid that cannot be alive (above Linux's pid_max) and this process's own.
        let dead = dir.join(".run.csv.4194999.tmp");
        let other = dir.join(".other.csv.4194999.tmp");
        let alive = dir.join(".run.csv.1.tmp");
        for f in [&dead, &other, &alive] {
            std::fs::write(f, b"half").unwrap();
        }
        write_atomic(&dir.join("run.csv"), b"whole\n").unwrap();
        assert!(!dead.exists(), "the dead writer's temporary is gone");
        assert!(other.exists(), "another file's temporary stays");
        assert!(alive.exists(), "pid 1 is alive: its temporary stays");
        assert_eq!(std::fs::read(dir.join("run.csv")).unwrap(), b"whole\n");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
