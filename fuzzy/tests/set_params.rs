//! `SampledController::set_params` is the controller rebuilt from the changed state, and keeps
//! the fuzzy core when only gains change.

use it2_fuzzy::controller::{
    ControllerInputs, ControllerParams, ControllerState, SampledController,
};

fn inputs(k: usize) -> ControllerInputs {
    let t = k as f64 * 1e-3;
    ControllerInputs {
        q_ref: [0.3 + 0.1 * t, 0.31, 0.29],
        qd_ref: [0.1, -0.2 * t, 0.05],
        q: [0.29, 0.3 + 0.05 * t, 0.3],
        qd: [0.0, 0.1, -0.1 * t],
    }
}

#[test]
fn set_params_equals_rebuilding_from_the_state() {
    let changes: [fn(&mut ControllerParams); 6] = [
        |p| p.kp = 70.0,
        |p| p.ki = 5.0,
        |p| p.alpha = 0.55,
        |p| p.centres[1] = -0.25,
        |p| p.type_reducer = it2_fuzzy::TypeReducer::Eiasc,
        |p| p.alpha = -0.0,
    ];
    for change in changes {
        let mut a = SampledController::default();
        for k in 0..10 {
            a.sample(&inputs(k), 1e-3).unwrap();
        }
        let mut state: ControllerState = a.state().clone();
        change(&mut state.params);
        let mut b = SampledController::try_from(state.clone()).unwrap();
        a.set_params(state.params).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.flc().config(), b.flc().config());
        for k in 10..50 {
            assert_eq!(a.sample(&inputs(k), 1e-3), b.sample(&inputs(k), 1e-3));
        }
    }
}

#[test]
fn set_params_refuses_and_keeps_everything() {
    let mut a = SampledController::default();
    a.sample(&inputs(0), 1e-3).unwrap();
    let before = a.clone();
    let mut p = *a.params();
    p.alpha = 1.5;
    assert!(a.set_params(p).is_err());
    p.alpha = 0.5;
    p.ku = -1.0;
    assert!(a.set_params(p).is_err());
    assert_eq!(a, before);
}

#[test]
fn reusing_centroids_is_building_anew() {
    use it2_fuzzy::{FlcConfig, It2Flc, TypeReducer};
    let old = It2Flc::new(FlcConfig::default()).unwrap();
    for config in [
        FlcConfig {
            alpha: 0.55,
            ..FlcConfig::default()
        },
        FlcConfig {
            centres: [-1.0, -0.3, 1.0 / 3.0, 1.0],
            reducer: TypeReducer::EnhancedKarnikMendel,
            ..FlcConfig::default()
        },
    ] {
        assert_eq!(
            It2Flc::reusing(config, Some(&old)).unwrap(),
            It2Flc::new(config).unwrap()
        );
    }
}
