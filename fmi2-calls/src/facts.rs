//! What the call generator knows about an FMU: its GUID, interfaces, number of states and
//! variables, taken from the model type (in-process) or from its modelDescription.xml (loaded).

use fmi2_export::Fmi2Model;
use fmi2_export::vars::{ScalarType, TypeKind};
use quick_xml::events::Event;

/// One variable: value reference, type and start value (as f64 for every type).
#[derive(Clone, Debug, PartialEq)]
pub struct VariableFacts {
    /// Value reference.
    pub vr: u32,
    /// Type.
    pub kind: TypeKind,
    /// Start value, Integer and Boolean converted to f64.
    pub start: Option<f64>,
    /// Whether the causality is `input`.
    pub input: bool,
}

/// The facts about an FMU the call generator uses.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelFacts {
    /// `modelIdentifier`.
    pub model_identifier: String,
    /// `guid`.
    pub guid: String,
    /// Whether Co-Simulation is offered.
    pub co_simulation: bool,
    /// Whether Model Exchange is offered.
    pub model_exchange: bool,
    /// Number of continuous states.
    pub number_of_continuous_states: usize,
    /// Every variable, by value reference.
    pub variables: Vec<VariableFacts>,
}

impl ModelFacts {
    /// The facts of model type `M` (the same the layer renders into its modelDescription.xml).
    pub fn of<M: Fmi2Model>() -> Self {
        let variables = M::VARIABLES
            .iter()
            .map(|v| VariableFacts {
                vr: v.vr,
                kind: v.ty.kind(),
                start: match v.ty {
                    ScalarType::Real(s) => s,
                    ScalarType::Integer(s) => s.map(f64::from),
                    ScalarType::Boolean(s) => s.map(|b| f64::from(u8::from(b))),
                },
                input: v.causality == fmi2_export::Causality::Input,
            })
            .collect();
        ModelFacts {
            model_identifier: M::INFO.model_identifier.to_string(),
            guid: fmi2_export::xml::guid::<M>().to_string(),
            co_simulation: M::INFO.co_simulation,
            model_exchange: M::INFO.model_exchange,
            number_of_continuous_states: M::INFO.number_of_continuous_states,
            variables,
        }
    }

    /// The facts read from a modelDescription.xml (what an importer knows).
    pub fn from_model_description(xml: &str) -> Result<Self, String> {
        let mut reader = quick_xml::Reader::from_str(xml);
        let mut facts = ModelFacts {
            model_identifier: String::new(),
            guid: String::new(),
            co_simulation: false,
            model_exchange: false,
            number_of_continuous_states: 0,
            variables: Vec::new(),
        };
        let mut vr: Option<u32> = None;
        let mut input = false;
        let mut in_derivatives = false;
        loop {
            let event = reader
                .read_event()
                .map_err(|e| format!("modelDescription.xml: {e}"))?;
            let (element, is_start) = match &event {
                Event::Start(e) => (e.clone(), true),
                Event::Empty(e) => (e.clone(), false),
                Event::End(e) => {
                    let name = e.name();
                    match name.as_ref() {
                        "Derivatives" => in_derivatives = false,
                        "ScalarVariable" => vr = None,
                        _ => {}
                    }
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let attributes: Vec<(String, String)> = element
                .attributes()
                .flatten()
                .map(|a| {
                    let key: &str = a.key.as_ref();
                    let value = a
                        .normalized_value(quick_xml::XmlVersion::Explicit1_0)
                        .map(|v| v.into_owned())
                        .unwrap_or_default();
                    (key.to_string(), value)
                })
                .collect();
            let attribute = |name: &str| {
                attributes
                    .iter()
                    .find(|(k, _)| k == name)
                    .map(|(_, v)| v.clone())
            };
            let name = element.name();
            match name.as_ref() {
                "fmiModelDescription" => facts.guid = attribute("guid").unwrap_or_default(),
                "CoSimulation" => {
                    facts.co_simulation = true;
                    facts.model_identifier = attribute("modelIdentifier").unwrap_or_default();
                }
                "ModelExchange" => {
                    facts.model_exchange = true;
                    facts.model_identifier = attribute("modelIdentifier").unwrap_or_default();
                }
                "ScalarVariable" => {
                    vr = attribute("valueReference").and_then(|v| v.parse().ok());
                    input = attribute("causality").as_deref() == Some("input");
                }
                kind @ ("Real" | "Integer" | "Boolean" | "String") if vr.is_some() => {
                    let kind = match kind {
                        "Real" => TypeKind::Real,
                        "Integer" => TypeKind::Integer,
                        "Boolean" => TypeKind::Boolean,
                        _ => TypeKind::String,
                    };
                    let start = attribute("start").and_then(|s| match s.as_str() {
                        "true" => Some(1.0),
                        "false" => Some(0.0),
                        other => other.parse().ok(),
                    });
                    facts.variables.push(VariableFacts {
                        vr: vr.take().unwrap_or_default(),
                        kind,
                        start,
                        input,
                    });
                }
                "Derivatives" => in_derivatives = is_start,
                "Unknown" if in_derivatives => facts.number_of_continuous_states += 1,
                _ => {}
            }
        }
        if facts.guid.is_empty() || facts.model_identifier.is_empty() {
            return Err("modelDescription.xml has no guid or no modelIdentifier".into());
        }
        facts.variables.sort_by_key(|v| v.vr);
        Ok(facts)
    }

    /// The value references of type `kind`.
    pub fn value_references(&self, kind: TypeKind) -> Vec<u32> {
        self.variables
            .iter()
            .filter(|v| v.kind == kind)
            .map(|v| v.vr)
            .collect()
    }

    /// The variable with value reference `vr`.
    pub fn variable(&self, vr: u32) -> Option<&VariableFacts> {
        self.variables.iter().find(|v| v.vr == vr)
    }
}
