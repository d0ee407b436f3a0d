//! The variable table of the events FMU: the single source of truth of
//! `modelDescription/events.xml` (a test renders and compares it).

use fmi2_export::{Causality, VarSpec, variables};

use crate::model::Events;

const PAR: Causality = Causality::Parameter;

variables! {
    /// Value references of the events FMU.
    pub enum Vr for Events {
        H => VarSpec::real("h", Causality::Output)
            .unit("m")
            .description("height of the ball (continuous state)")
            .depends_on(&[])
            .initial_depends_on(&["h0"])
            => (get |m| Ok(m.x[0])),
        V => VarSpec::real("v", Causality::Output)
            .unit("m/s")
            .description("velocity of the ball, upwards positive (continuous state)")
            .depends_on(&[])
            .initial_depends_on(&[])
            => (get |m| Ok(m.x[1])),
        DerH => VarSpec::real("der(h)", Causality::Local)
            .unit("m/s")
            .derivative_of("h")
            .depends_on(&["v"])
            .initial_depends_on(&[])
            .description("rate of the height")
            => (get |m| Ok(m.x[1])),
        DerV => VarSpec::real("der(v)", Causality::Local)
            .unit("m/s2")
            .derivative_of("v")
            .depends_on(&[])
            .initial_depends_on(&["g"])
            .description("acceleration: -g in flight, 0 at rest")
            => (get |m| Ok(m.acceleration())),
        Bounces => VarSpec::integer("bounces", Causality::Output)
            .description("number of bounces so far (state events)")
            .depends_on(&[])
            .initial_depends_on(&[])
            => (get |m| Ok(m.bounces)),
        BounceTime => VarSpec::real("bounce_time", Causality::Output)
            .unit("s")
            .variability(fmi2_export::Variability::Discrete)
            .description("time of the last bounce as the importer located it (-1 before the first)")
            .depends_on(&[])
            .initial_depends_on(&[])
            => (get |m| Ok(m.bounce_time)),
        BounceSpeed => VarSpec::real("bounce_speed", Causality::Output)
            .unit("m/s")
            .variability(fmi2_export::Variability::Discrete)
            .description("upward velocity right after the last bounce (0 before the first)")
            .depends_on(&[])
            .initial_depends_on(&[])
            => (get |m| Ok(m.bounce_speed)),
        Stair => VarSpec::real("stair", Causality::Output)
            .variability(fmi2_export::Variability::Discrete)
            .description("the stair: k after the k-th time event at k * stair_period")
            .depends_on(&[])
            .initial_depends_on(&[])
            => (get |m| Ok(m.stair as f64)),
        StairTime => VarSpec::real("stair_time", Causality::Output)
            .unit("s")
            .variability(fmi2_export::Variability::Discrete)
            .description("time of the last stair event as the importer reached it (-1 before the first)")
            .depends_on(&[])
            .initial_depends_on(&[])
            => (get |m| Ok(m.stair_time)),
        Apexes => VarSpec::integer("apexes", Causality::Output)
            .description("step events handled: one per apex of the ball (v turned negative in a completed integrator step)")
            .depends_on(&[])
            .initial_depends_on(&[])
            => (get |m| Ok(m.apexes)),
        H0 => VarSpec::real("h0", PAR).start(1.0).unit("m")
            .description("initial height (> 0), at rest")
            => (h0),
        E => VarSpec::real("e", PAR).start(0.7).unit("1")
            .description("coefficient of restitution, in (0, 1)")
            => (e),
        G => VarSpec::real("g", PAR).start(9.81).unit("m/s2")
            .description("gravity (> 0)")
            => (g),
        VMin => VarSpec::real("v_min", PAR).start(0.1).unit("m/s")
            .description("a bounce that leaves the ball slower than this makes it rest (h = v = 0, no more events)")
            => (v_min),
        StairPeriod => VarSpec::real("stair_period", PAR).start(0.5).unit("s")
            .description("the stair steps up by 1 at every multiple of this (> 0) after the start time")
            => (stair_period),
        MaxBounces => VarSpec::integer("max_bounces", PAR).start_int(0)
            .description("at this bounce the FMU asks to terminate the simulation (0: never)")
            => (max_bounces),
        SingularAt => VarSpec::real("singular_at", PAR).start(-1.0).unit("s")
            .description("test of the importer's errors: when positive, der(v) gains 1 / (singular_at - time)^2, which no step size can follow near that time")
            => (singular_at),
        EndlessEvents => VarSpec::integer("endless_events", PAR).start_int(0)
            .description("test of the importer's errors: 1 makes every event iteration ask for another one")
            => (endless_events),
    }
}
