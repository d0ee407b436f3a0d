//! Checks every FMU crate runs in its tests: the committed modelDescription.xml equals the
//! render of the table, the table is sound, and the model's start values are the table's.

use std::path::Path;

use crate::model::Fmi2Model;
use crate::vars::ScalarType;
use crate::xml;

/// Compares `path` with the render of `M`; with `UPDATE_MODEL_DESCRIPTION=1` in the environment
/// it rewrites the file instead. Returns an error text that says how to fix a difference.
pub fn check_model_description<M: Fmi2Model>(path: &Path) -> Result<(), String> {
    let problems = xml::check::<M>();
    if !problems.is_empty() {
        return Err(format!(
            "variable table problems:\n  {}",
            problems.join("\n  ")
        ));
    }
    let rendered = xml::render::<M>();
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some_and(|v| v == "1") {
        std::fs::write(path, &rendered)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        return Ok(());
    }
    let committed = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    if committed != rendered {
        let line = committed
            .lines()
            .zip(rendered.lines())
            .position(|(a, b)| a != b)
            .map(|i| i + 1)
            .unwrap_or_else(|| committed.lines().count().min(rendered.lines().count()) + 1);
        return Err(format!(
            "{} differs from the variable table (first difference at line {line}); run the tests \
             with UPDATE_MODEL_DESCRIPTION=1 to regenerate it, and commit the result",
            path.display()
        ));
    }
    Ok(())
}

/// Checks that a freshly instantiated model reports every start value of the table.
pub fn check_start_values<M: Fmi2Model>() -> Result<(), String> {
    let mut model = M::instantiate();
    let mut problems = Vec::new();
    for v in M::VARIABLES {
        let mismatch = match v.ty {
            ScalarType::Real(Some(s)) => match model.get_real(v.vr) {
                Ok(x) if x.to_bits() == s.to_bits() => None,
                other => Some(format!("{other:?} vs start {s}")),
            },
            ScalarType::Integer(Some(s)) => match model.get_integer(v.vr) {
                Ok(x) if x == s => None,
                other => Some(format!("{other:?} vs start {s}")),
            },
            ScalarType::Boolean(Some(s)) => match model.get_boolean(v.vr) {
                Ok(x) if x == s => None,
                other => Some(format!("{other:?} vs start {s}")),
            },
            _ => None,
        };
        if let Some(m) = mismatch {
            problems.push(format!("{}: {m}", v.name));
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "start values differ from the table:\n  {}",
            problems.join("\n  ")
        ))
    }
}
