//! Packs the project's FMUs: builds the cdylib crates (portable: glibc 2.17, stripped, see
//! [`FMU_TARGET`]) and writes
//! `<modelIdentifier>.fmu` archives with the FMI 2.0 layout:
//!
//! ```text
//! modelDescription.xml                 the committed modelDescription/<id>.xml
//! binaries/linux64/<id>.so             the cdylib, renamed to the modelIdentifier
//! documentation/index.html             variable table and the crate's README
//! ```
//!
//! Archives are written to a temporary file and renamed into place, so a failed run never
//! leaves a half-written .fmu behind. Beside them, `cross-check/` holds each FMU in the FMI
//! cross-check layout with a reference run ([`cross_check`]).

use std::fmt;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

pub mod cross_check;

pub use cross_check::CrossCheck;

/// One FMU of the workspace.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FmuCrate {
    /// The modelIdentifier (also the cdylib's lib name).
    pub model_identifier: &'static str,
    /// The Cargo package that builds it.
    pub package: &'static str,
    /// Its FMI cross-check experiment ([`cross_check`]).
    pub cross_check: CrossCheck,
}

/// The FMUs this workspace builds.
pub const FMUS: &[FmuCrate] = &[
    FmuCrate {
        model_identifier: "it2flc_controller",
        package: "fmu-controller",
        cross_check: CrossCheck {
            inputs: &[
                "q_ref_1", "q_ref_2", "q_ref_3", "qd_ref_1", "qd_ref_2", "qd_ref_3", "q_1", "q_2",
                "q_3", "qd_1", "qd_2", "qd_3",
            ],
            // The measured joints ramp through their references at constant rates (the errors
            // go from +0.2, +0.1, +0.05 rad to their negatives): the controller's input range
            // swept through saturation, the linear zone and the sign change, with integral
            // action.
            input_rows: &[
                (
                    0.0,
                    &[
                        0.3, 0.3, 0.3, 0.0, 0.0, 0.0, 0.1, 0.2, 0.25, 0.1, 0.05, 0.025,
                    ],
                ),
                (
                    4.0,
                    &[
                        0.3, 0.3, 0.3, 0.0, 0.0, 0.0, 0.5, 0.4, 0.35, 0.1, 0.05, 0.025,
                    ],
                ),
            ],
            recorded: &["tau_1", "tau_2", "tau_3", "U_1", "U_2", "U_3"],
            output_interval: 0.01,
            description: "The PID-type interval type-2 fuzzy controller (default gains, the \
                          paper's min-f1 solution) on three joints whose angles ramp through \
                          their references.",
        },
    },
    FmuCrate {
        model_identifier: "delta_robot",
        package: "fmu-plant",
        cross_check: CrossCheck {
            inputs: &["tau_1", "tau_2", "tau_3"],
            // Less than gravity needs: the robot falls, unevenly, so that x and y move too.
            input_rows: &[(0.0, &[2.0, 0.0, -2.0]), (4.0, &[2.0, 0.0, -2.0])],
            recorded: &["q_1", "q_2", "q_3", "qd_1", "qd_2", "qd_3", "x", "y", "z"],
            output_interval: 0.01,
            description: "The Delta robot under small constant torques (2, 0, -2 N m, less than \
                          gravity needs): from rest at the trajectory start it falls unevenly; \
                          two arms come to rest on their end stops, the third settles where its \
                          torque balances gravity.",
        },
    },
    FmuCrate {
        model_identifier: "delta_trajectory",
        package: "fmu-trajectory",
        cross_check: CrossCheck {
            inputs: &[],
            input_rows: &[],
            recorded: &[
                "q_ref_1", "q_ref_2", "q_ref_3", "qd_ref_1", "qd_ref_2", "qd_ref_3", "x_ref",
                "y_ref", "z_ref",
            ],
            output_interval: 0.01,
            description: "The reference trajectory of the paper (a circle of 0.1 m radius with \
                          a vertical oscillation) and its joint-space image.",
        },
    },
];

/// The cross-check folder under an FMU output folder (see [`cross_check`]).
pub fn cross_check_dir(out_dir: &Path) -> PathBuf {
    out_dir.join("cross-check")
}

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
    /// The cross-check reference run of an FMU failed.
    CrossCheck(String, String),
}

impl fmt::Display for PackError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PackError::Build(m) => write!(f, "building the FMU libraries failed: {m}"),
            PackError::Io(p, e) => write!(f, "{}: {e}", p.display()),
            PackError::Zip(p, e) => write!(f, "{}: cannot write the archive: {e}", p.display()),
            PackError::ModelDescription(p, e) => write!(f, "{}: {e}", p.display()),
            PackError::CrossCheck(id, e) => {
                write!(f, "{id}: the cross-check reference run failed: {e}")
            }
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

/// The target the FMU libraries are built for: x86_64 Linux with glibc 2.17 symbols at most
/// (the manylinux2014 level: CentOS 7, RHEL 7, Ubuntu 14.04 and every later host load them).
/// cargo-zigbuild links against zig's glibc 2.17 stubs for this target name.
pub const FMU_TARGET: &str = "x86_64-unknown-linux-gnu.2.17";

/// The Cargo profile of the packed libraries (workspace Cargo.toml): release without debug
/// info, symbols stripped.
pub const FMU_PROFILE: &str = "fmu";

/// The highest glibc symbol version a packed library may need (see [`FMU_TARGET`]).
pub const MAX_GLIBC: (u32, u32) = (2, 17);

/// Where the built library `lib<id>.so` of an FMU is.
pub fn built_library(model_identifier: &str) -> PathBuf {
    target_dir()
        .join("x86_64-unknown-linux-gnu")
        .join(FMU_PROFILE)
        .join(format!("lib{model_identifier}.so"))
}

/// Finds `cargo-zigbuild`: `$CARGO_ZIGBUILD`, then `PATH`, then the project's virtualenv
/// `.venv/bin` (where `scripts/setup.sh` installs it with zig, both from PyPI).
fn find_zigbuild() -> Result<PathBuf, PackError> {
    if let Some(p) = std::env::var_os("CARGO_ZIGBUILD") {
        return Ok(PathBuf::from(p));
    }
    let on_path = std::env::var_os("PATH")
        .map(|p| std::env::split_paths(&p).collect::<Vec<_>>())
        .unwrap_or_default()
        .into_iter()
        .map(|d| d.join("cargo-zigbuild"));
    let venv = workspace_root()
        .join(".venv")
        .join("bin")
        .join("cargo-zigbuild");
    on_path
        .chain(std::iter::once(venv))
        .find(|p| p.is_file())
        .ok_or_else(|| {
            PackError::Build(
                "cargo-zigbuild not found (it builds the FMU libraries against glibc 2.17 so \
                 that they load on older Linux hosts); run scripts/setup.sh, or `pip install \
                 cargo-zigbuild ziglang` and put it on PATH"
                    .into(),
            )
        })
}

/// The Cargo package of the FIS FMU library (one binary for every `.fis` file, crate
/// `fmu-fis`).
pub const FIS_PACKAGE: &str = "fmu-fis";

/// Where the portable FIS FMU library is after [`build_fis`] (or [`build_and_pack_all`]):
/// `<target>/x86_64-unknown-linux-gnu/fmu/libfmu_fis.so`. This is the `binary` argument of
/// `fmu_fis::write_fmu`, which packs it as `binaries/linux64/fis_controller.so`.
pub fn fis_library() -> PathBuf {
    built_library("fmu_fis")
}

/// The example FIS FMUs [`build_and_pack_all`] writes: (file under the workspace root, FMU
/// name, pid-type mode). `fis_paper_it2.fmu` is the paper's core in the PID-type structure (a
/// drop-in for `it2flc_controller`); the others are the type-1 examples in plain mode.
pub const FIS_EXAMPLES: &[(&str, &str, bool)] = &[
    ("examples/fis/paper_it2.fis", "fis_paper_it2", true),
    ("examples/fis/type1/tipper.fis", "fis_tipper", false),
    (
        "examples/fis/type1/mamdani_prod_sum.fis",
        "fis_mamdani_prod_sum",
        false,
    ),
    (
        "examples/fis/type1/mamdani_shapes.fis",
        "fis_mamdani_shapes",
        false,
    ),
    (
        "examples/fis/type1/sugeno_linear.fis",
        "fis_sugeno_linear",
        false,
    ),
    (
        "examples/fis/type1/sugeno_wtsum.fis",
        "fis_sugeno_wtsum",
        false,
    ),
];

/// Builds the FIS FMU library ([`fis_library`]) the portable way, as the other FMUs.
pub fn build_fis() -> Result<PathBuf, PackError> {
    build_packages(&[FIS_PACKAGE])?;
    Ok(fis_library())
}

/// Writes the [`FIS_EXAMPLES`] into `out_dir` from the built [`fis_library`]; returns their
/// paths.
pub fn pack_fis_examples(out_dir: &Path) -> Result<Vec<PathBuf>, PackError> {
    fs::create_dir_all(out_dir).map_err(|e| PackError::Io(out_dir.to_path_buf(), e))?;
    let lib = fis_library();
    let mut paths = Vec::new();
    for (file, name, pid_type) in FIS_EXAMPLES {
        let path = workspace_root().join(file);
        let text = fs::read_to_string(&path).map_err(|e| PackError::Io(path.clone(), e))?;
        let out = out_dir.join(format!("{name}.fmu"));
        let options = fmu_fis::Options {
            pid_type: *pid_type,
        };
        fmu_fis::write_fmu(&text, &options, &lib, &out)
            .map_err(|e| PackError::ModelDescription(path.clone(), e.to_string()))?;
        paths.push(out);
    }
    Ok(paths)
}

/// Builds the given FMU crates with `cargo zigbuild --profile fmu --target` [`FMU_TARGET`].
pub fn build(fmus: &[FmuCrate]) -> Result<(), PackError> {
    let packages: Vec<&str> = fmus.iter().map(|f| f.package).collect();
    build_packages(&packages)
}

/// Builds the given Cargo packages as [`build`] does.
fn build_packages(packages: &[&str]) -> Result<(), PackError> {
    let zigbuild = find_zigbuild()?;
    let mut cmd = Command::new(&zigbuild);
    // zig comes from the same place as cargo-zigbuild (`python -m ziglang` in the virtualenv):
    // its folder goes first on PATH.
    if let Some(dir) = zigbuild.parent() {
        let mut paths = vec![dir.to_path_buf()];
        if let Some(p) = std::env::var_os("PATH") {
            paths.extend(std::env::split_paths(&p));
        }
        if let Ok(joined) = std::env::join_paths(paths) {
            cmd.env("PATH", joined);
        }
    }
    cmd.current_dir(workspace_root()).args([
        "zigbuild",
        "--profile",
        FMU_PROFILE,
        "--target",
        FMU_TARGET,
    ]);
    for p in packages {
        cmd.args(["-p", p]);
    }
    let status = cmd
        .status()
        .map_err(|e| PackError::Build(format!("cannot run {}: {e}", zigbuild.display())))?;
    if !status.success() {
        return Err(PackError::Build(format!(
            "cargo zigbuild exited with {status}"
        )));
    }
    Ok(())
}

fn read(path: &Path) -> Result<Vec<u8>, PackError> {
    fs::read(path).map_err(|e| PackError::Io(path.to_path_buf(), e))
}

/// What the packer reads from a modelDescription.xml.
#[derive(Clone, Debug, PartialEq)]
pub struct DescriptionSummary {
    /// The GUID.
    pub guid: String,
    /// The DefaultExperiment.
    pub experiment: cross_check::Experiment,
    /// `"cs"` and/or `"me"`: the interfaces it declares (cross-check folder names).
    pub interfaces: Vec<&'static str>,
}

/// Checks that the XML declares the given modelIdentifier for FMI 2.0 and a complete
/// DefaultExperiment; returns its summary.
fn check_model_description(
    path: &Path,
    xml: &str,
    id: &str,
) -> Result<DescriptionSummary, PackError> {
    use quick_xml::events::Event;
    let bad = |m: String| PackError::ModelDescription(path.to_path_buf(), m);
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut guid = None;
    let mut identifiers = Vec::new();
    let mut interfaces = Vec::new();
    let (mut start, mut stop, mut step) = (None, None, None);
    loop {
        match reader.read_event() {
            Ok(Event::Start(e) | Event::Empty(e)) => {
                let name = e.name();
                let element: &str = name.as_ref();
                match element {
                    "CoSimulation" => interfaces.push("cs"),
                    "ModelExchange" => interfaces.push("me"),
                    _ => {}
                }
                for a in e.attributes().flatten() {
                    let (key, value) = attribute(a);
                    let number = || {
                        value
                            .parse::<f64>()
                            .map_err(|_| bad(format!("DefaultExperiment {key}=\"{value}\"")))
                    };
                    match (element, key.as_str()) {
                        ("fmiModelDescription", "fmiVersion") if value != "2.0" => {
                            return Err(bad(format!("fmiVersion is {value}, not 2.0")));
                        }
                        ("fmiModelDescription", "guid") => guid = Some(value),
                        ("CoSimulation" | "ModelExchange", "modelIdentifier") => {
                            identifiers.push(value)
                        }
                        ("DefaultExperiment", "startTime") => start = Some(number()?),
                        ("DefaultExperiment", "stopTime") => stop = Some(number()?),
                        ("DefaultExperiment", "stepSize") => step = Some(number()?),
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
    let (Some(start), Some(stop), Some(step)) = (start, stop, step) else {
        return Err(bad(
            "no complete DefaultExperiment (startTime, stopTime, stepSize)".into(),
        ));
    };
    if !(start.is_finite() && stop > start && step > 0.0 && step <= stop - start) {
        return Err(bad(format!(
            "DefaultExperiment start {start}, stop {stop}, step {step} is not a valid experiment"
        )));
    }
    Ok(DescriptionSummary {
        guid: guid.ok_or_else(|| bad("no guid attribute".into()))?,
        experiment: cross_check::Experiment { start, stop, step },
        interfaces,
    })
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
pub fn pack(fmu: &FmuCrate, out_dir: &Path) -> Result<(PathBuf, DescriptionSummary), PackError> {
    let root = workspace_root();
    let id = fmu.model_identifier;
    let xml_path = root.join("modelDescription").join(format!("{id}.xml"));
    let xml_bytes = read(&xml_path)?;
    let xml = String::from_utf8(xml_bytes.clone())
        .map_err(|e| PackError::ModelDescription(xml_path.clone(), format!("not UTF-8: {e}")))?;
    let summary = check_model_description(&xml_path, &xml, id)?;
    let lib_path = built_library(id);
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
    Ok((final_path, summary))
}

/// Builds and packs the given FMUs into `out_dir`, and writes their cross-check folders under
/// [`cross_check_dir`]`(out_dir)`. Returns the paths of the .fmu archives.
pub fn build_and_pack(fmus: &[FmuCrate], out_dir: &Path) -> Result<Vec<PathBuf>, PackError> {
    build(fmus)?;
    let packed = fmus
        .iter()
        .map(|f| pack(f, out_dir))
        .collect::<Result<Vec<_>, _>>()?;
    for (fmu, (path, summary)) in fmus.iter().zip(&packed) {
        cross_check::write(
            fmu,
            path,
            summary.experiment,
            &summary.interfaces,
            &cross_check_dir(out_dir),
        )?;
    }
    Ok(packed.into_iter().map(|(p, _)| p).collect())
}

/// The test-only FMUs (modelIdentifier, crate): packed only on request
/// (`fmu-pack --only events`, [`build_and_pack_one`]), never with the project's FMUs.
pub const TEST_FMUS: &[(&str, &str)] = &[("faulty", "fmu-faulty"), ("events", "fmu-events")];

/// Builds and packs one FMU crate that is not in [`FMUS`] (a test-only FMU such as
/// `fmu-faulty`) into `out_dir`, without a cross-check folder. Returns the .fmu path.
pub fn build_and_pack_one(
    model_identifier: &'static str,
    package: &'static str,
    out_dir: &Path,
) -> Result<PathBuf, PackError> {
    let fmu = FmuCrate {
        model_identifier,
        package,
        cross_check: CrossCheck {
            inputs: &[],
            input_rows: &[],
            recorded: &[],
            output_interval: 0.0,
            description: "",
        },
    };
    build(&[fmu])?;
    pack(&fmu, out_dir).map(|(path, _)| path)
}

/// Builds and packs every FMU of the workspace into `out_dir`: the [`FMUS`], then the FIS FMU
/// library ([`fis_library`]) and the [`FIS_EXAMPLES`] made from it.
pub fn build_and_pack_all(out_dir: &Path) -> Result<Vec<PathBuf>, PackError> {
    let mut paths = build_and_pack(FMUS, out_dir)?;
    build_fis()?;
    paths.extend(pack_fis_examples(out_dir)?);
    Ok(paths)
}
