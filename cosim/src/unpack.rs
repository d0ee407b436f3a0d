//! Where FMU archives are unpacked: one folder per process, `<temp>/cosim-fmus-<pid>/`, holding
//! one `fmi-rs*` folder per loaded FMU.
//!
//! An import removes its own folder when dropped, but imports held until the process ends (a
//! thread pool's thread-local runners, a worker killed by a signal or a timeout) are never
//! dropped. So the folder of a process is removed by [`remove_this_process_folder`] at the end
//! of a command, and the folders of processes that are gone are removed by the next process
//! that unpacks an FMU (or by [`remove_stale_folders`], which a parent calls after a worker
//! dies, [`remove_folder_of`]). Nothing is left behind for long, whatever the way a process ended.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;

use crate::output::process_alive;

const PREFIX: &str = "cosim-fmus-";

fn folder_of(pid: u32) -> PathBuf {
    std::env::temp_dir().join(format!("{PREFIX}{pid}"))
}

/// Removes the unpack folders of processes that are no longer alive; returns how many.
pub fn remove_stale_folders() -> usize {
    let Ok(entries) = std::fs::read_dir(std::env::temp_dir()) else {
        return 0;
    };
    let own = std::process::id();
    let mut removed = 0;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = name
            .strip_prefix(PREFIX)
            .and_then(|p| p.parse::<u32>().ok())
        else {
            continue;
        };
        if pid != own && !process_alive(pid) && std::fs::remove_dir_all(entry.path()).is_ok() {
            removed += 1;
        }
    }
    removed
}

/// This process's unpack folder, created on first use (after removing stale ones).
fn this_process_folder() -> std::io::Result<&'static Path> {
    static FOLDER: OnceLock<PathBuf> = OnceLock::new();
    if let Some(folder) = FOLDER.get() {
        std::fs::create_dir_all(folder)?;
        return Ok(folder);
    }
    remove_stale_folders();
    let folder = folder_of(std::process::id());
    std::fs::create_dir_all(&folder)?;
    Ok(FOLDER.get_or_init(|| folder))
}

/// Removes this process's unpack folder. Call it when no FMU of this process will be
/// instantiated again (the end of a command); loaded libraries stay usable.
pub fn remove_this_process_folder() {
    remove_folder_of(std::process::id());
}

/// Removes the unpack folder of process `pid`, which has ended (a parent calls it after it
/// reaped a worker).
pub fn remove_folder_of(pid: u32) {
    let _ = std::fs::remove_dir_all(folder_of(pid));
}

/// Unpacks the FMU archive at `path` into this process's folder and reads its
/// modelDescription.xml.
pub fn unpack(path: &Path) -> Result<Fmi2Import, String> {
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| e.to_string())?;
    let folder = this_process_folder()
        .map_err(|e| format!("cannot create the unpack folder in the temporary folder: {e}"))?;
    let dir = tempfile::Builder::new()
        .prefix("fmi-rs")
        .tempdir_in(folder)
        .map_err(|e| format!("cannot create a folder in {}: {e}", folder.display()))?;
    archive.extract(dir.path()).map_err(|e| e.to_string())?;
    let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml"))
        .map_err(|e| format!("modelDescription.xml: {e}"))?;
    Fmi2Import::new(dir, &xml).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_folders_of_dead_processes_are_removed_and_live_ones_kept() {
        // A pid above Linux's pid_max cannot be alive; pid 1 always is.
        let dead = folder_of(4_194_998);
        let alive = folder_of(1);
        for d in [&dead, &alive] {
            std::fs::create_dir_all(d.join("fmi-rsX")).unwrap();
        }
        assert!(remove_stale_folders() >= 1);
        assert!(!dead.exists());
        assert!(alive.exists());
        std::fs::remove_dir_all(&alive).unwrap();
    }
}
