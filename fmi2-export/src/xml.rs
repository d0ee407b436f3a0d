//! Renders the modelDescription.xml of a model from its [`ModelInfo`] and variable table, derives
//! the GUID from that text, and checks the table (collecting every problem, like fmpy's
//! validator, instead of stopping at the first).

use std::any::TypeId;
use std::io::Cursor;
use std::sync::Mutex;

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};

use crate::logger::Category;
use crate::model::Fmi2Model;
use crate::units;
use crate::vars::{Causality, Initial, ScalarType, VarSpec, Variability};

/// The namespace of the GUIDs (a fixed UUID of this layer).
const GUID_NAMESPACE: uuid::Uuid = uuid::Uuid::from_u128(0x6c1f_3c2e_5a0d_4e8b_9f1a_0d2b_7e4c_aa01);

/// `generationTool` written into every modelDescription.xml.
pub const GENERATION_TOOL: &str = concat!("fmi2-export ", env!("CARGO_PKG_VERSION"));

/// The text of a GUID as this layer writes it: a UUID in braces, 38 ASCII characters, held by
/// value so that caching it needs no heap memory.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct Guid([u8; GUID_LEN]);

/// Length of a GUID's text: `{` + 36 characters of a hyphenated UUID + `}`.
const GUID_LEN: usize = 38;

impl Guid {
    fn of_text(text: &str) -> Self {
        Self::from_uuid(uuid::Uuid::new_v5(&GUID_NAMESPACE, text.as_bytes()))
    }

    /// The GUID of a text written as this layer writes GUIDs (a UUID in braces, lower case):
    /// `None` for any other text.
    pub fn parse(text: &str) -> Option<Self> {
        let b = text.as_bytes();
        let ok = b.len() == GUID_LEN
            && b[0] == b'{'
            && b[GUID_LEN - 1] == b'}'
            && uuid::Uuid::try_parse(&text[1..GUID_LEN - 1])
                .is_ok_and(|u| u.hyphenated().to_string() == text[1..GUID_LEN - 1]);
        if !ok {
            return None;
        }
        let mut bytes = [0u8; GUID_LEN];
        bytes.copy_from_slice(b);
        Some(Guid(bytes))
    }

    /// The GUID of a UUID: `{` + its lower-case hyphenated form + `}`.
    pub fn from_uuid(uuid: uuid::Uuid) -> Self {
        let mut bytes = [0u8; GUID_LEN];
        bytes[0] = b'{';
        uuid.hyphenated().encode_lower(&mut bytes[1..GUID_LEN - 1]);
        bytes[GUID_LEN - 1] = b'}';
        Guid(bytes)
    }

    /// The GUID as text.
    pub fn as_str(&self) -> &str {
        // The bytes are ASCII by construction (braces, hex digits and hyphens).
        std::str::from_utf8(&self.0).unwrap_or("")
    }
}

impl std::fmt::Display for Guid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::fmt::Debug for Guid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Guid({})", self.as_str())
    }
}

/// Model types whose GUID a process remembers; a further type's GUID is rendered on every call.
/// A shipped library holds one model type, a test binary a few.
const GUID_CACHE_SLOTS: usize = 8;

/// The remembered GUIDs: fixed storage inside the library's own data, no heap memory, so that
/// nothing outlives the library when an importer unloads it (fmpy does after every run).
static GUID_CACHE: Mutex<[Option<(TypeId, Guid)>; GUID_CACHE_SLOTS]> =
    Mutex::new([None; GUID_CACHE_SLOTS]);

/// The GUID of model `M`: a UUID v5 of its modelDescription.xml rendered without GUID, so it
/// changes exactly when the interface does. Rendered once per model type and process (the
/// interface is a constant of the type), then read from a fixed table keyed by the type.
pub fn guid<M: Fmi2Model>() -> Guid {
    let key = TypeId::of::<M>();
    // A poisoned lock only means a panic elsewhere while holding it: the slots stay valid.
    let mut slots = GUID_CACHE.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, g)) = slots.iter().flatten().find(|(k, _)| *k == key) {
        return *g;
    }
    let g = Guid::of_text(&render_with_guid::<M>(""));
    if let Some(free) = slots.iter_mut().find(|s| s.is_none()) {
        *free = Some((key, g));
    }
    g
}

/// The modelDescription.xml of model `M`.
pub fn render<M: Fmi2Model>() -> String {
    render_with_guid::<M>(guid::<M>().as_str())
}

fn fmt_real(x: f64) -> String {
    // Rust's Display prints the shortest text that reads back to the same f64.
    format!("{x}")
}

fn index_of(vars: &[VarSpec], name: &str) -> Option<usize> {
    vars.iter().position(|v| v.name == name).map(|i| i + 1)
}

fn deps(vars: &[VarSpec], names: &[&str]) -> String {
    let mut idx: Vec<usize> = names.iter().filter_map(|n| index_of(vars, n)).collect();
    idx.sort_unstable();
    idx.dedup();
    idx.iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The variables that are `InitialUnknowns` (FMI 2.0 section 2.2.8), as 1-based indices.
pub fn initial_unknowns(vars: &[VarSpec]) -> Vec<usize> {
    let mut out = Vec::new();
    for (i, v) in vars.iter().enumerate() {
        let calc = matches!(
            v.effective_initial(),
            Some(Initial::Approx | Initial::Calculated)
        );
        let is_state = vars.iter().any(|d| d.derivative_of == Some(v.name));
        let wanted = (v.causality == Causality::Output && calc)
            || v.causality == Causality::CalculatedParameter
            || ((v.derivative_of.is_some() || is_state) && calc);
        if wanted {
            out.push(i + 1);
        }
    }
    out
}

/// Renders with the given GUID text (empty for the GUID's own input).
pub fn render_with_guid<M: Fmi2Model>(guid: &str) -> String {
    let info = M::INFO;
    let vars = M::VARIABLES;
    let mut w = Writer::new_with_indent(Cursor::new(Vec::new()), b' ', 2);
    let emit = |w: &mut Writer<Cursor<Vec<u8>>>, e: Event| {
        w.write_event(e).expect("writing to memory cannot fail");
    };
    emit(
        &mut w,
        Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)),
    );

    let n_event_indicators = M::NUMBER_OF_EVENT_INDICATORS.to_string();
    let mut root = BytesStart::new("fmiModelDescription");
    root.push_attribute(("fmiVersion", "2.0"));
    root.push_attribute(("modelName", info.model_name));
    root.push_attribute(("guid", guid));
    root.push_attribute(("description", info.description));
    root.push_attribute(("author", info.author));
    root.push_attribute(("version", info.version));
    root.push_attribute(("generationTool", GENERATION_TOOL));
    root.push_attribute(("variableNamingConvention", "flat"));
    root.push_attribute(("numberOfEventIndicators", n_event_indicators.as_str()));
    emit(&mut w, Event::Start(root));

    let common = [
        ("needsExecutionTool", "false"),
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
        ("canNotUseMemoryManagementFunctions", "true"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
        ("providesDirectionalDerivative", "false"),
    ];
    if info.model_exchange {
        let mut me = BytesStart::new("ModelExchange");
        me.push_attribute(("modelIdentifier", info.model_identifier));
        for a in common {
            me.push_attribute(a);
        }
        me.push_attribute((
            "completedIntegratorStepNotNeeded",
            if M::NEEDS_COMPLETED_INTEGRATOR_STEP {
                "false"
            } else {
                "true"
            },
        ));
        emit(&mut w, Event::Empty(me));
    }
    if info.co_simulation {
        let mut cs = BytesStart::new("CoSimulation");
        cs.push_attribute(("modelIdentifier", info.model_identifier));
        for a in common {
            cs.push_attribute(a);
        }
        cs.push_attribute((
            "canHandleVariableCommunicationStepSize",
            if info.can_handle_variable_communication_step_size {
                "true"
            } else {
                "false"
            },
        ));
        cs.push_attribute(("canInterpolateInputs", "false"));
        cs.push_attribute(("maxOutputDerivativeOrder", "0"));
        cs.push_attribute(("canRunAsynchronuously", "false"));
        emit(&mut w, Event::Empty(cs));
    }

    // Units: those used, in catalogue order.
    let used: Vec<&units::UnitDef> = units::UNITS
        .iter()
        .filter(|u| vars.iter().any(|v| v.unit == Some(u.name)))
        .collect();
    if !used.is_empty() {
        emit(&mut w, Event::Start(BytesStart::new("UnitDefinitions")));
        for u in used {
            let mut unit = BytesStart::new("Unit");
            unit.push_attribute(("name", u.name));
            emit(&mut w, Event::Start(unit));
            let mut base = BytesStart::new("BaseUnit");
            let exps = [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)];
            let texts: Vec<(&str, String)> = exps
                .iter()
                .filter(|(_, e)| *e != 0)
                .map(|(n, e)| (*n, e.to_string()))
                .collect();
            for (n, e) in &texts {
                base.push_attribute((*n, e.as_str()));
            }
            emit(&mut w, Event::Empty(base));
            emit(&mut w, Event::End(BytesEnd::new("Unit")));
        }
        emit(&mut w, Event::End(BytesEnd::new("UnitDefinitions")));
    }

    emit(&mut w, Event::Start(BytesStart::new("LogCategories")));
    for (cat, description) in Category::ALL {
        let mut c = BytesStart::new("Category");
        c.push_attribute(("name", cat.name()));
        c.push_attribute(("description", *description));
        emit(&mut w, Event::Empty(c));
    }
    let mut all = BytesStart::new("Category");
    all.push_attribute(("name", Category::ALL_NAME));
    all.push_attribute(("description", "All of the categories above"));
    emit(&mut w, Event::Empty(all));
    emit(&mut w, Event::End(BytesEnd::new("LogCategories")));

    let (start, stop, step) = info.default_experiment;
    let (start, stop, step) = (fmt_real(start), fmt_real(stop), fmt_real(step));
    let mut de = BytesStart::new("DefaultExperiment");
    de.push_attribute(("startTime", start.as_str()));
    de.push_attribute(("stopTime", stop.as_str()));
    de.push_attribute(("stepSize", step.as_str()));
    emit(&mut w, Event::Empty(de));

    emit(&mut w, Event::Start(BytesStart::new("ModelVariables")));
    for (i, v) in vars.iter().enumerate() {
        emit(
            &mut w,
            Event::Comment(quick_xml::events::BytesText::new(&format!(
                " index {} ",
                i + 1
            ))),
        );
        let vr = v.vr.to_string();
        let mut sv = BytesStart::new("ScalarVariable");
        sv.push_attribute(("name", v.name));
        sv.push_attribute(("valueReference", vr.as_str()));
        if !v.description.is_empty() {
            sv.push_attribute(("description", v.description));
        }
        sv.push_attribute(("causality", v.causality.as_str()));
        sv.push_attribute(("variability", v.variability.as_str()));
        if let Some(initial) = v.initial {
            sv.push_attribute(("initial", initial.as_str()));
        }
        emit(&mut w, Event::Start(sv));
        let mut ty = BytesStart::new(v.ty.name());
        if let Some(unit) = v.unit {
            ty.push_attribute(("unit", unit));
        }
        let start = match v.ty {
            ScalarType::Real(s) => s.map(fmt_real),
            ScalarType::Integer(s) => s.map(|x| x.to_string()),
            ScalarType::Boolean(s) => s.map(|b| b.to_string()),
        };
        if let Some(start) = &start {
            ty.push_attribute(("start", start.as_str()));
        }
        let derivative = v
            .derivative_of
            .and_then(|s| index_of(vars, s))
            .map(|i| i.to_string());
        if let Some(d) = &derivative {
            ty.push_attribute(("derivative", d.as_str()));
        }
        emit(&mut w, Event::Empty(ty));
        emit(&mut w, Event::End(BytesEnd::new("ScalarVariable")));
    }
    emit(&mut w, Event::End(BytesEnd::new("ModelVariables")));

    emit(&mut w, Event::Start(BytesStart::new("ModelStructure")));
    let unknown = |w: &mut Writer<Cursor<Vec<u8>>>, index: usize, dependencies: Option<&[&str]>| {
        let idx = index.to_string();
        let mut u = BytesStart::new("Unknown");
        u.push_attribute(("index", idx.as_str()));
        let d = dependencies.map(|names| deps(vars, names));
        if let Some(d) = &d {
            u.push_attribute(("dependencies", d.as_str()));
        }
        w.write_event(Event::Empty(u))
            .expect("writing to memory cannot fail");
    };
    let outputs: Vec<usize> = (0..vars.len())
        .filter(|&i| vars[i].causality == Causality::Output)
        .collect();
    if !outputs.is_empty() {
        emit(&mut w, Event::Start(BytesStart::new("Outputs")));
        for i in outputs {
            unknown(&mut w, i + 1, vars[i].depends_on);
        }
        emit(&mut w, Event::End(BytesEnd::new("Outputs")));
    }
    let derivatives: Vec<usize> = (0..vars.len())
        .filter(|&i| vars[i].derivative_of.is_some())
        .collect();
    if !derivatives.is_empty() {
        emit(&mut w, Event::Start(BytesStart::new("Derivatives")));
        for i in derivatives {
            unknown(&mut w, i + 1, vars[i].depends_on);
        }
        emit(&mut w, Event::End(BytesEnd::new("Derivatives")));
    }
    let initial = initial_unknowns(vars);
    if !initial.is_empty() {
        emit(&mut w, Event::Start(BytesStart::new("InitialUnknowns")));
        for i in initial {
            let v = &vars[i - 1];
            // Only the Initialization-Mode dependencies; without them the attribute is left
            // out, which means "depends on all knowns" (never the step-mode list: in
            // Initialization Mode states are unknowns, parameters knowns).
            unknown(&mut w, i, v.initial_depends_on);
        }
        emit(&mut w, Event::End(BytesEnd::new("InitialUnknowns")));
    }
    emit(&mut w, Event::End(BytesEnd::new("ModelStructure")));
    emit(&mut w, Event::End(BytesEnd::new("fmiModelDescription")));

    let mut text = String::from_utf8(w.into_inner().into_inner()).expect("quick-xml writes UTF-8");
    text.push('\n');
    text
}

/// Checks the variable table and model info of `M`; returns every problem found (empty = fine).
pub fn check<M: Fmi2Model>() -> Vec<String> {
    let info = M::INFO;
    let vars = M::VARIABLES;
    let mut problems = Vec::new();
    let id = info.model_identifier;
    if id.is_empty()
        || !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        || id.chars().next().is_some_and(|c| c.is_ascii_digit())
    {
        problems.push(format!("modelIdentifier \"{id}\" is not a C identifier"));
    }
    if !info.co_simulation && !info.model_exchange {
        problems.push("the model offers neither Co-Simulation nor Model Exchange".into());
    }
    for (i, v) in vars.iter().enumerate() {
        let at = format!("variable \"{}\" (row {i})", v.name);
        if v.vr as usize != i {
            problems.push(format!("{at}: value reference {} is not its row {i}", v.vr));
        }
        if v.name.is_empty() || v.name.chars().any(|c| c.is_whitespace()) {
            problems.push(format!("{at}: name is empty or has white space"));
        }
        if vars[..i].iter().any(|w| w.name == v.name) {
            problems.push(format!("{at}: name used twice"));
        }
        if let Some(unit) = v.unit
            && units::find(unit).is_none()
        {
            problems.push(format!(
                "{at}: unit \"{unit}\" is not in the unit catalogue"
            ));
        }
        let initial = v.effective_initial();
        let needs_start = matches!(initial, Some(Initial::Exact | Initial::Approx))
            || v.causality == Causality::Input;
        if needs_start && !v.ty.has_start() {
            problems.push(format!("{at}: needs a start value"));
        }
        if initial == Some(Initial::Calculated) && v.ty.has_start() {
            problems.push(format!(
                "{at}: initial=\"calculated\" must not have a start value"
            ));
        }
        let legal = matches!(
            (v.causality, v.variability, initial),
            (
                Causality::Parameter,
                Variability::Fixed | Variability::Tunable,
                Some(Initial::Exact)
            ) | (
                Causality::CalculatedParameter,
                Variability::Fixed | Variability::Tunable,
                Some(Initial::Calculated | Initial::Approx)
            ) | (
                Causality::Input,
                Variability::Discrete | Variability::Continuous,
                Some(Initial::Exact)
            ) | (
                Causality::Output,
                Variability::Constant,
                Some(Initial::Exact)
            ) | (
                Causality::Output,
                Variability::Discrete | Variability::Continuous,
                Some(_)
            ) | (
                Causality::Local,
                Variability::Constant,
                Some(Initial::Exact)
            ) | (
                Causality::Local,
                Variability::Fixed | Variability::Tunable,
                Some(Initial::Calculated | Initial::Approx)
            ) | (
                Causality::Local,
                Variability::Discrete | Variability::Continuous,
                Some(_)
            )
        );
        if !legal {
            problems.push(format!(
                "{at}: causality {} with variability {} and initial {:?} is not allowed by FMI 2.0",
                v.causality.as_str(),
                v.variability.as_str(),
                initial.map(|i| i.as_str())
            ));
        }
        if v.variability == Variability::Continuous && !matches!(v.ty, ScalarType::Real(_)) {
            problems.push(format!("{at}: only Real variables can be continuous"));
        }
        if let Some(state) = v.derivative_of {
            match vars.iter().find(|s| s.name == state) {
                Some(s)
                    if matches!(s.ty, ScalarType::Real(_))
                        && s.variability == Variability::Continuous => {}
                _ => problems.push(format!(
                    "{at}: derivative of \"{state}\", which is no continuous Real variable"
                )),
            }
        }
        for names in [v.depends_on, v.initial_depends_on].into_iter().flatten() {
            for name in names {
                if index_of(vars, name).is_none() {
                    problems.push(format!("{at}: depends on unknown variable \"{name}\""));
                }
            }
        }
        let is_state = |name: &str| vars.iter().any(|d| d.derivative_of == Some(name));
        let find = |name: &str| vars.iter().find(|x| x.name == name);
        for name in v.depends_on.unwrap_or(&[]) {
            if let Some(d) = find(name)
                && d.causality != Causality::Input
                && !is_state(name)
            {
                problems.push(format!(
                    "{at}: depends on \"{name}\", which is neither an input nor a state"
                ));
            }
        }
        for name in v.initial_depends_on.unwrap_or(&[]) {
            if let Some(d) = find(name)
                && d.causality != Causality::Input
                && d.effective_initial() != Some(Initial::Exact)
            {
                problems.push(format!(
                    "{at}: in Initialization Mode depends on \"{name}\", which is neither an \
                     input nor a variable with initial=\"exact\""
                ));
            }
        }
        if v.depends_on.is_some() && v.causality != Causality::Output && v.derivative_of.is_none() {
            problems.push(format!(
                "{at}: dependencies only mean something for outputs and derivatives"
            ));
        }
    }
    let n_derivatives = vars.iter().filter(|v| v.derivative_of.is_some()).count();
    if info.model_exchange && n_derivatives != info.number_of_continuous_states {
        problems.push(format!(
            "{} state derivatives declared, ModelInfo says {} continuous states",
            n_derivatives, info.number_of_continuous_states
        ));
    }
    let (start, stop, step) = info.default_experiment;
    if !(start.is_finite() && stop > start && step > 0.0 && step <= stop - start) {
        problems.push(format!(
            "default experiment ({start}, {stop}, {step}) is not sane"
        ));
    }
    problems
}
