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

/// The most an FMU archive may unpack to: 1 GiB (the FMUs of this project unpack to about
/// 2 MB; an archive of a few MB that unpacks to gigabytes of zeros is refused unread).
pub const MAX_UNPACKED_BYTES: u64 = 1 << 30;

/// Whether `path` opens as a zip archive.
pub fn archive_is_readable(path: &Path) -> bool {
    std::fs::File::open(path)
        .ok()
        .is_some_and(|f| zip::ZipArchive::new(f).is_ok())
}

/// Refuses an archive whose entries would unpack to more than `limit` bytes in all, naming the
/// largest entry, before anything is written. The sizes are those the archive declares, which
/// the zip reader holds every entry to while it extracts.
pub fn check_unpacked_size(path: &Path, limit: u64) -> Result<(), String> {
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| e.to_string())?;
    let mut total: u64 = 0;
    let mut largest = (0u64, String::new());
    for i in 0..archive.len() {
        let entry = archive.by_index_raw(i).map_err(|e| e.to_string())?;
        total = total.saturating_add(entry.size());
        if entry.size() >= largest.0 {
            let name = entry.name().map_err(|e| e.to_string())?.into_owned();
            largest = (entry.size(), name);
        }
    }
    if total > limit {
        return Err(format!(
            "the archive would unpack to {total} bytes, more than the limit of {limit} bytes; \
             its largest entry is {} ({} bytes)",
            largest.1, largest.0
        ));
    }
    Ok(())
}

/// Unpacks the FMU archive at `path` into this process's folder and reads its
/// modelDescription.xml.
pub fn unpack(path: &Path) -> Result<Fmi2Import, String> {
    check_unpacked_size(path, MAX_UNPACKED_BYTES)?;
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
    fn an_archive_that_unpacks_past_the_limit_is_refused_naming_its_largest_entry() {
        use std::io::Write as _;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bomb.fmu");
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        let deflated = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("modelDescription.xml", deflated).unwrap();
        zip.write_all(b"<fmiModelDescription/>").unwrap();
        zip.start_file("resources/zeros.bin", deflated).unwrap();
        zip.write_all(&vec![0u8; 4 << 20]).unwrap();
        zip.finish().unwrap();
        let packed = std::fs::metadata(&path).unwrap().len();
        assert!(packed < 64 << 10, "{packed} bytes packed");
        let m = check_unpacked_size(&path, 1 << 20).unwrap_err();
        assert!(
            m.contains("resources/zeros.bin") && m.contains("4194304 bytes"),
            "{m}"
        );
        assert!(check_unpacked_size(&path, 8 << 20).is_ok());
        // Refused before anything is unpacked: no folder of this archive's entries exists.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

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
