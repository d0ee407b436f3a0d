//! The variable table of the faulty FMU: the single source of truth of
//! `modelDescription/faulty.xml` (a test renders and compares it).

use fmi2_export::{Causality, VarSpec, variables};

variables! {
    /// Value references of the faulty FMU.
    pub enum Vr {
        U => VarSpec::real("u", Causality::Input)
            .start(0.0)
            .description("the value passed through"),
        Y => VarSpec::real("y", Causality::Output)
            .description("y = u (direct feedthrough), until the fault")
            .depends_on(&["u"])
            .initial_depends_on(&["u"]),
        FaultKind => VarSpec::integer("fault", Causality::Parameter)
            .start_int(0)
            .description("the fault: 0 none, 1 fmi2Error, 2 fmi2Discard, 3 NaN output, 4 sleep, 5 abort, 6 segfault"),
        FaultStep => VarSpec::integer("fault_step", Causality::Parameter)
            .start_int(0)
            .description("the first communication step (0-based doStep count) at which the fault may fire"),
        Threshold => VarSpec::real("threshold", Causality::Parameter)
            .start(0.0)
            .description("the fault fires only at a step whose input |u| is at least this"),
        SleepSeconds => VarSpec::real("sleep_seconds", Causality::Parameter)
            .start(60.0)
            .unit("s")
            .description("how long fault 4 sleeps in fmi2DoStep"),
    }
}
