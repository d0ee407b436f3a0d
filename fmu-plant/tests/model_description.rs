//! The committed modelDescription/delta_robot.xml is the render of the variable table; the
//! table's start values are the `delta` crate's defaults, each row bound to its own value (docs/model.md
//! sections 2.3, 2.4 and 2.6).

use std::path::Path;

use delta_robot::DeltaRobot;
use delta_robot::vars::Vr;
use fmi2_export::vars::TypeKind;
use fmi2_export::{Causality, Fmi2Model, ScalarType};

#[test]
fn committed_model_description_matches_the_variable_table() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/delta_robot.xml");
    fmi2_export::testing::check_model_description::<DeltaRobot>(&path).unwrap();
}

#[test]
fn start_values_are_those_of_the_table() {
    fmi2_export::testing::check_start_values::<DeltaRobot>().unwrap();
}

#[test]
fn each_parameter_is_bound_to_its_own_value() {
    // Setting one parameter changes that parameter, and only it, as every other row reads it.
    let params: Vec<Vr> = Vr::ALL
        .iter()
        .copied()
        .filter(|v| {
            v.spec().causality == Causality::Parameter && v.spec().ty.kind() == TypeKind::Real
        })
        .collect();
    for &v in &params {
        let mut model = DeltaRobot::instantiate();
        let before: Vec<f64> = params.iter().map(|p| p.get(&mut model).unwrap()).collect();
        let new = before[params.iter().position(|p| *p == v).unwrap()] * 1.5 + 0.125;
        v.set(&mut model, new).unwrap();
        for (p, old) in params.iter().zip(&before) {
            let now: f64 = p.get(&mut model).unwrap();
            let expected = if *p == v { new } else { *old };
            assert_eq!(
                now,
                expected,
                "{} after setting {}",
                p.spec().name,
                v.spec().name
            );
        }
    }
    // The rows reach the delta crate's values.
    let mut model = DeltaRobot::instantiate();
    Vr::LRod.set(&mut model, 0.7).unwrap();
    Vr::KStop.set(&mut model, 7.0).unwrap();
    Vr::G.set(&mut model, 1.5).unwrap();
    assert_eq!(model.plant().params.geometry.l_rod, 0.7);
    assert_eq!(model.plant().stops.k_stop, 7.0);
    assert_eq!(model.plant().params.g, 1.5);
}

#[test]
fn noise_parameters_come_last() {
    for v in [Vr::QNoise, Vr::QdNoise] {
        assert_eq!(v.spec().ty, ScalarType::Real(Some(0.0)));
    }
    let seed = Vr::Seed.spec();
    assert_eq!(seed.name, "seed");
    assert_eq!(seed.ty, ScalarType::Integer(Some(0)));
    // Appended after the end stops: no earlier value reference moved.
    assert_eq!(Vr::QNoise as u32, Vr::DStop as u32 + 1);
    assert_eq!(Vr::VARIABLES.last().map(|v| v.name), Some("seed"));
}
