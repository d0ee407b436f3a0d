//! What the step no longer computes twice gives the bits of the straightforward form: the
//! plant's `do_step` (configurations kept between steps and written in place) against
//! `Plant::integrate` with the torque held, the configuration written in place against the
//! returned one, and the loop's reference against `position` and `joint_reference`.

use delta::nalgebra::Vector3;
use delta::{Configuration, EndStops, Kinematics, PaperTrajectory, Plant, PlantState};

fn torque(k: usize) -> [f64; 3] {
    let t = k as f64 * 1e-3;
    [
        3.8 + 2.0 * (7.0 * t).sin(),
        4.1 + 30.0 * (3.0 * t).cos(),
        if k % 700 < 350 { 100.0 } else { -100.0 },
    ]
}

fn bits(s: &PlantState) -> [u64; 6] {
    s.to_array().map(f64::to_bits)
}

#[test]
fn do_step_is_integrate_bit_for_bit() {
    for (h, h_max, stops) in [
        (1e-3, 1e-3, EndStops::default()),
        (2e-3, 1e-3, EndStops::default()),
        (1e-3, 3e-4, EndStops::default()),
        (1e-3, 1e-3, EndStops::none()),
    ] {
        let mut fast = Plant {
            h_max,
            stops,
            ..Plant::default()
        };
        let mut slow = fast.clone();
        for k in 0..3000 {
            let tau = torque(k);
            let n = delta::sub_steps(h, h_max).unwrap();
            let reference = slow.integrate(&slow.state, h / n as f64, n, |_, _| Vector3::from(tau));
            let step = fast.do_step(tau, h);
            match (reference, step) {
                (Ok(s), Ok(())) => {
                    slow.state = s;
                    assert_eq!(bits(&fast.state), bits(&slow.state), "step {k}");
                    let x = Kinematics::default()
                        .forward(&Vector3::from(slow.state.q))
                        .unwrap();
                    let p = fast.platform_position().unwrap();
                    assert_eq!(p.map(f64::to_bits), [x.x, x.y, x.z].map(f64::to_bits));
                }
                (Err(a), Err(b)) => {
                    assert_eq!(a.to_string(), b.to_string());
                    assert_eq!(bits(&fast.state), bits(&slow.state));
                    break;
                }
                (a, b) => panic!("step {k}: {a:?} vs {b:?}"),
            }
        }
    }
}

#[test]
fn a_state_set_from_outside_is_never_taken_for_the_checked_one() {
    let mut a = Plant::default();
    a.do_step([4.0; 3], 1e-3).unwrap();
    let mut b = a.clone();
    // the same state bits by another path, then a different state
    b.state = PlantState::from_array(a.state.to_array());
    a.do_step([4.0; 3], 1e-3).unwrap();
    b.do_step([4.0; 3], 1e-3).unwrap();
    assert_eq!(bits(&a.state), bits(&b.state));
    b.state.q[0] += 1e-3;
    let x = Kinematics::default()
        .forward(&Vector3::from(b.state.q))
        .unwrap();
    assert_eq!(b.platform_position().unwrap(), [x.x, x.y, x.z]);
    b.params.geometry.l_rod = 0.76;
    let x = Kinematics::new(&b.params.geometry)
        .forward(&Vector3::from(b.state.q))
        .unwrap();
    assert_eq!(b.platform_position().unwrap(), [x.x, x.y, x.z]);
}

#[test]
fn configuration_into_is_configuration() {
    let kin = Kinematics::default();
    let mut out = Configuration::zeroed();
    for i in 0..200 {
        let t = f64::from(i) * 0.37;
        let q = Vector3::new(
            0.3 + 0.5 * t.sin(),
            0.2 - 0.6 * (1.3 * t).cos(),
            0.4 * t.cos(),
        );
        match (kin.configuration(&q), kin.configuration_into(&q, &mut out)) {
            (Ok(c), Ok(())) => assert_eq!(c, out),
            (Err(a), Err(b)) => assert_eq!(a, b),
            (a, b) => panic!("{a:?} vs {b:?}"),
        }
    }
}

#[test]
fn loop_reference_is_position_and_joint_reference() {
    let kin = Kinematics::default();
    let traj = PaperTrajectory::default();
    for t in traj.sample_times(1e-3) {
        let [x, q, qd] = traj.loop_reference(&kin, t).unwrap();
        let r = traj.joint_reference(&kin, t).unwrap();
        let b = |v: Vector3<f64>| [v.x, v.y, v.z].map(f64::to_bits);
        assert_eq!(b(x), b(traj.position(t)));
        assert_eq!(b(q), b(r.q));
        assert_eq!(b(qd), b(r.qd));
    }
}
