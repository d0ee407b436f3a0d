//! `fmu-pack [--only MODEL_IDENTIFIER|fis] [OUT_DIR]`: builds the FMU crates in release and
//! writes `<modelIdentifier>.fmu` for each into OUT_DIR (default: `target/fmu`), then the FIS
//! FMU library and the example FIS FMUs (`fis_paper_it2.fmu`, ...; `--only fis`: just those).
//! `--only faulty` or `--only events` packs that test-only FMU alone.

use std::path::PathBuf;
use std::process::ExitCode;

fn usage() -> String {
    format!(
        "usage: fmu-pack [--only MODEL_IDENTIFIER|fis] [OUT_DIR]\n\nBuilds the FMU crates in release \
         and writes <modelIdentifier>.fmu into OUT_DIR (default {}), then the FIS FMU library and \
         the example FIS FMUs (--only fis: just those; --only faulty, --only events: that test-only FMU).\nFMUs: {}",
        fmu_pack::default_fmu_dir().display(),
        fmu_pack::FMUS
            .iter()
            .map(|f| format!("{} (crate {})", f.model_identifier, f.package))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let mut only: Option<String> = None;
    let mut out_dir: Option<PathBuf> = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "-h" | "--help" => {
                println!("{}", usage());
                return ExitCode::SUCCESS;
            }
            "--only" => only = args.next(),
            _ if out_dir.is_none() && !a.starts_with('-') => out_dir = Some(PathBuf::from(a)),
            _ => {
                eprintln!("fmu-pack: unexpected argument {a:?}\n\n{}", usage());
                return ExitCode::FAILURE;
            }
        }
    }
    let out_dir = out_dir.unwrap_or_else(fmu_pack::default_fmu_dir);
    if only.is_none() || only.as_deref() == Some("fis") {
        let result = if only.is_none() {
            fmu_pack::build_and_pack_all(&out_dir)
        } else {
            fmu_pack::build_fis().and_then(|_| fmu_pack::pack_fis_examples(&out_dir))
        };
        cosim::unpack::remove_this_process_folder();
        return report(result);
    }
    if let Some(&(id, package)) = fmu_pack::TEST_FMUS
        .iter()
        .find(|(id, _)| only.as_deref() == Some(*id))
    {
        // A test-only FMU (never packed with the project's FMUs, no cross-check folder).
        let result = fmu_pack::build_and_pack_one(id, package, &out_dir).map(|p| vec![p]);
        cosim::unpack::remove_this_process_folder();
        return report(result);
    }
    let fmus: Vec<fmu_pack::FmuCrate> = fmu_pack::FMUS
        .iter()
        .filter(|f| only.as_deref().is_none_or(|id| id == f.model_identifier))
        .copied()
        .collect();
    if fmus.is_empty() {
        eprintln!("fmu-pack: no FMU named {only:?}\n\n{}", usage());
        return ExitCode::FAILURE;
    }
    let result = fmu_pack::build_and_pack(&fmus, &out_dir);
    // The FMUs the cross-check reference runs unpacked.
    cosim::unpack::remove_this_process_folder();
    report(result)
}

fn report(result: Result<Vec<PathBuf>, fmu_pack::PackError>) -> ExitCode {
    match result {
        Ok(paths) => {
            for p in paths {
                println!("{}", p.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("fmu-pack: {e}");
            ExitCode::FAILURE
        }
    }
}
