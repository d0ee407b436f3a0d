//! The variable table of the faulty FMU: the single source of truth of
//! `modelDescription/faulty.xml` (a test renders and compares it).

use fmi2_export::{Causality, ModelError, VarSpec, variables};

use crate::model::{Fault, Faulty};

variables! {
    /// Value references of the faulty FMU.
    pub enum Vr for Faulty {
        U => VarSpec::real("u", Causality::Input)
            .start(0.0)
            .description("the value passed through")
            => (u),
        Y => VarSpec::real("y", Causality::Output)
            .description("y = u (direct feedthrough), until the fault")
            .depends_on(&["u"])
            .initial_depends_on(&["u"])
            => (get |m| Ok(if m.nan { f64::NAN } else { m.u })),
        FaultKind => VarSpec::integer("fault", Causality::Parameter)
            .start_int(0)
            .description("the fault: 0 none, 1 fmi2Error, 2 fmi2Discard, 3 NaN output, 4 sleep, 5 abort, 6 segfault")
            => (get |m| Ok(m.fault.code()), set |m, x: i32| {
                m.fault = Fault::from_code(x)
                    .ok_or_else(|| ModelError::error(format!("fault = {x}: not one of 0..=6")))?;
                Ok(())
            }),
        FaultStep => VarSpec::integer("fault_step", Causality::Parameter)
            .start_int(0)
            .description("the first communication step (0-based doStep count) at which the fault may fire")
            => (fault_step),
        Threshold => VarSpec::real("threshold", Causality::Parameter)
            .start(0.0)
            .description("the fault fires only at a step whose input |u| is at least this")
            => (threshold),
        SleepSeconds => VarSpec::real("sleep_seconds", Causality::Parameter)
            .start(60.0)
            .unit("s")
            .description("how long fault 4 sleeps in fmi2DoStep")
            => (sleep_seconds),
    }
}
