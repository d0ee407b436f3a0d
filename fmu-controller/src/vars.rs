//! The variable table of the controller FMU: the single source of truth of
//! `modelDescription/it2flc_controller.xml` (a test renders and compares it).

use fmi2_export::{Causality, VarSpec, variables};

use crate::model::Controller;
use crate::params::{mode_code, mode_from_code, type_reducer_code, type_reducer_from_code};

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
    pub enum Vr for Controller {
        QRef1 => input("q_ref_1", "rad", "desired angle of joint 1")
            => (inputs.q_ref[0]),
        QRef2 => input("q_ref_2", "rad", "desired angle of joint 2")
            => (inputs.q_ref[1]),
        QRef3 => input("q_ref_3", "rad", "desired angle of joint 3")
            => (inputs.q_ref[2]),
        QdRef1 => input("qd_ref_1", "rad/s", "desired rate of joint 1")
            => (inputs.qd_ref[0]),
        QdRef2 => input("qd_ref_2", "rad/s", "desired rate of joint 2")
            => (inputs.qd_ref[1]),
        QdRef3 => input("qd_ref_3", "rad/s", "desired rate of joint 3")
            => (inputs.qd_ref[2]),
        Q1 => input("q_1", "rad", "measured angle of joint 1")
            => (inputs.q[0]),
        Q2 => input("q_2", "rad", "measured angle of joint 2")
            => (inputs.q[1]),
        Q3 => input("q_3", "rad", "measured angle of joint 3")
            => (inputs.q[2]),
        Qd1 => input("qd_1", "rad/s", "measured rate of joint 1")
            => (inputs.qd[0]),
        Qd2 => input("qd_2", "rad/s", "measured rate of joint 2")
            => (inputs.qd[1]),
        Qd3 => input("qd_3", "rad/s", "measured rate of joint 3")
            => (inputs.qd[2]),
        Tau1 => output("tau_1", "N.m", "joint torque command 1, held over the step")
            => (get |m| m.output(0)),
        Tau2 => output("tau_2", "N.m", "joint torque command 2, held over the step")
            => (get |m| m.output(1)),
        Tau3 => output("tau_3", "N.m", "joint torque command 3, held over the step")
            => (get |m| m.output(2)),
        U1 => output("U_1", "1", "fuzzy core output of joint 1 (Eq. 15), 0 in PID mode")
            => (get |m| m.output(3)),
        U2 => output("U_2", "1", "fuzzy core output of joint 2 (Eq. 15), 0 in PID mode")
            => (get |m| m.output(4)),
        U3 => output("U_3", "1", "fuzzy core output of joint 3 (Eq. 15), 0 in PID mode")
            => (get |m| m.output(5)),
        Mode => VarSpec::integer("mode", PAR).start_int(0).description("0: PID-type IT2 fuzzy controller, 1: plain PID")
            => (get |m| Ok(mode_code(m.params().mode)), set |m, x| { let mode = mode_from_code(x)?; m.with_params(|p| p.mode = mode) }),
        Alpha => fixed("alpha", 0.5, "1", "blurring degree of the input sets, in [0, 1] (0: type-1)")
            => (get |m| Ok(m.params().alpha), set |m, x| m.with_params(|p| p.alpha = x)),
        Ku => gain("Ku", 44.0, "N.m", "output scaling factor")
            => (get |m| Ok(m.params().ku), set |m, x| m.with_params(|p| p.ku = x)),
        Kp => gain("Kp", 10.2423, "1/rad", "error scaling factor, E = clamp(Kp e)")
            => (get |m| Ok(m.params().kp), set |m, x| m.with_params(|p| p.kp = x)),
        Kd => gain("Kd", 0.2419, "s/rad", "error-rate scaling factor, Ed = clamp(Kd ed)")
            => (get |m| Ok(m.params().kd), set |m, x| m.with_params(|p| p.kd = x)),
        Ki => gain("Ki", 0.3440, "1/s", "integral gain on U")
            => (get |m| Ok(m.params().ki), set |m, x| m.with_params(|p| p.ki = x)),
        Ka => gain("Ka", 0.7715, "1", "proportional gain on U")
            => (get |m| Ok(m.params().ka), set |m, x| m.with_params(|p| p.ka = x)),
        C1 => fixed("c_1", -1.0, "1", "centre of output set Y1")
            => (get |m| Ok(m.params().centres[0]), set |m, x| m.with_params(|p| p.centres[0] = x)),
        C2 => fixed("c_2", -1.0 / 3.0, "1", "centre of output set Y2")
            => (get |m| Ok(m.params().centres[1]), set |m, x| m.with_params(|p| p.centres[1] = x)),
        C3 => fixed("c_3", 1.0 / 3.0, "1", "centre of output set Y3")
            => (get |m| Ok(m.params().centres[2]), set |m, x| m.with_params(|p| p.centres[2] = x)),
        C4 => fixed("c_4", 1.0, "1", "centre of output set Y4")
            => (get |m| Ok(m.params().centres[3]), set |m, x| m.with_params(|p| p.centres[3] = x)),
        TypeReducer => VarSpec::integer("type_reducer", PAR).start_int(0).description("type reducer: 0 Karnik-Mendel, 1 enhanced KM, 2 EIASC, 3 Nie-Tan")
            => (get |m| Ok(type_reducer_code(m.params().type_reducer)), set |m, x| { let reducer = type_reducer_from_code(x)?; m.with_params(|p| p.type_reducer = reducer) }),
        TauMax => gain("tau_max", 100.0, "N.m", "torque limit, |tau| <= tau_max")
            => (get |m| Ok(m.params().tau_max), set |m, x| m.with_params(|p| p.tau_max = x)),
        PidKp => gain("pid_Kp", 2000.0, "N.m/rad", "PID mode: proportional gain")
            => (get |m| Ok(m.params().pid_kp), set |m, x| m.with_params(|p| p.pid_kp = x)),
        PidKi => gain("pid_Ki", 0.0, "N.m/(rad.s)", "PID mode: integral gain")
            => (get |m| Ok(m.params().pid_ki), set |m, x| m.with_params(|p| p.pid_ki = x)),
        PidKd => gain("pid_Kd", 60.0, "N.m.s/rad", "PID mode: derivative gain")
            => (get |m| Ok(m.params().pid_kd), set |m, x| m.with_params(|p| p.pid_kd = x)),
    }
}
