//! Reading a system description file, whatever its format: TOML ([`SystemConfig::parse`]) or
//! SSP 1.0 ([`crate::ssp::import`]). Apart from `system`, so that the system description does
//! not depend on the SSP module, which runs systems (`ssp` -> `runner` -> `system`).

use std::path::Path;

use crate::error::{Error, Result};
use crate::system::{Origin, SystemConfig};

impl SystemConfig {
    /// Reads a system description file: an SSP 1.0 archive (`.ssp`) or system structure
    /// description (`.ssd`) through [`crate::ssp::import`], else TOML, whose FMU paths are
    /// relative to its directory. An SSP without a step size or stop time gives NaN there, which
    /// [`SystemConfig::apply`] reports as missing unless `--set master.step=` (or
    /// `master.stop_time=`) gives it.
    pub fn from_file(path: &Path) -> Result<Self> {
        crate::output::protect_input(path);
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        if matches!(ext.as_deref(), Some("ssp" | "ssd")) {
            return crate::ssp::import(path);
        }
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::parse(
            &text,
            Origin {
                label: path.display().to_string(),
                base_dir,
            },
        )
    }
}
