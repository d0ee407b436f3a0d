//! The variable table of the reference FMU: the single source of truth of
//! `modelDescription/delta_trajectory.xml` (a test renders and compares it).

use fmi2_export::{Causality, VarSpec, variables};

use crate::model::DeltaTrajectory;

/// The geometry the joint reference is inverted for.
const GEOMETRY: &[&str] = &["R_base", "r_platform", "l_arm", "l_rod"];

/// A joint reference output: a function of time only (no inputs), in Initialization Mode of
/// the geometry.
const fn joint(name: &'static str, unit: &'static str, description: &'static str) -> VarSpec {
    VarSpec::real(name, Causality::Output)
        .unit(unit)
        .description(description)
        .depends_on(&[])
        .initial_depends_on(GEOMETRY)
}

/// A platform path output: a function of time only, whatever the geometry.
const fn platform(name: &'static str, description: &'static str) -> VarSpec {
    VarSpec::real(name, Causality::Output)
        .unit("m")
        .description(description)
        .depends_on(&[])
        .initial_depends_on(&[])
}

const fn length(name: &'static str, start: f64, description: &'static str) -> VarSpec {
    VarSpec::real(name, Causality::Parameter)
        .start(start)
        .unit("m")
        .description(description)
}

variables! {
    /// Value references of the reference FMU.
    pub enum Vr for DeltaTrajectory {
        QRef1 => joint("q_ref_1", "rad", "reference angle of joint 1, IK of the desired platform position")
            => (get |m| Ok(m.sample()?[0])),
        QRef2 => joint("q_ref_2", "rad", "reference angle of joint 2")
            => (get |m| Ok(m.sample()?[1])),
        QRef3 => joint("q_ref_3", "rad", "reference angle of joint 3")
            => (get |m| Ok(m.sample()?[2])),
        QdRef1 => joint("qd_ref_1", "rad/s", "reference rate of joint 1, J^-1 Xdot")
            => (get |m| Ok(m.sample()?[3])),
        QdRef2 => joint("qd_ref_2", "rad/s", "reference rate of joint 2")
            => (get |m| Ok(m.sample()?[4])),
        QdRef3 => joint("qd_ref_3", "rad/s", "reference rate of joint 3")
            => (get |m| Ok(m.sample()?[5])),
        XRef => platform("x_ref", "desired platform x: 0.1 cos(pi/2 t + pi) + 0.1 (Eq. 16)")
            => (get |m| Ok(m.sample()?[6])),
        YRef => platform("y_ref", "desired platform y: 0.1 sin(pi/2 t + pi)")
            => (get |m| Ok(m.sample()?[7])),
        ZRef => platform("z_ref", "desired platform z: -0.025 sin(2 pi t) - 0.6769")
            => (get |m| Ok(m.sample()?[8])),
        RBase => length("R_base", 0.200, "base radius the reference is inverted for, centre to shoulder axis")
            => (params.geometry.r_base),
        RPlatform => length("r_platform", 0.045, "platform radius the reference is inverted for")
            => (params.geometry.r_platform),
        LArm => length("l_arm", 0.350, "active arm length the reference is inverted for")
            => (params.geometry.l_arm),
        LRod => length("l_rod", 0.750, "passive rod length the reference is inverted for")
            => (params.geometry.l_rod),
    }
}
