//! The paper's closed loop as the master's embedded default system: three FMUs, the reference
//! trajectory, the controller and the robot (see `docs/model.md`, "The closed loop").

use std::path::Path;

use cosim::system::{Origin, SystemConfig};

use crate::error::{Error, Result};

/// The embedded default system (TOML); `master system` prints it.
pub const PAPER_SYSTEM: &str = include_str!("paper_system.toml");

/// The paper's closed loop, with the FMUs looked up in `fmu_dir`.
pub fn paper(fmu_dir: &Path) -> SystemConfig {
    SystemConfig::parse(
        PAPER_SYSTEM,
        Origin {
            label: "embedded default system".into(),
            base_dir: fmu_dir.to_path_buf(),
        },
    )
    .unwrap_or_else(|e| unreachable!("the embedded system is valid: {e}"))
}

/// Puts the FMU at `path` in the place of the system's FMU called `controller` (`--controller`:
/// a `.fis` controller, say, in the paper's loop).
pub fn replace_controller(config: &mut SystemConfig, path: &Path) -> Result<()> {
    let name = crate::paper::CONTROLLER;
    let origin = config.origin.label.clone();
    let fmu = config
        .fmu
        .iter_mut()
        .find(|f| f.name == name)
        .ok_or_else(|| {
            Error::config(
                "--controller",
                format!("the system ({origin}) has no FMU called \"{name}\" to replace"),
            )
        })?;
    if !path.is_file() {
        return Err(Error::Fmu {
            path: path.to_path_buf(),
            message: "no such FMU file (--controller)".into(),
        });
    }
    fmu.path = std::path::absolute(path).map_err(|e| Error::io(path, e))?;
    Ok(())
}
