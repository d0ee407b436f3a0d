//! The variable table of the controller FMU: the single source of truth of
//! `modelDescription/it2flc_controller.xml` (a test renders and compares it).

use fmi2_export::{Causality, VarSpec, variables};

const IN: Causality = Causality::Input;
const OUT: Causality = Causality::Output;
const PAR: Causality = Causality::Parameter;

const fn input(name: &'static str, unit: &'static str, description: &'static str) -> VarSpec {
    VarSpec::real(name, IN)
        .start(0.0)
        .unit(unit)
        .description(description)
}

/// Outputs are held over the communication step (sampled controller): discrete, and with no
/// direct feedthrough from the inputs at a communication point (docs/model.md 4.2 timing). In
/// Initialization Mode they depend on the inputs and the parameters (attribute left out: all
/// knowns).
const fn output(name: &'static str, unit: &'static str, description: &'static str) -> VarSpec {
    VarSpec::real(name, OUT)
        .variability(fmi2_export::Variability::Discrete)
        .unit(unit)
        .description(description)
        .depends_on(&[])
}

const fn gain(
    name: &'static str,
    start: f64,
    unit: &'static str,
    description: &'static str,
) -> VarSpec {
    VarSpec::real(name, PAR)
        .start(start)
        .unit(unit)
        .tunable()
        .description(description)
}

const fn fixed(
    name: &'static str,
    start: f64,
    unit: &'static str,
    description: &'static str,
) -> VarSpec {
    VarSpec::real(name, PAR)
        .start(start)
        .unit(unit)
        .description(description)
}

variables! {
    /// Value references of the controller FMU.
    pub enum Vr {
        QRef1 => input("q_ref_1", "rad", "desired angle of joint 1"),
        QRef2 => input("q_ref_2", "rad", "desired angle of joint 2"),
        QRef3 => input("q_ref_3", "rad", "desired angle of joint 3"),
        QdRef1 => input("qd_ref_1", "rad/s", "desired rate of joint 1"),
        QdRef2 => input("qd_ref_2", "rad/s", "desired rate of joint 2"),
        QdRef3 => input("qd_ref_3", "rad/s", "desired rate of joint 3"),
        Q1 => input("q_1", "rad", "measured angle of joint 1"),
        Q2 => input("q_2", "rad", "measured angle of joint 2"),
        Q3 => input("q_3", "rad", "measured angle of joint 3"),
        Qd1 => input("qd_1", "rad/s", "measured rate of joint 1"),
        Qd2 => input("qd_2", "rad/s", "measured rate of joint 2"),
        Qd3 => input("qd_3", "rad/s", "measured rate of joint 3"),
        Tau1 => output("tau_1", "N.m", "joint torque command 1, held over the step"),
        Tau2 => output("tau_2", "N.m", "joint torque command 2, held over the step"),
        Tau3 => output("tau_3", "N.m", "joint torque command 3, held over the step"),
        U1 => output("U_1", "1", "fuzzy core output of joint 1 (Eq. 15), 0 in PID mode"),
        U2 => output("U_2", "1", "fuzzy core output of joint 2 (Eq. 15), 0 in PID mode"),
        U3 => output("U_3", "1", "fuzzy core output of joint 3 (Eq. 15), 0 in PID mode"),
        Mode => VarSpec::integer("mode", PAR).start_int(0).description("0: PID-type IT2 fuzzy controller, 1: plain PID"),
        Alpha => fixed("alpha", 0.5, "1", "blurring degree of the input sets, in [0, 1] (0: type-1)"),
        Ku => gain("Ku", 44.0, "N.m", "output scaling factor"),
        Kp => gain("Kp", 10.2423, "1/rad", "error scaling factor, E = clamp(Kp e)"),
        Kd => gain("Kd", 0.2419, "s/rad", "error-rate scaling factor, Ed = clamp(Kd ed)"),
        Ki => gain("Ki", 0.3440, "1/s", "integral gain on U"),
        Ka => gain("Ka", 0.7715, "1", "proportional gain on U"),
        C1 => fixed("c_1", -1.0, "1", "centre of output set Y1"),
        C2 => fixed("c_2", -1.0 / 3.0, "1", "centre of output set Y2"),
        C3 => fixed("c_3", 1.0 / 3.0, "1", "centre of output set Y3"),
        C4 => fixed("c_4", 1.0, "1", "centre of output set Y4"),
        TypeReducer => VarSpec::integer("type_reducer", PAR).start_int(0).description("type reducer: 0 Karnik-Mendel, 1 enhanced KM, 2 EIASC, 3 Nie-Tan"),
        TauMax => gain("tau_max", 100.0, "N.m", "torque limit, |tau| <= tau_max"),
        PidKp => gain("pid_Kp", 2000.0, "N.m/rad", "PID mode: proportional gain"),
        PidKi => gain("pid_Ki", 0.0, "N.m/(rad.s)", "PID mode: integral gain"),
        PidKd => gain("pid_Kd", 60.0, "N.m.s/rad", "PID mode: derivative gain"),
    }
}
