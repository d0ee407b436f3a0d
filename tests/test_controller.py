"""The packed controller FMU driven by fmpy: it must reproduce the Rust library's response."""
import csv
import math
import pathlib

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException

from conftest import ROOT, Slave

REFERENCE = ROOT / "fmu-controller" / "tests" / "data" / "controller_reference.csv"
INPUTS = ["q_ref_1", "q_ref_2", "q_ref_3", "qd_ref_1", "qd_ref_2", "qd_ref_3",
          "q_1", "q_2", "q_3", "qd_1", "qd_2", "qd_3"]
OUTPUTS = ["tau_1", "tau_2", "tau_3", "U_1", "U_2", "U_3"]


def test_replay_matches_the_rust_library_to_1e_12(controller_fmu):
    """set inputs, doStep, get outputs, 2000 steps; the reference was computed by it2-fuzzy
    directly (fmu-controller/tests/golden.rs), with Ki = 3 and tau_max = 2 so that the
    integrator and the clamp both act."""
    rows = list(csv.DictReader(open(REFERENCE)))
    s = Slave(controller_fmu)
    s.init(Ki=3.0, tau_max=2.0)
    h = 1e-3
    worst = 0.0
    for k, row in enumerate(rows):
        s.set(**{n: float(row[n]) for n in INPUTS})
        s.fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        got = s.get(*OUTPUTS)
        want = [float(row[n]) for n in OUTPUTS]
        worst = max(worst, max(abs(g - w) for g, w in zip(got, want)))
    s.close()
    assert worst <= 1e-12, worst
    taus = np.array([[float(r[n]) for n in OUTPUTS[:3]] for r in rows])
    assert np.any(np.abs(taus) == 2.0), "the clamp is exercised"


def test_simulate_fmu_with_an_input_signal(controller_fmu):
    t = np.linspace(0, 0.5, 11)
    signal = np.zeros(len(t), dtype=[("time", float), ("q_ref_1", float)])
    signal["time"] = t
    signal["q_ref_1"] = 0.05 * t
    result = simulate_fmu(str(controller_fmu), stop_time=0.5, output_interval=1e-3,
                          input=signal, start_values={"Ki": 0.0})
    # With Ki = 0 and the plant not moving, tau_1 = Ku Ka U(E) grows with the error; the other
    # joints see no error and get no torque.
    assert np.all(np.diff(result["tau_1"]) >= -1e-15)
    assert result["tau_1"][-1] > 0
    assert np.all(result["tau_2"] == 0.0)


def test_fmu_state_round_trip_through_fmpy(controller_fmu):
    s = Slave(controller_fmu)
    s.init()
    h = 1e-3
    for k in range(100):
        s.set(q_ref_1=0.1 * math.sin(k * h), q_1=0.0)
        s.fmu.doStep(k * h, h)
    state = s.fmu.getFMUstate()
    blob = s.fmu.serializeFMUstate(state)
    s.fmu.freeFMUstate(state)

    def run(fmu_slave):
        out = []
        for k in range(100, 200):
            fmu_slave.set(q_ref_1=0.1 * math.sin(k * h), q_1=0.01)
            fmu_slave.fmu.doStep(k * h, h)
            out.append(fmu_slave.get("tau_1", "U_1"))
        return out

    first = run(s)
    restored = s.fmu.deSerializeFMUstate(blob)
    s.fmu.setFMUstate(restored)
    s.fmu.freeFMUstate(restored)
    again = run(s)
    s.close()
    assert first == again
    # A corrupted buffer is refused with an error, the process survives.
    t = Slave(controller_fmu)
    t.init()
    bad = bytearray(blob)
    bad[len(bad) // 2] ^= 0xFF
    with pytest.raises(FMICallException):
        t.fmu.deSerializeFMUstate(bytes(bad))
    assert any("checksum" in m or "decoded" in m for _, _, m in t.messages), t.messages
    t.fmu.freeInstance()


@pytest.mark.parametrize("name, value", [("alpha", 1.5), ("Ku", -1.0), ("tau_max", 0.0), ("Kp", -3.0)])
def test_bad_parameters_are_errors_that_name_the_variable(controller_fmu, name, value):
    s = Slave(controller_fmu)
    s.fmu.setupExperiment(startTime=0)
    with pytest.raises(FMICallException):
        s.set(**{name: value})
    assert any(f'"{name}"' in m for _, _, m in s.messages), s.messages
    s.fmu.freeInstance()


def test_nan_input_is_an_error(controller_fmu):
    s = Slave(controller_fmu)
    s.init()
    with pytest.raises(FMICallException):
        s.set(q_1=float("nan"))
    assert any('"q_1"' in m and "not finite" in m for _, _, m in s.messages), s.messages
    # After the error only reset/free work; reset brings the instance back.
    s.fmu.reset()
    s.init()
    s.fmu.doStep(0.0, 1e-3)
    s.close()


def test_wrong_call_order_is_an_error_and_logged(controller_fmu):
    s = Slave(controller_fmu)
    with pytest.raises(FMICallException):
        s.fmu.doStep(0.0, 1e-3)  # before initialization
    assert any("not allowed in state instantiated" in m for _, _, m in s.messages), s.messages
    s.fmu.freeInstance()
