"""The reference FMU delta_trajectory in fmpy: valid, runs on its default experiment, gives the
master's built-in reference (`master reference`) at every 1 ms sample, and fails a step the
geometry cannot follow with a message naming time and point."""
import math
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from conftest import Slave

JOINT = ["q_ref_1", "q_ref_2", "q_ref_3", "qd_ref_1", "qd_ref_2", "qd_ref_3"]
OUTPUTS = JOINT + ["x_ref", "y_ref", "z_ref"]


def master_reference(master_bin, tmp_path, step=0.001, stop_time=4.0):
    out = tmp_path / "ref.csv"
    subprocess.run(
        [str(master_bin), "reference", "--out", str(out), "--step", repr(step), "--stop-time", repr(stop_time)],
        check=True,
        capture_output=True,
    )
    return np.genfromtxt(out, delimiter=",", names=True)


def test_fmpy_validation_finds_no_problem(trajectory_fmu):
    assert validate_fmu(str(trajectory_fmu)) == []


def test_default_experiment_runs_to_4_s_with_finite_outputs(trajectory_fmu):
    result = simulate_fmu(str(trajectory_fmu))
    assert result["time"][0] == 0.0
    assert math.isclose(result["time"][-1], 4.0)
    for name in OUTPUTS:
        assert np.all(np.isfinite(result[name])), name
    # The path: a circle of radius 0.1 m about (0.1, 0) and a 25 mm vertical sine.
    assert np.ptp(result["x_ref"]) > 0.19 and np.ptp(result["y_ref"]) > 0.19
    assert np.ptp(result["z_ref"]) > 0.049
    assert np.ptp(result["q_ref_1"]) > 0.01


def test_matches_the_master_reference_at_every_sample(trajectory_fmu, master_bin, tmp_path):
    ref = master_reference(master_bin, tmp_path)
    result = simulate_fmu(str(trajectory_fmu), stop_time=4.0, output_interval=0.001, step_size=0.001)
    assert len(ref) == 4001
    assert len(result) == len(ref)
    assert np.max(np.abs(result["time"] - ref["time"])) < 1e-12
    worst = {name: float(np.max(np.abs(result[name] - ref[name]))) for name in JOINT}
    assert max(worst.values()) <= 1e-12, worst
    # Not a hold of the first sample: the reference moves.
    assert np.ptp(ref["q_ref_1"]) > 0.01 and np.ptp(ref["qd_ref_1"]) > 0.01


def test_another_geometry_gives_another_reference(trajectory_fmu, master_bin, tmp_path):
    ref = master_reference(master_bin, tmp_path)
    result = simulate_fmu(
        str(trajectory_fmu), stop_time=4.0, output_interval=0.001, start_values={"l_arm": 0.33, "l_rod": 0.78}
    )
    assert np.max(np.abs(result["q_ref_1"] - ref["q_ref_1"])) > 1e-3
    # The platform path is the same.
    nominal = simulate_fmu(str(trajectory_fmu), stop_time=4.0, output_interval=0.001)
    for name in ("x_ref", "y_ref", "z_ref"):
        assert np.array_equal(result[name], nominal[name]), name


def test_an_unreachable_path_point_fails_the_step_naming_time_and_point(trajectory_fmu):
    slave = Slave(trajectory_fmu)
    try:
        slave.init(l_rod=0.38)
        h = 0.001
        failed_at = None
        for k in range(4000):
            try:
                slave.fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
            except FMICallException:
                failed_at = k * h + h
                break
        assert failed_at is not None and 0.5 < failed_at < 1.5
        errors = [m for (_, category, m) in slave.messages if category == "logStatusError"]
        assert any(f"t = {failed_at!r} s" in m and "path point X = (" in m for m in errors), errors
        assert all(math.isfinite(v) for v in slave.get(*OUTPUTS))
    finally:
        slave.fmu.freeInstance()
