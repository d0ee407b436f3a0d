//! JSON checkpoints, written atomically.
//!
//! [`save_json_atomic`] writes to `<file>.tmp` in the same directory, flushes it to disk and
//! renames it over the target, so a crash leaves either the old or the new checkpoint, never a
//! torn one. Floats round-trip bit for bit (`serde_json`'s shortest representation on output,
//! its `float_roundtrip` parser on input); infinities, which JSON lacks, are written as the
//! strings `"inf"` / `"-inf"` by [`f64_or_inf`].

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::{OptimError, Result};

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> OptimError + '_ {
    move |source| OptimError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Serialises `value` to `path` atomically (temp file in the same directory + rename).
pub fn save_json_atomic<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    let bytes = serde_json::to_vec(value).map_err(|source| OptimError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    let tmp = temporary_of(path);
    let write = || -> std::io::Result<()> {
        let mut file = fs::File::create(&tmp)?;
        file.write_all(&bytes)?;
        file.sync_all()?;
        fs::rename(&tmp, path)
    };
    write().map_err(|source| {
        let _ = fs::remove_file(&tmp);
        OptimError::Io {
            path: path.to_path_buf(),
            source,
        }
    })
}

/// The temporary of `path` (`<file>.tmp`).
fn temporary_of(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_else(|| "checkpoint".into());
    name.push(".tmp");
    path.with_file_name(name)
}

/// Reads a JSON value from `path`. A temporary `<file>.tmp` that a killed writer left beside it
/// is removed: the checkpoint itself is whole (the rename is atomic), the temporary never is.
pub fn load_json<T: DeserializeOwned>(path: &Path) -> Result<T> {
    let _ = fs::remove_file(temporary_of(path));
    let bytes = fs::read(path).map_err(io_err(path))?;
    serde_json::from_slice(&bytes).map_err(|source| OptimError::Json {
        path: path.to_path_buf(),
        source,
    })
}

/// Serde helpers for an `f64` that may be infinite (crowding distances): finite values as JSON
/// numbers, `inf` / `-inf` / `nan` as strings.
pub mod f64_or_inf {
    use serde::de::{self, Visitor};
    use serde::{Deserializer, Serializer};
    use std::fmt;

    /// Serialise.
    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_f64(*v)
        } else if v.is_nan() {
            s.serialize_str("nan")
        } else if *v > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }

    struct V;
    impl Visitor<'_> for V {
        type Value = f64;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("a number or \"inf\", \"-inf\", \"nan\"")
        }
        fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
            Ok(v)
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
            Ok(v as f64)
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
            Ok(v as f64)
        }
        fn visit_str<E: de::Error>(self, v: &str) -> Result<f64, E> {
            match v {
                "inf" => Ok(f64::INFINITY),
                "-inf" => Ok(f64::NEG_INFINITY),
                "nan" => Ok(f64::NAN),
                _ => Err(E::invalid_value(de::Unexpected::Str(v), &self)),
            }
        }
    }

    /// Deserialise.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Serialize, Deserialize, PartialEq, Debug)]
    struct T {
        #[serde(with = "f64_or_inf")]
        a: f64,
        b: Vec<f64>,
    }

    #[test]
    fn round_trip_bits_and_infinity() {
        let dir = std::env::temp_dir().join(format!("optim-ckpt-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let p = dir.join("t.json");
        let v = T {
            a: f64::INFINITY,
            b: vec![0.1 + 0.2, 1.0 / 3.0, 1e-310, f64::MAX, -0.0, 2.0_f64.sqrt()],
        };
        save_json_atomic(&p, &v).unwrap();
        let w: T = load_json(&p).unwrap();
        assert_eq!(w.a, f64::INFINITY);
        for (x, y) in v.b.iter().zip(&w.b) {
            assert_eq!(x.to_bits(), y.to_bits());
        }
        assert!(!dir.join("t.json.tmp").exists());
        // A half-written temporary left by a killed writer goes when the checkpoint is read.
        fs::write(dir.join("t.json.tmp"), b"{\"a\": 1, \"b\": [0.").unwrap();
        let again: T = load_json(&p).unwrap();
        assert_eq!(again, w);
        assert!(!dir.join("t.json.tmp").exists());
        fs::remove_dir_all(&dir).unwrap();
    }
}
