//! SSP 1.0 (System Structure and Parameterization) export and import of a [`SystemConfig`].
//!
//! An exported `.ssp` is a zip archive with `SystemStructure.ssd` at its root and the FMUs under
//! `resources/`. The SSD holds one `ssd:Component` per FMU (in the system's order, which is the
//! Gauss-Seidel order) with its `ssd:Connectors` (every variable used by a connection, a
//! parameter value or the record list when it is an output), its parameter values inline
//! (`ssd:ParameterBindings` with an `ssv:ParameterSet`), the `ssd:Connections`, the `ssd:Units`
//! the connectors use (from the FMUs' `UnitDefinitions`), and an `ssd:DefaultExperiment` with
//! the start and stop time and the communication step in the annotation libcosim reads
//! (`com.opensimulationplatform`: `osp:Algorithm/osp:FixedStepAlgorithm baseStepSize`).
//!
//! What SSP has no place for goes into an annotation of this crate ([`COSIM_ANNOTATION`]),
//! which other tools ignore: the master algorithm, the recorded columns, which FMUs are sampled,
//! and the connections to parameters.
//!
//! Connections to parameters (`trajectory.q_ref_i -> plant.q0_i`, applied in Initialization
//! Mode by this master) are not SSP connections: libcosim accepts only inputs as connection
//! targets, and a master that sets a connected parameter at every step would set a fixed
//! parameter after initialization. They are exported as parameter values instead: the source's
//! value at the start time, computed by initializing the system once (the value this master's
//! Initialization Mode passes on), so every tool starts the FMU from the same state. The
//! connection itself is kept in the annotation, and an import restores it, so this master reads
//! its own files back with the connection (the parameter value is then overridden in
//! Initialization Mode, as for a TOML system).
//!
//! Import reads an `.ssp` (unpacked into a cache directory keyed by the archive's content) or a
//! bare `.ssd` whose sources are relative to it. Components, connectors and parameters are
//! checked against the FMUs' model descriptions, connections against the declared components
//! and connectors; errors name the file and the element. What the master does not use
//! (geometry, graphical elements, signal dictionaries' metadata, units, annotations of other
//! tools) is ignored. The model itself is described in `docs/model.md`.

use std::collections::{BTreeMap, HashMap};
use std::io::{Cursor, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use quick_xml::NsReader;
use quick_xml::events::{BytesStart, Event};
use quick_xml::name::ResolveResult;

use crate::error::{Error, Result};
use crate::output::write_atomic;
use crate::runner::{Runner, StepControl, System};
use crate::system::{Algorithm, ConnectionConfig, FmuConfig, Origin, RecordConfig, SystemConfig};

/// The system structure description's name inside an `.ssp`.
pub const SSD_FILE: &str = "SystemStructure.ssd";
/// SSP 1.0 SystemStructureDescription namespace.
pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
/// SSP 1.0 SystemStructureCommon namespace.
pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
/// SSP 1.0 SystemStructureParameterValues namespace.
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// The Open Simulation Platform's SSP annotations (libcosim).
pub const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";
/// The annotation type libcosim reads the algorithm and base step size from.
pub const OSP_ANNOTATION: &str = "com.opensimulationplatform";
/// This crate's annotation namespace.
pub const NS_COSIM: &str = "urn:it2flc-delta:cosim:ssp:1";
/// This crate's annotation type (master algorithm, record list, sampled FMUs, connections to
/// parameters).
pub const COSIM_ANNOTATION: &str = "org.it2flc-delta.cosim";
/// The MIME type of an FMU component.
pub const FMU_MIME: &str = "application/x-fmu-sharedlibrary";
const PARAMETER_SET_MIME: &str = "application/x-ssp-parameter-set";
/// The name of every component's exported `ssv:ParameterSet`: one name for the whole system,
/// since ecos merges the sets of all components by name (`init("initialValues")`) and libcosim
/// applies each component's first set by default.
pub const PARAMETER_SET_NAME: &str = "initialValues";

// ---------------------------------------------------------------------------------------------
// A small XML tree (namespaces resolved).

/// An XML element with its namespace resolved.
#[derive(Debug, Default)]
struct Node {
    ns: Option<String>,
    name: String,
    attrs: Vec<(String, String)>,
    children: Vec<Node>,
}

impl Node {
    fn is(&self, ns: &str, name: &str) -> bool {
        self.ns.as_deref() == Some(ns) && self.name == name
    }

    fn attr(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    fn child(&self, ns: &str, name: &str) -> Option<&Node> {
        self.children.iter().find(|c| c.is(ns, name))
    }

    fn children<'a>(&'a self, ns: &'a str, name: &'a str) -> impl Iterator<Item = &'a Node> {
        self.children.iter().filter(move |c| c.is(ns, name))
    }

    /// `prefix:name` for messages.
    fn label(&self) -> String {
        let prefix = match self.ns.as_deref() {
            Some(NS_SSD) => "ssd:",
            Some(NS_SSC) => "ssc:",
            Some(NS_SSV) => "ssv:",
            Some(NS_OSP) => "osp:",
            _ => "",
        };
        format!("{prefix}{}", self.name)
    }
}

fn xml_error(label: &str, what: impl std::fmt::Display, pos: u64) -> Error {
    Error::config(
        label,
        format!("not well-formed XML near byte {pos}: {what}"),
    )
}

fn element(pos: u64, res: ResolveResult<'_>, e: &BytesStart<'_>, label: &str) -> Result<Node> {
    let ns = match res {
        ResolveResult::Bound(ns) => Some(ns.as_ref().to_string()),
        ResolveResult::Unbound => None,
        ResolveResult::Unknown(p) => {
            return Err(xml_error(
                label,
                format!("unknown namespace prefix \"{p}\""),
                pos,
            ));
        }
    };
    let name = e.local_name().as_ref().to_string();
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| xml_error(label, err, pos))?;
        if a.key.as_namespace_binding().is_some() {
            continue;
        }
        let key = match a.key.prefix() {
            None => a.key.local_name().as_ref().to_string(),
            Some(_) => a.key.as_ref().to_string(),
        };
        let value = a
            .normalized_value(quick_xml::XmlVersion::Implicit1_0)
            .map_err(|err| xml_error(label, err, pos))?
            .into_owned();
        attrs.push((key, value));
    }
    Ok(Node {
        ns,
        name,
        attrs,
        children: Vec::new(),
    })
}

/// Parses `text` (from the file `label`) into its root element.
fn parse_xml(text: &str, label: &str) -> Result<Node> {
    let mut reader = NsReader::from_reader(text.as_bytes());
    let mut stack: Vec<Node> = Vec::new();
    let mut root: Option<Node> = None;
    loop {
        let pos = reader.buffer_position();
        let (res, ev) = reader
            .read_resolved_event()
            .map_err(|e| xml_error(label, e, pos))?;
        match ev {
            Event::Start(e) => {
                let node = element(pos, res, &e, label)?;
                stack.push(node);
            }
            Event::Empty(e) => {
                let node = element(pos, res, &e, label)?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(node),
                    None if root.is_none() => root = Some(node),
                    None => return Err(xml_error(label, "more than one root element", pos)),
                }
            }
            Event::End(_) => {
                let node = stack
                    .pop()
                    .ok_or_else(|| xml_error(label, "unbalanced end tag", pos))?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(node),
                    None if root.is_none() => root = Some(node),
                    None => return Err(xml_error(label, "more than one root element", pos)),
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if !stack.is_empty() {
        return Err(xml_error(
            label,
            "unexpected end of file",
            reader.buffer_position(),
        ));
    }
    root.ok_or_else(|| xml_error(label, "no root element", 0))
}

// ---------------------------------------------------------------------------------------------
// What an FMU's modelDescription.xml says about its variables and units.

/// The type element of an FMI 2.0 scalar variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum MdType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

#[derive(Clone, Debug)]
struct MdVar {
    causality: String,
    ty: MdType,
    unit: Option<String>,
}

/// Variables and unit definitions of one FMU.
#[derive(Debug, Default)]
struct ModelInfo {
    vars: HashMap<String, MdVar>,
    /// Unit name -> the `BaseUnit` attributes (absent when the unit has no `BaseUnit`).
    units: HashMap<String, Option<Vec<(String, String)>>>,
}

fn read_zip_entry(path: &Path, bytes: &[u8], entry: &str) -> Result<Vec<u8>> {
    let fail = |m: String| Error::Fmu {
        path: path.to_path_buf(),
        message: m,
    };
    if crate::unpack::archive_is_readable(path) {
        crate::unpack::check_unpacked_size(path, crate::unpack::MAX_UNPACKED_BYTES)
            .map_err(|e| fail(format!("refused: {e}")))?;
    }
    let mut archive = zip::ZipArchive::new(Cursor::new(bytes))
        .map_err(|e| fail(format!("not a readable zip archive: {e}")))?;
    let mut file = archive
        .by_name(entry)
        .map_err(|e| fail(format!("no {entry} in the archive: {e}")))?;
    let mut out = Vec::new();
    file.read_to_end(&mut out)
        .map_err(|e| fail(format!("cannot read {entry}: {e}")))?;
    Ok(out)
}

/// The unit the modelDescription.xml of the FMU at `path` declares for its variable `name`
/// (on the variable or through its declared type), if it can be read and declares one.
pub fn variable_unit(path: &Path, name: &str) -> Option<String> {
    read_model_info(path).ok()?.vars.get(name)?.unit.clone()
}

/// Reads the variables and units of the FMU at `path`.
fn read_model_info(path: &Path) -> Result<ModelInfo> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let md = read_zip_entry(path, &bytes, "modelDescription.xml")?;
    let text = String::from_utf8(md).map_err(|_| Error::Fmu {
        path: path.to_path_buf(),
        message: "modelDescription.xml is not UTF-8".into(),
    })?;
    let label = format!("{}: modelDescription.xml", path.display());
    let root = parse_xml(&text, &label)?;
    let fmi = |name: &str| root.children.iter().find(move |c| c.name == name);
    let mut info = ModelInfo::default();
    if let Some(defs) = fmi("UnitDefinitions") {
        for u in defs.children.iter().filter(|c| c.name == "Unit") {
            let Some(name) = u.attr("name") else { continue };
            let base = u
                .children
                .iter()
                .find(|c| c.name == "BaseUnit")
                .map(|b| b.attrs.clone());
            info.units.insert(name.to_string(), base);
        }
    }
    let mut declared_units: HashMap<String, String> = HashMap::new();
    if let Some(types) = fmi("TypeDefinitions") {
        for t in types.children.iter().filter(|c| c.name == "SimpleType") {
            if let (Some(name), Some(unit)) = (
                t.attr("name"),
                t.children
                    .iter()
                    .find(|c| c.name == "Real")
                    .and_then(|r| r.attr("unit")),
            ) {
                declared_units.insert(name.to_string(), unit.to_string());
            }
        }
    }
    let vars = fmi("ModelVariables").ok_or_else(|| Error::Fmu {
        path: path.to_path_buf(),
        message: "modelDescription.xml has no ModelVariables".into(),
    })?;
    for v in vars.children.iter().filter(|c| c.name == "ScalarVariable") {
        let Some(name) = v.attr("name") else { continue };
        let Some((ty, elem)) = v.children.iter().find_map(|c| {
            let ty = match c.name.as_str() {
                "Real" => MdType::Real,
                "Integer" => MdType::Integer,
                "Boolean" => MdType::Boolean,
                "String" => MdType::String,
                "Enumeration" => MdType::Enumeration,
                _ => return None,
            };
            Some((ty, c))
        }) else {
            continue;
        };
        let unit = if ty == MdType::Real {
            elem.attr("unit").map(str::to_string).or_else(|| {
                elem.attr("declaredType")
                    .and_then(|t| declared_units.get(t).cloned())
            })
        } else {
            None
        };
        info.vars.insert(
            name.to_string(),
            MdVar {
                causality: v.attr("causality").unwrap_or("local").to_string(),
                ty,
                unit,
            },
        );
    }
    Ok(info)
}

// ---------------------------------------------------------------------------------------------
// Export.

/// What [`export`] wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct Exported {
    /// The archive.
    pub path: PathBuf,
    /// Number of components.
    pub components: usize,
    /// Number of SSP connections (connections to parameters not counted).
    pub connections: usize,
    /// Connections to parameters written as parameter values: (destination, source, value).
    pub parameter_values: Vec<(String, String, f64)>,
}

/// A connector of a component being exported.
struct Connector {
    name: String,
    kind: &'static str,
    ty: MdType,
    unit: Option<String>,
}

fn split_var<'a>(label: &str, what: &str, text: &'a str) -> Result<(&'a str, &'a str)> {
    text.split_once('.').ok_or_else(|| {
        Error::config(
            label,
            format!("{what} \"{text}\" is not of the form fmu.variable"),
        )
    })
}

/// `x` as an `xs:double` that reads back to the same bits.
fn xml_f64(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x == f64::INFINITY {
        "INF".into()
    } else if x == f64::NEG_INFINITY {
        "-INF".into()
    } else {
        format!("{x:?}")
    }
}

fn esc(s: &str) -> std::borrow::Cow<'_, str> {
    quick_xml::escape::escape(s)
}

/// The sources' values at the start time, as this master's Initialization Mode passes them on:
/// the system initialized once (every FMU unsampled, so that row 0 holds the values at t0).
fn initial_values(config: &SystemConfig, sources: &[String]) -> Result<Vec<f64>> {
    let mut probe = config.clone();
    probe.record = sources
        .iter()
        .map(|s| RecordConfig {
            var: s.clone(),
            column: Some(s.clone()),
        })
        .collect();
    for f in &mut probe.fmu {
        f.sampled = false;
    }
    probe.stop_time = probe.start_time + probe.step;
    let system = Arc::new(System::new(probe)?);
    let mut runner = Runner::new(system)?;
    let run = runner.run(&[], &mut |_, _| StepControl::Stop);
    if let Some(e) = run.error {
        return Err(e);
    }
    if run.n_rows() == 0 {
        return Err(Error::config(
            &config.origin.label,
            "the system produced no row at the start time",
        ));
    }
    Ok(run.row(0)[1..].to_vec())
}

/// Writes `config` as an SSP 1.0 archive at `out` (atomically): `SystemStructure.ssd` and the
/// FMUs under `resources/`. Connections to parameters become parameter values (see the module
/// documentation).
pub fn export(config: &SystemConfig, out: &Path) -> Result<Exported> {
    let label = config.origin.label.clone();
    let bad = |m: String| Error::config(&label, m);
    let infos: Vec<ModelInfo> = config
        .fmu
        .iter()
        .map(|f| read_model_info(&config.fmu_path(f)))
        .collect::<Result<_>>()?;
    let index_of = |name: &str| config.fmu.iter().position(|f| f.name == name);
    let lookup = |what: &str, text: &str| -> Result<(usize, String, MdVar)> {
        let (f, v) = split_var(&label, what, text)?;
        let fi =
            index_of(f).ok_or_else(|| bad(format!("{what} \"{text}\": no FMU named \"{f}\"")))?;
        let var = infos[fi].vars.get(v).cloned().ok_or_else(|| {
            bad(format!(
                "{what} \"{text}\": FMU \"{f}\" ({}) has no variable named \"{v}\"",
                config.fmu_path(&config.fmu[fi]).display()
            ))
        })?;
        Ok((fi, v.to_string(), var))
    };

    // Connectors, in order of first use.
    let mut connectors: Vec<Vec<Connector>> = config.fmu.iter().map(|_| Vec::new()).collect();
    let mut add = |fi: usize, name: &str, var: &MdVar, text: &str| -> Result<()> {
        if connectors[fi].iter().any(|c| c.name == name) {
            return Ok(());
        }
        let kind = match var.causality.as_str() {
            "input" => "input",
            "output" => "output",
            "parameter" => "parameter",
            "calculatedParameter" => "calculatedParameter",
            other => {
                return Err(bad(format!(
                    "\"{text}\" is a {other} variable, which has no SSP connector kind"
                )));
            }
        };
        if matches!(var.ty, MdType::String | MdType::Enumeration) {
            return Err(bad(format!(
                "\"{text}\" is of type {:?}, which this master does not exchange",
                var.ty
            )));
        }
        connectors[fi].push(Connector {
            name: name.to_string(),
            kind,
            ty: var.ty,
            unit: var.unit.clone(),
        });
        Ok(())
    };
    let mut ssp_connections = Vec::new();
    let mut parameter_connections = Vec::new();
    for c in &config.connection {
        let (sf, sv, svar) = lookup("connection source", &c.from)?;
        let (df, dv, dvar) = lookup("connection destination", &c.to)?;
        add(sf, &sv, &svar, &c.from)?;
        add(df, &dv, &dvar, &c.to)?;
        if dvar.causality == "parameter" {
            parameter_connections.push(c.clone());
        } else {
            ssp_connections.push((sf, sv, df, dv));
        }
    }
    for (fi, f) in config.fmu.iter().enumerate() {
        for name in f.parameters.keys() {
            let text = format!("{}.{name}", f.name);
            let (_, _, var) = lookup("parameter", &text)?;
            add(fi, name, &var, &text)?;
        }
    }
    for r in &config.record {
        let (fi, v, var) = lookup("recorded variable", &r.var)?;
        if var.causality == "output" {
            add(fi, &v, &var, &r.var)?;
        }
    }

    // Parameter values; connections to parameters as their initial values.
    let mut parameters: Vec<BTreeMap<String, toml::Value>> =
        config.fmu.iter().map(|f| f.parameters.clone()).collect();
    let mut parameter_values = Vec::new();
    if !parameter_connections.is_empty() {
        let sources: Vec<String> = parameter_connections
            .iter()
            .map(|c| c.from.clone())
            .collect();
        let values = initial_values(config, &sources)?;
        for (c, v) in parameter_connections.iter().zip(values) {
            let (df, dv, _) = lookup("connection destination", &c.to)?;
            parameters[df].insert(dv, toml::Value::Float(v));
            parameter_values.push((c.to.clone(), c.from.clone(), v));
        }
    }

    // Units used by the connectors, merged over the FMUs.
    let mut units: BTreeMap<String, Vec<(String, String)>> = BTreeMap::new();
    for (fi, list) in connectors.iter_mut().enumerate() {
        for c in list.iter_mut() {
            let Some(unit) = c.unit.clone() else { continue };
            match infos[fi].units.get(&unit) {
                Some(Some(base)) => {
                    if let Some(prev) = units.get(&unit)
                        && prev != base
                    {
                        return Err(bad(format!(
                            "unit \"{unit}\" is defined differently by two FMUs (FMU \"{}\")",
                            config.fmu[fi].name
                        )));
                    }
                    units.insert(unit, base.clone());
                }
                // A unit without a definition (or without a BaseUnit) cannot be declared in
                // ssd:Units as SSP 1.0 requires: the connector goes without it.
                _ => c.unit = None,
            }
        }
    }

    // Resources: one file per distinct FMU path.
    let mut resources: Vec<(PathBuf, String)> = Vec::new();
    let mut sources = Vec::new();
    for f in &config.fmu {
        let path = config.fmu_path(f);
        if let Some((_, name)) = resources.iter().find(|(p, _)| *p == path) {
            sources.push(name.clone());
            continue;
        }
        let file = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| format!("{}.fmu", f.name));
        let mut name = format!("resources/{file}");
        if resources.iter().any(|(_, n)| *n == name) {
            name = format!("resources/{}-{file}", f.name);
        }
        resources.push((path, name.clone()));
        sources.push(name);
    }

    let system_name = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "system".into());
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(&format!(
        "<ssd:SystemStructureDescription version=\"1.0\" name=\"{}\" generationTool=\"cosim {}\"\n    xmlns:ssd=\"{NS_SSD}\"\n    xmlns:ssc=\"{NS_SSC}\"\n    xmlns:ssv=\"{NS_SSV}\"\n    xmlns:osp=\"{NS_OSP}\"\n    xmlns:cosim=\"{NS_COSIM}\">\n",
        esc(&system_name),
        env!("CARGO_PKG_VERSION")
    ));
    x.push_str(&format!("  <ssd:System name=\"{}\">\n", esc(&system_name)));
    x.push_str("    <ssd:Elements>\n");
    for (fi, f) in config.fmu.iter().enumerate() {
        x.push_str(&format!(
            "      <ssd:Component name=\"{}\" type=\"{FMU_MIME}\" source=\"{}\"{}>\n",
            esc(&f.name),
            esc(&sources[fi]),
            match f.interface {
                None => "",
                Some(crate::system::Interface::CoSimulation) => " implementation=\"CoSimulation\"",
                Some(crate::system::Interface::ModelExchange) =>
                    " implementation=\"ModelExchange\"",
            }
        ));
        if !connectors[fi].is_empty() {
            x.push_str("        <ssd:Connectors>\n");
            for c in &connectors[fi] {
                let ty = match (c.ty, &c.unit) {
                    (MdType::Real, Some(u)) => format!("<ssc:Real unit=\"{}\"/>", esc(u)),
                    (MdType::Real, None) => "<ssc:Real/>".into(),
                    (MdType::Integer, _) => "<ssc:Integer/>".into(),
                    _ => "<ssc:Boolean/>".into(),
                };
                x.push_str(&format!(
                    "          <ssd:Connector name=\"{}\" kind=\"{}\">{ty}</ssd:Connector>\n",
                    esc(&c.name),
                    c.kind
                ));
            }
            x.push_str("        </ssd:Connectors>\n");
        }
        if !parameters[fi].is_empty() {
            x.push_str("        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n");
            x.push_str(&format!(
                "              <ssv:ParameterSet version=\"1.0\" name=\"{PARAMETER_SET_NAME}\">\n                <ssv:Parameters>\n"
            ));
            for (name, value) in &parameters[fi] {
                let text = format!("{}.{name}", f.name);
                let (_, _, var) = lookup("parameter", &text)?;
                let typed = match (var.ty, value) {
                    (MdType::Real, toml::Value::Float(v)) => {
                        format!("<ssv:Real value=\"{}\"/>", xml_f64(*v))
                    }
                    (MdType::Real, toml::Value::Integer(i)) => {
                        format!("<ssv:Real value=\"{}\"/>", xml_f64(*i as f64))
                    }
                    (MdType::Integer, toml::Value::Integer(i)) if i32::try_from(*i).is_ok() => {
                        format!("<ssv:Integer value=\"{i}\"/>")
                    }
                    (MdType::Boolean, toml::Value::Boolean(b)) => {
                        format!("<ssv:Boolean value=\"{b}\"/>")
                    }
                    _ => {
                        return Err(bad(format!(
                            "parameter {text} is of type {:?}; the value {value} does not fit",
                            var.ty
                        )));
                    }
                };
                x.push_str(&format!(
                    "                  <ssv:Parameter name=\"{}\">{typed}</ssv:Parameter>\n",
                    esc(name)
                ));
            }
            x.push_str("                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n");
        }
        let mut ours = String::new();
        if f.sampled {
            ours.push_str(" sampled=\"true\"");
        }
        if let Some(solver) = f.solver {
            ours.push_str(&format!(" solver=\"{}\"", solver.as_str()));
        }
        for (key, value) in [("rtol", f.rtol), ("atol", f.atol), ("h_max", f.h_max)] {
            if let Some(v) = value {
                ours.push_str(&format!(" {key}=\"{}\"", xml_f64(v)));
            }
        }
        if !ours.is_empty() {
            x.push_str(&format!(
                "        <ssd:Annotations>\n          <ssc:Annotation type=\"{COSIM_ANNOTATION}\"><cosim:Component{ours}/></ssc:Annotation>\n        </ssd:Annotations>\n"
            ));
        }
        x.push_str("      </ssd:Component>\n");
    }
    x.push_str("    </ssd:Elements>\n");
    if !ssp_connections.is_empty() {
        x.push_str("    <ssd:Connections>\n");
        for (sf, sv, df, dv) in &ssp_connections {
            x.push_str(&format!(
                "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>\n",
                esc(&config.fmu[*sf].name),
                esc(sv),
                esc(&config.fmu[*df].name),
                esc(dv)
            ));
        }
        x.push_str("    </ssd:Connections>\n");
    }
    x.push_str("  </ssd:System>\n");
    if !units.is_empty() {
        x.push_str("  <ssd:Units>\n");
        for (name, base) in &units {
            let attrs: String = base
                .iter()
                .map(|(k, v)| format!(" {k}=\"{}\"", esc(v)))
                .collect();
            x.push_str(&format!(
                "    <ssc:Unit name=\"{}\"><ssc:BaseUnit{attrs}/></ssc:Unit>\n",
                esc(name)
            ));
        }
        x.push_str("  </ssd:Units>\n");
    }
    x.push_str(&format!(
        "  <ssd:DefaultExperiment startTime=\"{}\" stopTime=\"{}\">\n    <ssd:Annotations>\n      <ssc:Annotation type=\"{OSP_ANNOTATION}\">\n        <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize=\"{}\"/></osp:Algorithm>\n      </ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:DefaultExperiment>\n",
        xml_f64(config.start_time),
        xml_f64(config.stop_time),
        xml_f64(config.step)
    ));
    let algorithm = match config.algorithm {
        Algorithm::GaussSeidel => "gauss-seidel",
        Algorithm::Jacobi => "jacobi",
    };
    x.push_str(&format!(
        "  <ssd:Annotations>\n    <ssc:Annotation type=\"{COSIM_ANNOTATION}\">\n      <cosim:Master algorithm=\"{algorithm}\">\n"
    ));
    for r in &config.record {
        let column = r
            .column
            .as_ref()
            .map(|c| format!(" column=\"{}\"", esc(c)))
            .unwrap_or_default();
        x.push_str(&format!(
            "        <cosim:Record variable=\"{}\"{column}/>\n",
            esc(&r.var)
        ));
    }
    for c in &parameter_connections {
        x.push_str(&format!(
            "        <cosim:ParameterConnection from=\"{}\" to=\"{}\"/>\n",
            esc(&c.from),
            esc(&c.to)
        ));
    }
    x.push_str("      </cosim:Master>\n    </ssc:Annotation>\n  </ssd:Annotations>\n");
    x.push_str("</ssd:SystemStructureDescription>\n");

    let zip_err = |e: zip::result::ZipError| Error::io(out, std::io::Error::other(e));
    let io_err = |e: std::io::Error| Error::io(out, e);
    let mut zip = zip::ZipWriter::new(Cursor::new(Vec::new()));
    let deflated = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let stored =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    zip.start_file(SSD_FILE, deflated).map_err(zip_err)?;
    zip.write_all(x.as_bytes()).map_err(io_err)?;
    for (path, name) in &resources {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        zip.start_file(name.as_str(), stored).map_err(zip_err)?;
        zip.write_all(&bytes).map_err(io_err)?;
    }
    let bytes = zip.finish().map_err(zip_err)?.into_inner();
    write_atomic(out, &bytes)?;
    Ok(Exported {
        path: out.to_path_buf(),
        components: config.fmu.len(),
        connections: ssp_connections.len(),
        parameter_values,
    })
}

// ---------------------------------------------------------------------------------------------
// Import.

/// 64-bit FNV-1a (stable across builds: names the cache directory of an archive's content).
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// Unpacks the `.ssp` at `path` into a cache directory named by its content (reused when it is
/// already there; every file is written through a temporary and renamed, so concurrent imports
/// of the same archive are safe). Returns the directory.
fn unpack(path: &Path) -> Result<PathBuf> {
    let label = path.display().to_string();
    if crate::unpack::archive_is_readable(path) {
        crate::unpack::check_unpacked_size(path, crate::unpack::MAX_UNPACKED_BYTES)
            .map_err(|e| Error::config(&label, format!("refused: {e}")))?;
    }
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let dir = std::env::temp_dir()
        .join("cosim-ssp")
        .join(format!("{stem}-{:016x}", fnv1a(&bytes)));
    let mut archive = zip::ZipArchive::new(Cursor::new(&bytes[..]))
        .map_err(|e| Error::config(&label, format!("not a readable SSP (zip) archive: {e}")))?;
    for i in 0..archive.len() {
        let mut file = archive
            .by_index(i)
            .map_err(|e| Error::config(&label, format!("archive entry {i}: {e}")))?;
        let shown = file
            .name()
            .map(|n| n.into_owned())
            .unwrap_or_else(|_| format!("#{i}"));
        let Some(rel) = file.enclosed_name() else {
            return Err(Error::config(
                &label,
                format!("archive entry \"{shown}\" points outside the archive"),
            ));
        };
        let target = dir.join(rel);
        if file.is_dir() {
            std::fs::create_dir_all(&target).map_err(|e| Error::io(&target, e))?;
            continue;
        }
        if target.is_file() {
            continue;
        }
        let mut content = Vec::new();
        file.read_to_end(&mut content)
            .map_err(|e| Error::config(&label, format!("archive entry \"{shown}\": {e}")))?;
        write_atomic(&target, &content)?;
    }
    Ok(dir)
}

/// Decodes a relative URI reference (`resources/a%20b.fmu`, `file:` URIs) to a path.
fn uri_to_path(base: &Path, uri: &str) -> Option<PathBuf> {
    let (absolute, rest) = if let Some(r) = uri.strip_prefix("file://") {
        (true, r.strip_prefix("localhost").unwrap_or(r))
    } else if let Some(r) = uri.strip_prefix("file:") {
        (r.starts_with('/'), r)
    } else if uri.contains(':') && !uri.starts_with('.') && !uri.starts_with('/') {
        return None;
    } else {
        (uri.starts_with('/'), uri)
    };
    let mut out = Vec::with_capacity(rest.len());
    let b = rest.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' && i + 2 < b.len() {
            let hex = std::str::from_utf8(&b[i + 1..i + 3]).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    let decoded = PathBuf::from(String::from_utf8(out).ok()?);
    Some(if absolute {
        decoded
    } else {
        base.join(decoded)
    })
}

/// One parameter of an `ssv:ParameterSet` as a TOML value.
fn parameter_value(label: &str, owner: &str, p: &Node) -> Result<(String, toml::Value)> {
    let bad = |m: String| Error::config(label, m);
    let name = p
        .attr("name")
        .ok_or_else(|| bad(format!("{owner}: an ssv:Parameter has no name")))?;
    let typed = p
        .children
        .iter()
        .find(|c| c.ns.as_deref() == Some(NS_SSV))
        .ok_or_else(|| bad(format!("{owner}: ssv:Parameter \"{name}\" has no value")))?;
    let text = typed.attr("value").unwrap_or_default();
    let invalid = || {
        bad(format!(
            "{owner}: ssv:Parameter \"{name}\": {} value \"{text}\" is not valid",
            typed.label()
        ))
    };
    let value = match typed.name.as_str() {
        "Real" => toml::Value::Float(text.trim().parse::<f64>().map_err(|_| invalid())?),
        "Integer" => toml::Value::Integer(text.trim().parse::<i64>().map_err(|_| invalid())?),
        "Boolean" => toml::Value::Boolean(match text.trim() {
            "true" | "1" => true,
            "false" | "0" => false,
            _ => return Err(invalid()),
        }),
        other => {
            return Err(bad(format!(
                "{owner}: ssv:Parameter \"{name}\" is of type ssv:{other}, which this master does not set"
            )));
        }
    };
    Ok((name.to_string(), value))
}

/// The parameters of an `ssv:ParameterSet` element.
fn parameter_set(label: &str, owner: &str, set: &Node) -> Result<Vec<(String, toml::Value)>> {
    let mut out = Vec::new();
    if let Some(params) = set.child(NS_SSV, "Parameters") {
        for p in params.children(NS_SSV, "Parameter") {
            out.push(parameter_value(label, owner, p)?);
        }
    }
    Ok(out)
}

/// A component as read from the SSD.
struct ImportedComponent {
    config: FmuConfig,
    /// Declared connectors (name, kind), in order.
    connectors: Vec<(String, String)>,
}

/// Reads an `.ssp` archive or a bare `.ssd` into a [`SystemConfig`].
///
/// The communication step comes from the `com.opensimulationplatform` annotation of the
/// `ssd:DefaultExperiment` (`osp:FixedStepAlgorithm baseStepSize`), the stop time from its
/// `stopTime`; when either is missing it is NaN, and [`SystemConfig::apply`] reports it as
/// missing unless `--set master.step=` (or `master.stop_time=`) gives it. Without this crate's
/// annotation the algorithm is Gauss-Seidel in the order of the components and every output
/// connector is recorded as `component.connector`.
pub fn import(path: &Path) -> Result<SystemConfig> {
    let label = path.display().to_string();
    let is_ssp = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("ssp"));
    let (ssd_path, base_dir) = if is_ssp {
        let dir = unpack(path)?;
        let ssd = dir.join(SSD_FILE);
        if !ssd.is_file() {
            return Err(Error::config(
                &label,
                format!("the archive has no {SSD_FILE} at its root"),
            ));
        }
        (ssd, dir)
    } else {
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        (path.to_path_buf(), dir)
    };
    let text = std::fs::read_to_string(&ssd_path).map_err(|e| Error::io(&ssd_path, e))?;
    let root = parse_xml(&text, &label)?;
    let bad = |m: String| Error::config(&label, m);
    if !root.is(NS_SSD, "SystemStructureDescription") {
        return Err(bad(format!(
            "the root element is <{}> in namespace {:?}, not an SSP 1.0 ssd:SystemStructureDescription ({NS_SSD})",
            root.name,
            root.ns.as_deref().unwrap_or("none")
        )));
    }
    let system = root
        .child(NS_SSD, "System")
        .ok_or_else(|| bad("no ssd:System element".into()))?;

    let mut components: Vec<ImportedComponent> = Vec::new();
    if let Some(elements) = system.child(NS_SSD, "Elements") {
        for e in &elements.children {
            if e.ns.as_deref() != Some(NS_SSD) {
                continue;
            }
            let name = e.attr("name").unwrap_or("");
            if e.name != "Component" {
                return Err(bad(format!(
                    "element <{} name=\"{name}\">: only FMU components are supported (no nested systems or signal dictionaries)",
                    e.label()
                )));
            }
            let component = import_component(&label, &base_dir, e)?;
            if components
                .iter()
                .any(|c| c.config.name == component.config.name)
            {
                return Err(bad(format!(
                    "two ssd:Component elements are named \"{}\"",
                    component.config.name
                )));
            }
            components.push(component);
        }
    }
    if components.is_empty() {
        return Err(bad("the ssd:System has no ssd:Component".into()));
    }

    // Connections: every end a declared component and connector.
    let mut connection = Vec::new();
    let find_connector = |what: &str, element: &str, connector: &str| -> Result<()> {
        let c = components
            .iter()
            .find(|c| c.config.name == element)
            .ok_or_else(|| bad(format!("{what}: no component named \"{element}\"")))?;
        if !c.connectors.iter().any(|(n, _)| n == connector) {
            return Err(bad(format!(
                "{what}: component \"{element}\" declares no connector \"{connector}\""
            )));
        }
        Ok(())
    };
    if let Some(conns) = system.child(NS_SSD, "Connections") {
        for c in conns.children(NS_SSD, "Connection") {
            let get = |k: &str| c.attr(k).unwrap_or("");
            let (se, sc, ee, ec) = (
                get("startElement"),
                get("startConnector"),
                get("endElement"),
                get("endConnector"),
            );
            let what = format!("ssd:Connection {se}.{sc} -> {ee}.{ec}");
            if se.is_empty() || ee.is_empty() {
                return Err(bad(format!(
                    "{what}: connections to the system's own connectors are not supported (startElement and endElement are required)"
                )));
            }
            if sc.is_empty() || ec.is_empty() {
                return Err(bad(format!(
                    "{what}: startConnector and endConnector are required"
                )));
            }
            if let Some(t) = c
                .children
                .iter()
                .find(|t| t.ns.as_deref() == Some(NS_SSC) && t.name.ends_with("Transformation"))
            {
                return Err(bad(format!(
                    "{what}: {} is not supported (connections pass values unchanged)",
                    t.label()
                )));
            }
            find_connector(&what, se, sc)?;
            find_connector(&what, ee, ec)?;
            connection.push(ConnectionConfig {
                from: format!("{se}.{sc}"),
                to: format!("{ee}.{ec}"),
            });
        }
    }

    // The default experiment and the step size.
    let mut start_time = 0.0;
    let mut stop_time = f64::NAN;
    let mut step = f64::NAN;
    let number = |what: &str, text: &str| -> Result<f64> {
        text.trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| bad(format!("{what} = \"{text}\" is not a finite number")))
    };
    if let Some(de) = root.child(NS_SSD, "DefaultExperiment") {
        if let Some(t) = de.attr("startTime") {
            start_time = number("ssd:DefaultExperiment startTime", t)?;
        }
        if let Some(t) = de.attr("stopTime") {
            stop_time = number("ssd:DefaultExperiment stopTime", t)?;
        }
        for a in annotations(de, OSP_ANNOTATION) {
            if let Some(alg) = a.child(NS_OSP, "Algorithm") {
                if let Some(fixed) = alg.child(NS_OSP, "FixedStepAlgorithm") {
                    let h = fixed
                        .attr("baseStepSize")
                        .ok_or_else(|| bad("osp:FixedStepAlgorithm has no baseStepSize".into()))?;
                    step = number("osp:FixedStepAlgorithm baseStepSize", h)?;
                } else if let Some(other) = alg.children.first() {
                    return Err(bad(format!(
                        "osp:Algorithm: {} is not supported (only osp:FixedStepAlgorithm)",
                        other.label()
                    )));
                }
            }
        }
    }

    // This crate's annotation: algorithm, record list, connections to parameters.
    let mut algorithm = Algorithm::GaussSeidel;
    let mut record = None;
    let mut connected_parameters = Vec::new();
    for a in annotations(&root, COSIM_ANNOTATION) {
        let Some(master) = a.child(NS_COSIM, "Master") else {
            continue;
        };
        if let Some(alg) = master.attr("algorithm") {
            algorithm = alg
                .parse()
                .map_err(|e: String| bad(format!("cosim:Master: {e}")))?;
        }
        let mut list = Vec::new();
        for r in master.children(NS_COSIM, "Record") {
            let var = r
                .attr("variable")
                .ok_or_else(|| bad("cosim:Record has no variable".into()))?;
            list.push(RecordConfig {
                var: var.to_string(),
                column: r.attr("column").map(str::to_string),
            });
        }
        record = Some(list);
        for p in master.children(NS_COSIM, "ParameterConnection") {
            let (from, to) = (p.attr("from").unwrap_or(""), p.attr("to").unwrap_or(""));
            let what = format!("cosim:ParameterConnection {from} -> {to}");
            let (fe, fc) = split_var(&label, &what, from)?;
            let (te, tc) = split_var(&label, &what, to)?;
            find_connector(&what, fe, fc)?;
            find_connector(&what, te, tc)?;
            connected_parameters.push((te.to_string(), tc.to_string()));
            connection.push(ConnectionConfig {
                from: from.to_string(),
                to: to.to_string(),
            });
        }
    }
    // The export wrote a connected parameter's value at the start time, for tools that know no
    // connection to a parameter; here the connection sets it.
    for (element, connector) in &connected_parameters {
        if let Some(c) = components.iter_mut().find(|c| &c.config.name == element) {
            c.config.parameters.remove(connector);
        }
    }
    let record = record.unwrap_or_else(|| {
        components
            .iter()
            .flat_map(|c| {
                c.connectors
                    .iter()
                    .filter(|(_, kind)| kind == "output")
                    .map(|(n, _)| RecordConfig {
                        var: format!("{}.{n}", c.config.name),
                        column: None,
                    })
            })
            .collect()
    });

    let config = SystemConfig {
        start_time,
        stop_time,
        step,
        algorithm,
        fmu: components.into_iter().map(|c| c.config).collect(),
        connection,
        record,
        origin: Origin { label, base_dir },
    };
    config.check_allowing_missing()?;
    Ok(config)
}

/// Checks a connector's declaration against the FMU's variable: its kind (when given) is the
/// variable's causality, its type element (when given) the variable's type, and a Real's unit
/// (when both give one) the variable's unit. A declaration that contradicts the FMU is refused
/// rather than ignored.
fn check_connector(c: &Node, var: &MdVar) -> std::result::Result<(), String> {
    if let Some(kind) = c.attr("kind")
        && kind != var.causality
    {
        return Err(format!(
            "is declared kind=\"{kind}\", but the FMU's variable is of causality \"{}\"",
            var.causality
        ));
    }
    let declared = c.children.iter().find(|t| t.ns.as_deref() == Some(NS_SSC));
    if let Some(t) = declared {
        let expected = match var.ty {
            MdType::Real => "Real",
            MdType::Integer => "Integer",
            MdType::Boolean => "Boolean",
            MdType::String => "String",
            MdType::Enumeration => "Enumeration",
        };
        if t.name != expected {
            return Err(format!(
                "is declared ssc:{}, but the FMU's variable is {expected}",
                t.name
            ));
        }
        if let (Some(u), Some(v)) = (t.attr("unit"), var.unit.as_deref())
            && u != v
        {
            return Err(format!(
                "is declared in unit \"{u}\", but the FMU's variable is in \"{v}\""
            ));
        }
    }
    Ok(())
}

/// The `ssc:Annotation` elements of `type` under `node`'s `ssd:Annotations`.
fn annotations<'a>(node: &'a Node, ty: &'a str) -> impl Iterator<Item = &'a Node> {
    node.children(NS_SSD, "Annotations")
        .flat_map(|a| a.children(NS_SSC, "Annotation"))
        .filter(move |a| a.attr("type") == Some(ty))
}

/// One `ssd:Component`: its FMU (which must exist), connectors and parameter values, checked
/// against the FMU's model description.
fn import_component(label: &str, base_dir: &Path, e: &Node) -> Result<ImportedComponent> {
    let bad = |m: String| Error::config(label, m);
    let name = e
        .attr("name")
        .filter(|n| !n.is_empty())
        .ok_or_else(|| bad("an ssd:Component has no name".into()))?;
    let owner = format!("ssd:Component \"{name}\"");
    let ty = e.attr("type").unwrap_or(FMU_MIME);
    if ty != FMU_MIME {
        return Err(bad(format!(
            "{owner}: type \"{ty}\" is not supported (only {FMU_MIME})"
        )));
    }
    let interface = match e.attr("implementation") {
        None | Some("any") => None,
        Some("CoSimulation") => Some(crate::system::Interface::CoSimulation),
        Some("ModelExchange") => Some(crate::system::Interface::ModelExchange),
        Some(imp) => {
            return Err(bad(format!(
                "{owner}: implementation \"{imp}\" is not supported (this master runs \
                 CoSimulation and ModelExchange FMUs)"
            )));
        }
    };
    let source = e
        .attr("source")
        .ok_or_else(|| bad(format!("{owner} has no source")))?;
    let path = uri_to_path(base_dir, source).ok_or_else(|| {
        bad(format!(
            "{owner}: source \"{source}\" is not a relative or file: URI"
        ))
    })?;
    if !path.is_file() {
        return Err(bad(format!(
            "{owner}: source \"{source}\": no such FMU file ({})",
            path.display()
        )));
    }
    let info = read_model_info(&path)?;
    let mut connectors = Vec::new();
    if let Some(list) = e.child(NS_SSD, "Connectors") {
        for c in list.children(NS_SSD, "Connector") {
            let cname = c
                .attr("name")
                .ok_or_else(|| bad(format!("{owner}: an ssd:Connector has no name")))?;
            let Some(var) = info.vars.get(cname) else {
                return Err(bad(format!(
                    "{owner}: ssd:Connector \"{cname}\" is not a variable of the FMU {source}"
                )));
            };
            check_connector(c, var).map_err(|why| {
                bad(format!(
                    "{owner}: ssd:Connector \"{cname}\" {why} (FMU {source})"
                ))
            })?;
            connectors.push((cname.to_string(), c.attr("kind").unwrap_or("").to_string()));
        }
    }
    let mut parameters = BTreeMap::new();
    if let Some(bindings) = e.child(NS_SSD, "ParameterBindings") {
        for b in bindings.children(NS_SSD, "ParameterBinding") {
            if let Some(prefix) = b.attr("prefix")
                && !prefix.is_empty()
            {
                return Err(bad(format!(
                    "{owner}: ssd:ParameterBinding prefix \"{prefix}\" is not supported"
                )));
            }
            let bty = b.attr("type").unwrap_or(PARAMETER_SET_MIME);
            if bty != PARAMETER_SET_MIME {
                return Err(bad(format!(
                    "{owner}: ssd:ParameterBinding type \"{bty}\" is not supported (only {PARAMETER_SET_MIME})"
                )));
            }
            if b.child(NS_SSD, "ParameterMapping").is_some() {
                return Err(bad(format!(
                    "{owner}: ssd:ParameterMapping is not supported"
                )));
            }
            let values = if let Some(src) = b.attr("source") {
                let ssv = uri_to_path(base_dir, src).ok_or_else(|| {
                    bad(format!(
                        "{owner}: ssd:ParameterBinding source \"{src}\" is not a relative or file: URI"
                    ))
                })?;
                let text = std::fs::read_to_string(&ssv).map_err(|e| Error::io(&ssv, e))?;
                let ssv_label = format!("{label}: {src}");
                let set = parse_xml(&text, &ssv_label)?;
                if !set.is(NS_SSV, "ParameterSet") {
                    return Err(bad(format!("{owner}: {src} is not an ssv:ParameterSet")));
                }
                parameter_set(label, &owner, &set)?
            } else if let Some(set) = b
                .child(NS_SSD, "ParameterValues")
                .and_then(|v| v.child(NS_SSV, "ParameterSet"))
            {
                parameter_set(label, &owner, set)?
            } else {
                Vec::new()
            };
            for (pname, value) in values {
                if !info.vars.contains_key(&pname) {
                    return Err(bad(format!(
                        "{owner}: ssv:Parameter \"{pname}\" is not a variable of the FMU {source}"
                    )));
                }
                parameters.insert(pname, value);
            }
        }
    }
    let ours: Vec<_> = annotations(e, COSIM_ANNOTATION)
        .filter_map(|a| a.child(NS_COSIM, "Component"))
        .collect();
    let sampled = ours.iter().any(|c| c.attr("sampled") == Some("true"));
    // The Model Exchange settings (docs/model-exchange.md 4): attributes of this crate's
    // annotation, checked as the TOML keys are.
    let mut config = FmuConfig {
        sampled,
        parameters,
        interface,
        ..FmuConfig::new(name, path)
    };
    for c in &ours {
        if let Some(text) = c.attr("solver") {
            config.solver = Some(
                text.parse()
                    .map_err(|why: String| bad(format!("{owner}: {why}")))?,
            );
        }
        for (key, slot) in [
            ("rtol", &mut config.rtol),
            ("atol", &mut config.atol),
            ("h_max", &mut config.h_max),
        ] {
            if let Some(text) = c.attr(key) {
                *slot =
                    Some(text.trim().parse::<f64>().map_err(|_| {
                        bad(format!("{owner}: {key} = \"{text}\" is not a number"))
                    })?);
            }
        }
    }
    config
        .check_integration()
        .map_err(|why| bad(format!("{owner}: {why}")))?;
    Ok(ImportedComponent { config, connectors })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f64_text_reads_back_exactly() {
        for x in [
            0.0,
            -0.0,
            1.0,
            0.1,
            1e-300,
            123456.789e10,
            f64::MIN_POSITIVE,
        ] {
            let back: f64 = xml_f64(x).parse().unwrap();
            assert_eq!(back.to_bits(), x.to_bits());
        }
        assert_eq!(xml_f64(f64::INFINITY), "INF");
        assert!(xml_f64(f64::NAN).parse::<f64>().unwrap().is_nan());
    }

    #[test]
    fn uris() {
        let base = Path::new("/b");
        assert_eq!(
            uri_to_path(base, "resources/a%20b.fmu"),
            Some(PathBuf::from("/b/resources/a b.fmu"))
        );
        assert_eq!(
            uri_to_path(base, "file:///x/y.fmu"),
            Some(PathBuf::from("/x/y.fmu"))
        );
        assert_eq!(uri_to_path(base, "proxyfmu://host?file=x.fmu"), None);
        assert_eq!(uri_to_path(base, "bad%2"), Some(PathBuf::from("/b/bad%2")));
    }

    #[test]
    fn xml_tree_resolves_namespaces() {
        let t = r#"<?xml version="1.0"?><a:r xmlns:a="urn:x" k="v &amp; w"><a:c/><d>t</d></a:r>"#;
        let n = parse_xml(t, "t").unwrap();
        assert!(n.is("urn:x", "r"));
        assert_eq!(n.attr("k"), Some("v & w"));
        assert_eq!(n.children.len(), 2);
        assert!(n.children[1].ns.is_none());
        assert!(parse_xml("<a><b></a>", "t").is_err());
        assert!(parse_xml("<p:a/>", "t").is_err());
    }
}
