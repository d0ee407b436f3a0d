//! The variable table of the plant FMU: the single source of truth of
//! `modelDescription/delta_robot.xml` (a test renders and compares it).

use delta::sensor::SensorNoise;
use fmi2_export::{Causality, ModelError, VarSpec, variables};

use crate::model::{DeltaRobot, err};

const PAR: Causality = Causality::Parameter;

const fn torque(name: &'static str, description: &'static str) -> VarSpec {
    VarSpec::real(name, Causality::Input)
        .start(0.0)
        .unit("N.m")
        .description(description)
}

/// A state that is also an output: no direct dependency on any input (ModelStructure
/// `dependencies=""`, as the Reference FMUs write states), its initial value from a parameter
/// and, in Co-Simulation, the sensor noise (docs/model.md section 2.6).
const fn state(
    name: &'static str,
    unit: &'static str,
    from: &'static [&'static str],
    description: &'static str,
) -> VarSpec {
    VarSpec::real(name, Causality::Output)
        .unit(unit)
        .description(description)
        .depends_on(&[])
        .initial_depends_on(from)
}

const fn position(name: &'static str, description: &'static str) -> VarSpec {
    VarSpec::real(name, Causality::Output)
        .unit("m")
        .description(description)
        .depends_on(&["q_1", "q_2", "q_3"])
}

const ALL_KNOWNS: &[&str] = &[
    "q_1", "q_2", "q_3", "qd_1", "qd_2", "qd_3", "tau_1", "tau_2", "tau_3",
];

const fn der_q(
    name: &'static str,
    of: &'static str,
    rate: &'static [&'static str],
    initial_rate: &'static [&'static str],
) -> VarSpec {
    VarSpec::real(name, Causality::Local)
        .unit("rad/s")
        .derivative_of(of)
        .depends_on(rate)
        .initial_depends_on(initial_rate)
        .description("joint rate (derivative of the joint angle)")
}

const fn der_qd(name: &'static str, of: &'static str) -> VarSpec {
    VarSpec::real(name, Causality::Local)
        .unit("rad/s2")
        .derivative_of(of)
        .depends_on(ALL_KNOWNS)
        .description("joint acceleration from the forward dynamics (Eq. 1)")
}

const fn param(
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
    /// Value references of the plant FMU.
    pub enum Vr for DeltaRobot {
        Tau1 => torque("tau_1", "joint torque 1 (joint side)")
            => (tau[0]),
        Tau2 => torque("tau_2", "joint torque 2 (joint side)")
            => (tau[1]),
        Tau3 => torque("tau_3", "joint torque 3 (joint side)")
            => (tau[2]),
        Q1 => state("q_1", "rad", &["q0_1", "q_noise", "seed"], "joint angle 1, below the base plane positive; Co-Simulation: plus q_noise sensor noise")
            => (get |m| Ok(m.output(0))),
        Q2 => state("q_2", "rad", &["q0_2", "q_noise", "seed"], "joint angle 2; Co-Simulation: plus q_noise sensor noise")
            => (get |m| Ok(m.output(1))),
        Q3 => state("q_3", "rad", &["q0_3", "q_noise", "seed"], "joint angle 3; Co-Simulation: plus q_noise sensor noise")
            => (get |m| Ok(m.output(2))),
        Qd1 => state("qd_1", "rad/s", &["qd0_1", "qd_noise", "seed"], "joint rate 1; Co-Simulation: plus qd_noise sensor noise")
            => (get |m| Ok(m.output(3))),
        Qd2 => state("qd_2", "rad/s", &["qd0_2", "qd_noise", "seed"], "joint rate 2; Co-Simulation: plus qd_noise sensor noise")
            => (get |m| Ok(m.output(4))),
        Qd3 => state("qd_3", "rad/s", &["qd0_3", "qd_noise", "seed"], "joint rate 3; Co-Simulation: plus qd_noise sensor noise")
            => (get |m| Ok(m.output(5))),
        X => position("x", "platform centre x (forward kinematics)")
            => (get |m| m.platform(0)),
        Y => position("y", "platform centre y")
            => (get |m| m.platform(1)),
        Z => position("z", "platform centre z (below the base: negative)")
            => (get |m| m.platform(2)),
        DerQ1 => der_q("der(q_1)", "q_1", &["qd_1"], &["qd0_1"])
            => (get |m| Ok(m.plant.state.qd[0])),
        DerQ2 => der_q("der(q_2)", "q_2", &["qd_2"], &["qd0_2"])
            => (get |m| Ok(m.plant.state.qd[1])),
        DerQ3 => der_q("der(q_3)", "q_3", &["qd_3"], &["qd0_3"])
            => (get |m| Ok(m.plant.state.qd[2])),
        DerQd1 => der_qd("der(qd_1)", "qd_1")
            => (get |m| m.acceleration(0)),
        DerQd2 => der_qd("der(qd_2)", "qd_2")
            => (get |m| m.acceleration(1)),
        DerQd3 => der_qd("der(qd_3)", "qd_3")
            => (get |m| m.acceleration(2)),
        RBase => param("R_base", 0.200, "m", "base radius, centre to shoulder axis")
            => (plant.params.geometry.r_base),
        RPlatform => param("r_platform", 0.045, "m", "platform radius, centre to rod joint")
            => (plant.params.geometry.r_platform),
        LArm => param("l_arm", 0.350, "m", "active arm length")
            => (plant.params.geometry.l_arm),
        LRod => param("l_rod", 0.750, "m", "passive rod length")
            => (plant.params.geometry.l_rod),
        MArm => param("m_arm", 0.80, "kg", "one active arm")
            => (plant.params.m_arm),
        LArmCom => param("l_arm_com", 0.15, "m", "arm centre of mass from the joint axis")
            => (plant.params.l_arm_com),
        IArm => param("I_arm", 0.026, "kg.m2", "arm about the joint axis")
            => (plant.params.i_arm),
        IMotor => param("I_motor", 0.036, "kg.m2", "rotor and reducer reflected to the joint")
            => (plant.params.i_motor),
        MRod => param("m_rod", 0.100, "kg", "one of the six rods")
            => (plant.params.m_rod),
        RodLumpElbow => param("rod_lump_elbow", 0.5, "1", "share of each rod's mass lumped at the elbow")
            => (plant.params.rod_lump_elbow),
        MPlatform => param("m_platform", 0.50, "kg", "travelling plate and gripper")
            => (plant.params.m_platform),
        MPayload => param("m_payload", 1.00, "kg", "payload")
            => (plant.params.m_payload),
        Fv => param("Fv", 0.25, "N.m.s/rad", "viscous friction per joint")
            => (plant.params.fv),
        Fc => param("Fc", 0.45, "N.m", "Coulomb friction per joint")
            => (plant.params.fc),
        EpsSgn => param("eps_sgn", 0.01, "rad/s", "width of the smoothed sign tanh(qd/eps_sgn); <= 0: pure sign")
            => (plant.params.eps_sgn),
        G => param("g", 9.81, "m/s2", "gravity, along -z")
            => (plant.params.g),
        Q01 => param("q0_1", delta::DEFAULT_Q0, "rad", "initial angle of joint 1 (default: IK of (0, 0, -0.6769))")
            => (q0[0], set |m, x| m.set_initial_state(|s| s.q[0] = x)),
        Q02 => param("q0_2", delta::DEFAULT_Q0, "rad", "initial angle of joint 2")
            => (q0[1], set |m, x| m.set_initial_state(|s| s.q[1] = x)),
        Q03 => param("q0_3", delta::DEFAULT_Q0, "rad", "initial angle of joint 3")
            => (q0[2], set |m, x| m.set_initial_state(|s| s.q[2] = x)),
        Qd01 => param("qd0_1", 0.0, "rad/s", "initial rate of joint 1")
            => (qd0[0], set |m, x| m.set_initial_state(|s| s.qd[0] = x)),
        Qd02 => param("qd0_2", 0.0, "rad/s", "initial rate of joint 2")
            => (qd0[1], set |m, x| m.set_initial_state(|s| s.qd[1] = x)),
        Qd03 => param("qd0_3", 0.0, "rad/s", "initial rate of joint 3")
            => (qd0[2], set |m, x| m.set_initial_state(|s| s.qd[2] = x)),
        HMax => param("h_max", delta::DEFAULT_H_MAX, "s", "Co-Simulation: largest RK4 sub-step inside one communication step")
            => (plant.h_max, check |_, x| delta::check_h_max(x).map_err(err)),
        QMin => param("q_min", STOPS.q_min, "rad", "joint end stop: lower limit of every joint angle (-45 deg)")
            => (plant.stops.q_min),
        QMax => param("q_max", STOPS.q_max, "rad", "joint end stop: upper limit of every joint angle (85 deg, arms hanging down)")
            => (plant.stops.q_max),
        KStop => param("k_stop", STOPS.k_stop, "N.m/rad", "joint end stop stiffness, acting only outside [q_min, q_max]")
            => (plant.stops.k_stop),
        DStop => param("d_stop", STOPS.d_stop, "N.m.s/rad", "joint end stop damping, acting only outside [q_min, q_max]")
            => (plant.stops.d_stop),
        QNoise => param("q_noise", 0.0, "rad", "standard deviation of the Gaussian noise on the outputs q_i, drawn afresh at each Co-Simulation communication point; Model Exchange outputs stay noise-free; 0: none")
            => (noise.q_std, check |name, x| SensorNoise::check(name, x).map_err(err)),
        QdNoise => param("qd_noise", 0.0, "rad/s", "standard deviation of the Gaussian noise on the outputs qd_i, drawn afresh at each Co-Simulation communication point; Model Exchange outputs stay noise-free; 0: none")
            => (noise.qd_std, check |name, x| SensorNoise::check(name, x).map_err(err)),
        Seed => VarSpec::integer("seed", PAR).start_int(0).description("seed (>= 0) of the sensor noise generator (xoshiro256**), applied at fmi2ExitInitializationMode")
            => (seed, check |name, x: i32| if x < 0 { Err(ModelError::error(format!("{name} = {x} must be >= 0"))) } else { Ok(()) }),
    }
}

/// The default end stops (the start values of `q_min` .. `d_stop`).
const STOPS: delta::EndStops = delta::EndStops::DEFAULT;
