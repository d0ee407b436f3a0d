//! The paper's closed loop as the master's embedded default system: three FMUs, the reference
//! trajectory, the controller and the robot (see `docs/model.md`, "The closed loop").

use std::path::Path;

use cosim::system::{Origin, SystemConfig};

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
