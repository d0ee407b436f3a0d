//! Packs the project's FMUs: builds the cdylib crates in release and writes
//! `<modelIdentifier>.fmu` archives with the FMI 2.0 layout:
//!
//! ```text
//! modelDescription.xml                 the committed modelDescription/<id>.xml
//! binaries/linux64/<id>.so             the cdylib, renamed to the modelIdentifier
//! documentation/index.html             variable table and the crate's README
//! ```
//!
//! Archives are written to a temporary file and renamed into place, so a failed run never
//! leaves a half-written .fmu behind.

use std::fmt;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One FMU of the workspace.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FmuCrate {
    /// The modelIdentifier (also the cdylib's lib name).
    pub model_identifier: &'static str,
    /// The Cargo package that builds it.
    pub package: &'static str,
}

/// The FMUs this workspace builds.
pub const FMUS: &[FmuCrate] = &[
    FmuCrate {
        model_identifier: "it2flc_controller",
        package: "fmu-controller",
    },
    FmuCrate {
        model_identifier: "delta_robot",
        package: "fmu-plant",
    },
];

/// What went wrong while packing.
#[derive(Debug)]
pub enum PackError {
    /// `cargo build` failed.
    Build(String),
    /// A file could not be read or written.
    Io(PathBuf, std::io::Error),
    /// The zip archive could not be written.
    Zip(PathBuf, String),
    /// The modelDescription.xml is not what this FMU should ship.
    ModelDescription(PathBuf, String),
}

impl fmt::Display for PackError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PackError::Build(m) => write!(f, "building the FMU libraries failed: {m}"),
            PackError::Io(p, e) => write!(f, "{}: {e}", p.display()),
            PackError::Zip(p, e) => write!(f, "{}: cannot write the archive: {e}", p.display()),
            PackError::ModelDescription(p, e) => write!(f, "{}: {e}", p.display()),
        }
    }
}

impl std::error::Error for PackError {}

/// The workspace root (where the top-level Cargo.toml is).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// Where the packed FMUs go by default: `<target dir>/fmu`.
pub fn default_fmu_dir() -> PathBuf {
    target_dir().join("fmu")
}

/// The Cargo target directory (honours `CARGO_TARGET_DIR`).
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .map(|p| {
            if p.is_absolute() {
                p
            } else {
                workspace_root().join(p)
            }
        })
        .unwrap_or_else(|| workspace_root().join("target"))
}

/// Runs `cargo build --release` for the given FMU crates.
pub fn build(fmus: &[FmuCrate]) -> Result<(), PackError> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(workspace_root())
        .args(["build", "--release"]);
    for f in fmus {
        cmd.args(["-p", f.package]);
    }
    let status = cmd
        .status()
        .map_err(|e| PackError::Build(format!("cannot run cargo: {e}")))?;
    if !status.success() {
        return Err(PackError::Build(format!(
            "cargo build exited with {status}"
        )));
    }
    Ok(())
}

fn read(path: &Path) -> Result<Vec<u8>, PackError> {
    fs::read(path).map_err(|e| PackError::Io(path.to_path_buf(), e))
}

/// Checks that the XML declares the given modelIdentifier for FMI 2.0; returns its GUID.
fn check_model_description(path: &Path, xml: &str, id: &str) -> Result<String, PackError> {
    use quick_xml::events::Event;
    let bad = |m: String| PackError::ModelDescription(path.to_path_buf(), m);
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut guid = None;
    let mut identifiers = Vec::new();
    loop {
        match reader.read_event() {
            Ok(Event::Start(e) | Event::Empty(e)) => {
                let name = e.name();
                for a in e.attributes().flatten() {
                    let value = a
                        .normalized_value(quick_xml::XmlVersion::Explicit1_0)
                        .map(|v| v.into_owned())
                        .unwrap_or_default();
                    let key: &str = a.key.as_ref();
                    let element: &str = name.as_ref();
                    match (element, key) {
                        ("fmiModelDescription", "fmiVersion") if value != "2.0" => {
                            return Err(bad(format!("fmiVersion is {value}, not 2.0")));
                        }
                        ("fmiModelDescription", "guid") => guid = Some(value),
                        ("CoSimulation" | "ModelExchange", "modelIdentifier") => {
                            identifiers.push(value)
                        }
                        _ => {}
                    }
                }
            }
            Ok(Event::Eof) => break,
            Err(e) => return Err(bad(format!("not well-formed XML: {e}"))),
            _ => {}
        }
    }
    if identifiers.is_empty() || identifiers.iter().any(|i| i != id) {
        return Err(bad(format!(
            "modelIdentifier(s) {identifiers:?} do not match the library name {id}"
        )));
    }
    guid.ok_or_else(|| bad("no guid attribute".into()))
}

fn attribute(a: quick_xml::events::attributes::Attribute<'_>) -> (String, String) {
    let key: &str = a.key.as_ref();
    let value = a
        .normalized_value(quick_xml::XmlVersion::Explicit1_0)
        .map(|v| v.into_owned())
        .unwrap_or_default();
    (key.to_string(), value)
}

/// The documentation page: the variable table from the XML and the crate README as text.
pub fn documentation_html(id: &str, xml: &str, readme: &str) -> String {
    use quick_xml::events::Event;
    let esc = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
            .replace('"', "&quot;")
    };
    let mut rows = String::new();
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut current: Vec<(String, String)> = Vec::new();
    loop {
        match reader.read_event() {
            Ok(Event::Start(e)) if AsRef::<str>::as_ref(&e.name()) == "ScalarVariable" => {
                current = e.attributes().flatten().map(attribute).collect();
            }
            Ok(Event::Empty(e))
                if matches!(
                    AsRef::<str>::as_ref(&e.name()),
                    "Real" | "Integer" | "Boolean"
                ) && !current.is_empty() =>
            {
                let ty = AsRef::<str>::as_ref(&e.name()).to_string();
                let mut attrs = current.clone();
                attrs.extend(e.attributes().flatten().map(attribute));
                let get = |k: &str| {
                    attrs
                        .iter()
                        .find(|(n, _)| n == k)
                        .map(|(_, v)| esc(v))
                        .unwrap_or_default()
                };
                rows.push_str(&format!(
                    "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{ty}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                    get("name"),
                    get("causality"),
                    get("variability"),
                    get("start"),
                    get("unit"),
                    get("description")
                ));
                current.clear();
            }
            Ok(Event::Eof) | Err(_) => break,
            _ => {}
        }
    }
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{id}</title>\
         <style>body{{font-family:sans-serif;max-width:60em;margin:auto}}table{{border-collapse:collapse}}\
         td,th{{border:1px solid #ccc;padding:2px 6px}}pre{{white-space:pre-wrap}}</style></head><body>\n\
         <h1>{id}</h1>\n<h2>Variables</h2>\n<table>\n<tr><th>name</th><th>causality</th><th>variability</th>\
         <th>type</th><th>start</th><th>unit</th><th>description</th></tr>\n{rows}</table>\n\
         <h2>Model</h2>\n<pre>{}</pre>\n</body></html>\n",
        esc(readme)
    )
}

/// Writes `<out_dir>/<id>.fmu` from the built library, the committed XML and the README.
pub fn pack(fmu: &FmuCrate, out_dir: &Path) -> Result<PathBuf, PackError> {
    let root = workspace_root();
    let id = fmu.model_identifier;
    let xml_path = root.join("modelDescription").join(format!("{id}.xml"));
    let xml_bytes = read(&xml_path)?;
    let xml = String::from_utf8(xml_bytes.clone())
        .map_err(|e| PackError::ModelDescription(xml_path.clone(), format!("not UTF-8: {e}")))?;
    check_model_description(&xml_path, &xml, id)?;
    let lib_path = target_dir().join("release").join(format!("lib{id}.so"));
    let lib = read(&lib_path)?;
    let readme_path = root.join(fmu.package).join("README.md");
    let readme = fs::read_to_string(&readme_path).unwrap_or_default();
    let html = documentation_html(id, &xml, &readme);

    fs::create_dir_all(out_dir).map_err(|e| PackError::Io(out_dir.to_path_buf(), e))?;
    let final_path = out_dir.join(format!("{id}.fmu"));
    let tmp_path = out_dir.join(format!(".{id}.fmu.tmp"));
    let zip_err = |e: zip::result::ZipError| PackError::Zip(tmp_path.clone(), e.to_string());
    let io_err = |e: std::io::Error| PackError::Io(tmp_path.clone(), e);
    let file = fs::File::create(&tmp_path).map_err(io_err)?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), &xml_bytes),
        (format!("binaries/linux64/{id}.so"), &lib),
        ("documentation/index.html".into(), html.as_bytes()),
    ];
    for (name, data) in entries {
        zip.start_file(name, options).map_err(zip_err)?;
        zip.write_all(data).map_err(io_err)?;
    }
    zip.finish().map_err(zip_err)?;
    fs::rename(&tmp_path, &final_path).map_err(|e| PackError::Io(final_path.clone(), e))?;
    Ok(final_path)
}

/// Builds and packs the given FMUs into `out_dir`.
pub fn build_and_pack(fmus: &[FmuCrate], out_dir: &Path) -> Result<Vec<PathBuf>, PackError> {
    build(fmus)?;
    fmus.iter().map(|f| pack(f, out_dir)).collect()
}

/// Builds and packs every FMU of the workspace into `out_dir`.
pub fn build_and_pack_all(out_dir: &Path) -> Result<Vec<PathBuf>, PackError> {
    build_and_pack(FMUS, out_dir)
}
