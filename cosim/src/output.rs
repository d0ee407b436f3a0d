//! Result files, written atomically (temporary file, then rename): a failed run never leaves
//! a half-written file behind.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};

/// Writes `bytes` to `path` through a temporary file in the same directory.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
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
