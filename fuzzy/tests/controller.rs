//! The sampled three-joint controller (docs/model.md 1.1 and 4.2 timing).

use it2_fuzzy::{
    ControllerError, ControllerInputs, ControllerMode, ControllerParams, ControllerState, Param,
    SampledController, TypeReducer,
};

fn inputs_e_ed(e: [f64; 3], ed: [f64; 3]) -> ControllerInputs {
    // q_ref = 0.1 + e, q = 0.1; qd_ref = ed - 0.2, qd = -0.2
    ControllerInputs {
        q_ref: e.map(|x| 0.1 + x),
        qd_ref: ed.map(|x| x - 0.2),
        q: [0.1; 3],
        qd: [-0.2; 3],
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn defaults_are_the_model_defaults() {
    let p = ControllerParams::default();
    assert_eq!(p.mode, ControllerMode::FuzzyPid);
    assert_eq!(p.alpha, 0.5);
    assert_eq!(p.ku, 44.0);
    assert_eq!((p.kp, p.kd, p.ki, p.ka), (10.2423, 0.2419, 0.3440, 0.7715));
    assert_eq!(p.centres, [-1.0, -1.0 / 3.0, 1.0 / 3.0, 1.0]);
    assert_eq!(p.type_reducer, TypeReducer::KarnikMendel);
    assert_eq!(p.tau_max, 100.0);
    assert_eq!((p.pid_kp, p.pid_ki, p.pid_kd), (2000.0, 0.0, 60.0));
    assert!(p.validate().is_ok());
    let c = SampledController::default();
    assert_eq!(c.integral(), [0.0; 3]);
    assert_eq!(c.last_outputs(), None);
    // inputs start at 0: zero output
    let out = c.evaluate(&ControllerInputs::default()).unwrap();
    assert_eq!(out.tau, [0.0; 3]);
}

/// Hand-computed three steps at alpha = 0, where U = E/3 + 2 Ed/3 exactly.
/// Kp = Kd = 1, Ku = 2, Ka = 1, Ki = 0.5, h = 0.1.
/// joint 1: (e, ed) = (0.3, 0.6), (0.3, 0), (-0.6, 0)
///   k=0: U = 0.1 + 0.4 = 0.5, tau = 2 (0.5 + 0.5*0)    = 1.0,   I_1 = 0.05
///   k=1: U = 0.1,             tau = 2 (0.1 + 0.5*0.05) = 0.25,  I_2 = 0.06
///   k=2: U = -0.2,            tau = 2 (-0.2 + 0.5*0.06) = -0.34, I_3 = 0.04
/// joint 2: e = ed = 0 always (tau 0); joint 3: (e, ed) = (0, -0.3) always:
///   U = -0.2 every step, tau = 2 (-0.2 + 0.5 I_k), I = 0, -0.02, -0.04, -0.06
#[test]
fn integral_advances_as_in_the_model() {
    let params = ControllerParams {
        alpha: 0.0,
        ku: 2.0,
        kp: 1.0,
        kd: 1.0,
        ki: 0.5,
        ka: 1.0,
        ..ControllerParams::default()
    };
    let mut c = SampledController::new(params).unwrap();
    let h = 0.1;
    let steps = [
        ([0.3, 0.0, 0.0], [0.6, 0.0, -0.3]),
        ([0.3, 0.0, 0.0], [0.0, 0.0, -0.3]),
        ([-0.6, 0.0, 0.0], [0.0, 0.0, -0.3]),
    ];
    let expect_u1 = [0.5, 0.1, -0.2];
    let expect_tau1 = [1.0, 0.25, -0.34];
    let expect_i1 = [0.05, 0.06, 0.04];
    let expect_tau3 = [-0.4, -0.42, -0.44];
    let expect_i3 = [-0.02, -0.04, -0.06];
    for k in 0..3 {
        let inp = inputs_e_ed(steps[k].0, steps[k].1);
        // initialization-like evaluation does not advance
        let before = c.integral();
        let ev = c.evaluate(&inp).unwrap();
        assert_eq!(c.integral(), before);
        let out = c.sample(&inp, h).unwrap();
        assert_eq!(ev, out, "evaluate at I_k equals the sample output");
        assert!(close(out.u[0], expect_u1[k], 1e-12), "k={k} U {}", out.u[0]);
        assert!(
            close(out.tau[0], expect_tau1[k], 1e-12),
            "k={k} tau {}",
            out.tau[0]
        );
        assert!(
            close(c.integral()[0], expect_i1[k], 1e-12),
            "k={k} I {}",
            c.integral()[0]
        );
        assert!(close(out.tau[1], 0.0, 1e-15) && close(out.u[1], 0.0, 1e-15));
        assert!(
            close(out.tau[2], expect_tau3[k], 1e-12),
            "k={k} tau3 {}",
            out.tau[2]
        );
        assert!(close(c.integral()[2], expect_i3[k], 1e-12));
        assert_eq!(c.steps(), k as u64 + 1);
        assert_eq!(c.last_outputs(), Some(out));
    }
    c.reset();
    assert_eq!(c.integral(), [0.0; 3]);
    assert_eq!(c.steps(), 0);
    assert_eq!(c.last_outputs(), None);
}

#[test]
fn clamps_hold() {
    let params = ControllerParams {
        tau_max: 10.0,
        ..ControllerParams::default()
    };
    let mut c = SampledController::new(params).unwrap();
    // huge error: E and Ed saturate at 1, U = U(1, 1) = c_4 = 1 at any alpha
    let inp = inputs_e_ed([100.0, -100.0, 0.01], [1000.0, -1000.0, 0.0]);
    let out = c.sample(&inp, 1e-3).unwrap();
    let u_sat = c.flc().output(1.0, 1.0);
    assert_eq!(out.u[0], u_sat);
    assert_eq!(out.u[1], -u_sat);
    // Ku Ka U = 44 * 0.7715 * 1 = 33.9 > tau_max
    assert_eq!(out.tau[0], 10.0);
    assert_eq!(out.tau[1], -10.0);
    // small error: not clamped
    let e = (10.2423f64 * 0.01).clamp(-1.0, 1.0);
    let u = c.flc().output(e, 0.0);
    assert!(close(out.tau[2], 44.0 * 0.7715 * u, 1e-12));
    assert!(out.tau[2].abs() < 10.0);
    // the integral keeps growing under saturation (no anti-windup, as the paper)
    for _ in 0..10 {
        c.sample(&inp, 1e-3).unwrap();
    }
    assert!(close(c.integral()[0], 11.0 * 1e-3 * u_sat, 1e-12));
}

#[test]
fn pid_mode() {
    let params = ControllerParams {
        mode: ControllerMode::Pid,
        pid_kp: 100.0,
        pid_ki: 10.0,
        pid_kd: 5.0,
        tau_max: 50.0,
        ..ControllerParams::default()
    };
    let mut c = SampledController::new(params).unwrap();
    let inp = inputs_e_ed([0.1, -0.2, 1.0], [0.4, 0.0, 0.0]);
    let h = 0.01;
    // k=0: tau1 = 100*0.1 + 0 + 5*0.4 = 12; I_e,1 = 0.001
    let o0 = c.sample(&inp, h).unwrap();
    assert!(close(o0.tau[0], 12.0, 1e-12));
    assert!(close(o0.tau[1], -20.0, 1e-12));
    assert_eq!(o0.tau[2], 50.0, "clamped");
    assert_eq!(o0.u, [0.0; 3], "U is 0 in PID mode");
    // k=1: tau1 = 10 + 10*0.001 + 2 = 12.01
    let o1 = c.sample(&inp, h).unwrap();
    assert!(close(o1.tau[0], 12.01, 1e-12));
    assert!(close(c.integral()[0], 0.002, 1e-15));
    assert!(close(c.integral()[2], 0.02, 1e-15));
    assert_eq!(c.state().integral_u, [0.0; 3]);
}

#[test]
fn exact_reducers_give_the_same_torque() {
    let inp = inputs_e_ed([0.03, -0.05, 0.2], [0.5, 1.5, -0.7]);
    let taus: Vec<[f64; 3]> = TypeReducer::ALL[..3]
        .iter()
        .map(|&type_reducer| {
            let p = ControllerParams {
                type_reducer,
                ..ControllerParams::default()
            };
            SampledController::new(p)
                .unwrap()
                .evaluate(&inp)
                .unwrap()
                .tau
        })
        .collect();
    for t in &taus[1..] {
        for j in 0..3 {
            assert!(close(t[j], taus[0][j], 1e-10));
        }
    }
}

fn rejected(p: ControllerParams) -> Param {
    let e = p.validate().unwrap_err();
    let e2 = SampledController::new(p).unwrap_err();
    assert_eq!((e2.param, e2.reason), (e.param, e.reason));
    let msg = e.to_string();
    assert!(msg.contains(&e.param.to_string()), "{msg}");
    e.param
}

#[test]
fn validation_names_the_parameter() {
    let d = ControllerParams::default();
    assert_eq!(rejected(ControllerParams { alpha: 1.5, ..d }), Param::Alpha);
    assert_eq!(
        rejected(ControllerParams { alpha: -0.01, ..d }),
        Param::Alpha
    );
    assert_eq!(
        rejected(ControllerParams {
            alpha: f64::NAN,
            ..d
        }),
        Param::Alpha
    );
    assert_eq!(rejected(ControllerParams { ku: -1.0, ..d }), Param::Ku);
    assert_eq!(rejected(ControllerParams { kp: -1.0, ..d }), Param::Kp);
    assert_eq!(
        rejected(ControllerParams {
            kd: f64::INFINITY,
            ..d
        }),
        Param::Kd
    );
    assert_eq!(rejected(ControllerParams { ki: -0.1, ..d }), Param::Ki);
    assert_eq!(rejected(ControllerParams { ka: -0.1, ..d }), Param::Ka);
    assert_eq!(
        rejected(ControllerParams { tau_max: 0.0, ..d }),
        Param::TauMax
    );
    assert_eq!(
        rejected(ControllerParams { tau_max: -5.0, ..d }),
        Param::TauMax
    );
    assert_eq!(
        rejected(ControllerParams {
            tau_max: f64::INFINITY,
            ..d
        }),
        Param::TauMax
    );
    assert_eq!(
        rejected(ControllerParams { pid_kp: -1.0, ..d }),
        Param::PidKp
    );
    assert_eq!(
        rejected(ControllerParams {
            pid_ki: f64::NAN,
            ..d
        }),
        Param::PidKi
    );
    assert_eq!(
        rejected(ControllerParams { pid_kd: -1.0, ..d }),
        Param::PidKd
    );
    let mut c = d.centres;
    c[1] = f64::NAN;
    assert_eq!(
        rejected(ControllerParams { centres: c, ..d }),
        Param::Centre(1)
    );
    c[1] = 0.0;
    c[3] = f64::NEG_INFINITY;
    assert_eq!(
        rejected(ControllerParams { centres: c, ..d }),
        Param::Centre(3)
    );
    let msg = ControllerParams { alpha: 1.5, ..d }
        .validate()
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("alpha") && msg.contains("1.5") && msg.contains("[0, 1]"),
        "{msg}"
    );
    // allowed: zero gains, equal centres, alpha at the bounds, all reducers, PID mode
    for p in [
        ControllerParams {
            ku: 0.0,
            kp: 0.0,
            kd: 0.0,
            ki: 0.0,
            ka: 0.0,
            ..d
        },
        ControllerParams {
            centres: [0.2; 4],
            ..d
        },
        ControllerParams { alpha: 0.0, ..d },
        ControllerParams { alpha: 1.0, ..d },
        ControllerParams {
            type_reducer: TypeReducer::NieTan,
            ..d
        },
        ControllerParams {
            mode: ControllerMode::Pid,
            ..d
        },
        ControllerParams {
            mode: ControllerMode::FuzzyPid,
            ..d
        },
    ] {
        assert!(SampledController::new(p).is_ok(), "{p:?}");
    }
}

#[test]
fn equal_centres_give_that_centre() {
    let p = ControllerParams {
        centres: [0.2; 4],
        ka: 1.0,
        ku: 1.0,
        ki: 0.0,
        ..ControllerParams::default()
    };
    let c = SampledController::new(p).unwrap();
    let out = c
        .evaluate(&inputs_e_ed([0.05, -0.3, 0.0], [0.1, 0.0, -2.0]))
        .unwrap();
    for j in 0..3 {
        assert!(close(out.u[j], 0.2, 1e-12) && close(out.tau[j], 0.2, 1e-12));
    }
}

#[test]
fn non_finite_inputs_are_named() {
    let mut c = SampledController::default();
    let good = inputs_e_ed([0.01, 0.02, 0.03], [0.0; 3]);
    c.sample(&good, 1e-3).unwrap();
    let before = c.clone();
    // (name, field: 0 q_ref, 1 qd_ref, 2 q, 3 qd, joint index, value)
    let cases = [
        ("q_ref_1", 0, 0, f64::NAN),
        ("q_ref_3", 0, 2, f64::INFINITY),
        ("qd_ref_2", 1, 1, f64::NEG_INFINITY),
        ("q_2", 2, 1, f64::NAN),
        ("qd_2", 3, 1, f64::INFINITY),
        ("qd_3", 3, 2, f64::NAN),
    ];
    for (name, field, joint, value) in cases {
        let mut inp = good;
        match field {
            0 => inp.q_ref[joint] = value,
            1 => inp.qd_ref[joint] = value,
            2 => inp.q[joint] = value,
            _ => inp.qd[joint] = value,
        }
        for res in [
            c.evaluate(&inp),
            c.clone().sample(&inp, 1e-3),
            c.sample(&inp, 1e-3),
        ] {
            match res {
                Err(ControllerError::NonFiniteInput { name: n, .. }) => assert_eq!(n, name),
                other => panic!("{name}: {other:?}"),
            }
        }
        assert_eq!(c, before, "state unchanged after an error");
        let msg = c.evaluate(&inp).unwrap_err().to_string();
        assert!(msg.contains(name), "{msg}");
    }
    // overflow of finite inputs is an error too, never NaN
    let mut inp = good;
    inp.q_ref[0] = 1e308;
    inp.q[0] = -1e308;
    assert_eq!(
        c.evaluate(&inp),
        Err(ControllerError::Overflow { name: "e_1" })
    );
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            c.sample(&good, h),
            Err(ControllerError::InvalidStepSize { .. })
        ));
    }
    assert_eq!(c, before);
}

#[test]
fn huge_finite_inputs_saturate_without_nan() {
    for mode in [ControllerMode::FuzzyPid, ControllerMode::Pid] {
        let mut c = SampledController::new(ControllerParams {
            mode,
            ..ControllerParams::default()
        })
        .unwrap();
        let inp = ControllerInputs {
            q_ref: [1e300, -1e300, 0.0],
            qd_ref: [-1e300, 1e300, 0.0],
            q: [0.0; 3],
            qd: [0.0; 3],
        };
        let out = c.sample(&inp, 1e-3).unwrap();
        assert!(
            out.tau.iter().chain(&out.u).all(|v| v.is_finite()),
            "{out:?}"
        );
    }
}

#[test]
fn serde_round_trip_is_exact() {
    for (mode, reducer) in [
        (ControllerMode::FuzzyPid, TypeReducer::KarnikMendel),
        (ControllerMode::FuzzyPid, TypeReducer::Eiasc),
        (ControllerMode::Pid, TypeReducer::KarnikMendel),
    ] {
        let p = ControllerParams {
            mode,
            type_reducer: reducer,
            pid_ki: 3.0,
            ..ControllerParams::default()
        };
        let mut c = SampledController::new(p).unwrap();
        for k in 0..7 {
            let x = 0.01 * f64::from(k);
            c.sample(&inputs_e_ed([x, -x, 0.3 * x], [1.0 / 3.0, x, -0.2]), 1e-3)
                .unwrap();
        }
        let bytes = postcard::to_allocvec(&c).unwrap();
        let mut d: SampledController = postcard::from_bytes(&bytes).unwrap();
        assert_eq!(c, d);
        assert_eq!(c.state(), d.state());
        for k in 0..5 {
            let inp = inputs_e_ed([0.02, 0.1 * f64::from(k), -0.01], [0.3, -0.1, 0.05]);
            let (a, b) = (c.sample(&inp, 1e-3).unwrap(), d.sample(&inp, 1e-3).unwrap());
            assert_eq!(a.tau.map(f64::to_bits), b.tau.map(f64::to_bits));
            assert_eq!(a.u.map(f64::to_bits), b.u.map(f64::to_bits));
        }
        assert_eq!(c, d);
        // params alone
        let pb = postcard::to_allocvec(&p).unwrap();
        assert_eq!(postcard::from_bytes::<ControllerParams>(&pb).unwrap(), p);
    }
    // a state with invalid parameters does not deserialise
    let mut state: ControllerState = SampledController::default().state().clone();
    state.params.alpha = 2.0;
    let bytes = postcard::to_allocvec(&state).unwrap();
    assert!(postcard::from_bytes::<SampledController>(&bytes).is_err());
    // and a valid state deserialises to the same controller
    let c = SampledController::default();
    let bytes = postcard::to_allocvec(c.state()).unwrap();
    assert_eq!(
        postcard::from_bytes::<SampledController>(&bytes).unwrap(),
        c
    );
}

#[test]
fn the_type_reducer_reaches_the_fuzzy_core() {
    let p = ControllerParams {
        type_reducer: TypeReducer::EnhancedKarnikMendel,
        ..ControllerParams::default()
    };
    let c = SampledController::new(p).unwrap();
    assert_eq!(c.flc().config().reducer, TypeReducer::EnhancedKarnikMendel);
}

#[test]
fn absurd_centre_is_named() {
    let mut c = ControllerParams::default().centres;
    c[2] = 1e300;
    let p = ControllerParams {
        centres: c,
        ..ControllerParams::default()
    };
    assert_eq!(
        SampledController::new(p).unwrap_err().param,
        Param::Centre(2)
    );
}
