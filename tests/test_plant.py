"""The packed plant FMU under fmpy: Co-Simulation (our RK4) against Model Exchange (fmpy's
CVode at tight tolerances), and its refusals of bad input."""
import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Model
from fmpy import extract

from conftest import Slave

STATES = ["q_1", "q_2", "q_3", "qd_1", "qd_2", "qd_3"]


def gravity_torque(plant_fmu):
    """The torque that holds the robot at rest at q0 (qdd affine in tau: solve from four
    derivative evaluations through Model Exchange)."""
    md = read_model_description(str(plant_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Model(guid=md.guid, unzipDirectory=extract(str(plant_fmu)),
                    modelIdentifier=md.modelExchange.modelIdentifier, instanceName="g")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.enterContinuousTimeMode()

    from ctypes import c_double

    def qdd(tau):
        fmu.setReal([vr["tau_1"], vr["tau_2"], vr["tau_3"]], list(tau))
        dx = (c_double * 6)()
        fmu.getDerivatives(dx, 6)
        return np.array(dx[3:])

    base = qdd([0.0, 0.0, 0.0])
    inv_a = np.column_stack([qdd(np.eye(3)[i]) - base for i in range(3)])
    tau = np.linalg.solve(inv_a, -base)
    assert np.allclose(qdd(tau), 0.0, atol=1e-9)
    fmu.terminate()
    fmu.freeInstance()
    return tau


def test_co_simulation_agrees_with_model_exchange_cvode(plant_fmu):
    tau = gravity_torque(plant_fmu)
    start = {"tau_1": tau[0] + 1.0, "tau_2": tau[1] - 0.6, "tau_3": tau[2],
             "qd0_1": 0.2, "qd0_2": -0.1, "qd0_3": 0.05}
    cs = simulate_fmu(str(plant_fmu), fmi_type="CoSimulation", stop_time=1.0, step_size=1e-3,
                      output_interval=1e-3, start_values=start, output=STATES)
    me = simulate_fmu(str(plant_fmu), fmi_type="ModelExchange", solver="CVode", stop_time=1.0,
                      output_interval=1e-3, relative_tolerance=1e-11, start_values=start,
                      output=STATES)
    assert len(cs) == len(me)
    assert np.allclose(cs["time"], me["time"])
    worst = max(np.max(np.abs(cs[n] - me[n])) for n in ["q_1", "q_2", "q_3"])
    print(f"CS (RK4, h_max default) vs ME (CVode rtol 1e-11): max |dq| = {worst:.3e} rad")
    assert worst <= 1e-6, worst
    # The run is not trivial: the joints move by a good fraction of a radian.
    assert max(np.ptp(cs[n]) for n in ["q_1", "q_2", "q_3"]) > 0.05


Q_MAX = np.deg2rad(85.0)


@pytest.mark.parametrize("fmi_type", [None, "ModelExchange"])
def test_default_experiment_rests_on_the_end_stops(plant_fmu, fmi_type):
    """simulate_fmu with no arguments (DefaultExperiment 0..4 s, step 1 ms; fmpy picks
    Co-Simulation) and in Model Exchange (fmpy's CVode): the unpowered robot falls onto its end
    stops at q_max and comes to rest there, with no error."""
    kwargs = {} if fmi_type is None else {"fmi_type": fmi_type}
    r = simulate_fmu(str(plant_fmu), **kwargs)
    assert r["time"][0] == 0.0 and abs(r["time"][-1] - 4.0) < 1e-9
    for name in r.dtype.names:
        assert np.all(np.isfinite(r[name])), name
    q = [r[f"q_{i}"][-1] for i in (1, 2, 3)]
    qd = [r[f"qd_{i}"][-1] for i in (1, 2, 3)]
    print(f"{fmi_type or 'default (CoSimulation)'} after 4 s: q = {np.rad2deg(q)} deg, qd = {qd} rad/s")
    assert all(abs(v) < 1e-2 for v in qd), qd
    assert all(abs(v - Q_MAX) < np.deg2rad(3.0) for v in q), q
    # the fall went past the stop only a little (serial singularity at about 98 deg)
    assert max(np.max(r[f"q_{i}"]) for i in (1, 2, 3)) < np.deg2rad(93.0)


def test_without_end_stops_the_unpowered_robot_stops_with_an_error_not_nan(plant_fmu):
    s = Slave(plant_fmu)
    s.init(k_stop=0.0, d_stop=0.0)
    with pytest.raises(FMICallException):
        for k in range(20000):
            s.fmu.doStep(k * 1e-3, 1e-3)
            assert all(np.isfinite(s.get(*STATES)))
    assert any("workspace" in m or "singular" in m for _, _, m in s.messages), s.messages[-3:]
    s.fmu.freeInstance()


@pytest.mark.parametrize("name, value", [("m_arm", -1.0), ("l_rod", 0.05), ("l_arm", 0.0)])
def test_parameters_that_make_no_robot_are_refused(plant_fmu, name, value):
    s = Slave(plant_fmu)
    s.fmu.setupExperiment(startTime=0)
    s.set(**{name: value})
    s.fmu.enterInitializationMode()
    with pytest.raises(FMICallException):
        s.fmu.exitInitializationMode()
    assert any(name in m for _, _, m in s.messages), s.messages
    s.fmu.freeInstance()


def test_nan_torque_is_refused(plant_fmu):
    s = Slave(plant_fmu)
    s.init()
    with pytest.raises(FMICallException):
        s.set(tau_1=float("nan"))
    assert any('"tau_1"' in m for _, _, m in s.messages)
    s.fmu.freeInstance()


def test_fmu_state_round_trip(plant_fmu):
    tau = gravity_torque(plant_fmu)
    s = Slave(plant_fmu)
    s.init()
    s.set(tau_1=tau[0] + 0.5, tau_2=tau[1], tau_3=tau[2])
    for k in range(100):
        s.fmu.doStep(k * 1e-3, 1e-3)
    blob = s.fmu.serializeFMUstate(s.fmu.getFMUstate())

    def run():
        for k in range(100, 300):
            s.fmu.doStep(k * 1e-3, 1e-3)
        return s.get(*STATES)

    first = run()
    st = s.fmu.deSerializeFMUstate(blob)
    s.fmu.setFMUstate(st)
    assert run() == first
    s.close()


# Sensor noise (docs/model.md section 2.6): the robustness scenario's levels (section 3.7).
NOISE = {"q_noise": 2e-4, "qd_noise": 2e-2}


def run_cs(plant_fmu, **start):
    """1 s of the unpowered robot in Co-Simulation, 1 ms steps, outputs at every step."""
    return simulate_fmu(str(plant_fmu), fmi_type="CoSimulation", stop_time=1.0, step_size=1e-3,
                        output_interval=1e-3, start_values=start,
                        output=STATES + ["x", "y", "z"])


def same_bits(a, b, names):
    return all(a[n].tobytes() == b[n].tobytes() for n in names)


def test_sensor_noise_is_reproducible_from_its_seed(plant_fmu):
    a = run_cs(plant_fmu, **NOISE, seed=7)
    b = run_cs(plant_fmu, **NOISE, seed=7)
    c = run_cs(plant_fmu, **NOISE, seed=8)
    clean = run_cs(plant_fmu)
    assert same_bits(a, b, STATES + ["x", "y", "z"])
    for n in STATES:
        assert np.count_nonzero(a[n] == c[n]) == 0, n
    # Only the measurement is noisy: the state (and so x, y, z) is the noise-free run's.
    assert same_bits(a, clean, ["x", "y", "z"])
    for n in STATES:
        want = NOISE["q_noise"] if n.startswith("q_") else NOISE["qd_noise"]
        e = a[n] - clean[n]
        std = np.std(e, ddof=1)
        print(f"{n}: noise std {std:.4e} ({std / want:.4f} of {want:g}), mean {np.mean(e):.2e}")
        assert abs(std / want - 1.0) < 0.10, (n, std)


def test_noise_free_default_is_unchanged(plant_fmu):
    default = run_cs(plant_fmu)
    explicit = run_cs(plant_fmu, q_noise=0.0, qd_noise=0.0, seed=7)
    assert same_bits(default, explicit, STATES + ["x", "y", "z"])
    # Model Exchange outputs are the state, whatever the noise parameters.
    me = [simulate_fmu(str(plant_fmu), fmi_type="ModelExchange", solver="CVode", stop_time=0.5,
                       output_interval=1e-3, start_values=start, output=STATES)
          for start in ({}, {**NOISE, "seed": 7})]
    assert same_bits(me[0], me[1], STATES)
