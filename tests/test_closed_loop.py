"""The master's closed loop against the same two packed FMUs stepped by fmpy's FMU2Slave in the
SPEC's normative Gauss-Seidel order (controller first)."""
import json
import subprocess

import numpy as np

from conftest import FMU_DIR, Slave


def run_master(master_bin, tmp_path, *args):
    out = tmp_path / "run.csv"
    subprocess.run([str(master_bin), "simulate", "--fmu-dir", str(FMU_DIR), "--out", str(out), *args],
                   check=True, capture_output=True, text=True)
    data = np.genfromtxt(out, delimiter=",", names=True)
    summary = json.loads((tmp_path / "run.csv.json").read_text())
    return data, summary


def reference(master_bin, tmp_path):
    out = tmp_path / "ref.csv"
    subprocess.run([str(master_bin), "reference", "--out", str(out)], check=True, capture_output=True)
    return np.genfromtxt(out, delimiter=",", names=True)


def objectives(t, q, q_ref, tau):
    e = np.abs(q_ref - q)
    f1 = sum(np.trapezoid(t * e[:, i], t) for i in range(3))
    f2 = sum(np.mean(np.abs(tau[:-1, i])) for i in range(3))
    return f1, f2


def fmpy_loop(controller_fmu, plant_fmu, ref, parameters):
    ctrl = Slave(controller_fmu, "controller")
    plant = Slave(plant_fmu, "plant")
    h = 1e-3
    n = len(ref) - 1
    names = lambda p: [f"{p}_{i}" for i in (1, 2, 3)]
    for s in (ctrl, plant):
        s.fmu.setupExperiment(startTime=0.0)
    ctrl.set(**parameters)
    for s in (ctrl, plant):
        s.fmu.enterInitializationMode()
    q0 = plant.get(*names("q"), *names("qd"))
    ctrl.set(**dict(zip(names("q_ref") + names("qd_ref") + names("q") + names("qd"),
                        [ref[c][0] for c in names("q_ref") + names("qd_ref")] + q0)))
    for s in (ctrl, plant):
        s.fmu.exitInitializationMode()
    t = np.arange(n + 1) * h
    q_log = np.zeros((n + 1, 3))
    tau_log = np.zeros((n + 1, 3))
    for k in range(n + 1):
        # get plant q, qd (at t_k) -> set controller inputs -> controller doStep -> get tau_k
        # -> set plant tau -> plant doStep
        state = plant.get(*names("q"), *names("qd"))
        ctrl.set(**dict(zip(names("q_ref") + names("qd_ref") + names("q") + names("qd"),
                            [ref[c][k] for c in names("q_ref") + names("qd_ref")] + state)))
        ctrl.fmu.doStep(k * h, h)
        tau = ctrl.get(*names("tau"))
        q_log[k] = state[:3]
        tau_log[k] = tau
        if k < n:
            plant.set(**dict(zip(names("tau"), tau)))
            plant.fmu.doStep(k * h, h)
    ctrl.close()
    plant.close()
    return t, q_log, tau_log


def test_master_matches_an_fmpy_gauss_seidel_loop(master_bin, controller_fmu, plant_fmu, tmp_path):
    parameters = {"Kp": 12.0, "Ki": 0.5}
    data, summary = run_master(master_bin, tmp_path, "--set", "controller.Kp=12", "--set", "controller.Ki=0.5")
    assert summary["complete"]
    ref = reference(master_bin, tmp_path)
    t, q, tau = fmpy_loop(controller_fmu, plant_fmu, ref, parameters)
    q_master = np.column_stack([data[f"q_{i}"] for i in (1, 2, 3)])
    tau_master = np.column_stack([data[f"tau_{i}"] for i in (1, 2, 3)])
    q_ref = np.column_stack([ref[f"q_ref_{i}"] for i in (1, 2, 3)])
    assert np.allclose(data["time"], t, rtol=0, atol=1e-12)
    assert np.max(np.abs(q_master - q)) <= 1e-9
    assert np.max(np.abs(tau_master - tau)) <= 1e-9
    f1, f2 = objectives(t, q, q_ref, tau)
    assert abs(summary["f1"] - f1) <= 1e-9 * abs(f1)
    assert abs(summary["f2"] - f2) <= 1e-9 * abs(f2)


def test_master_help_explains_itself(master_bin):
    out = subprocess.run([str(master_bin), "--help"], check=True, capture_output=True, text=True).stdout
    for word in ["simulate", "reference", "system"]:
        assert word in out
    out = subprocess.run([str(master_bin), "simulate", "--help"], check=True, capture_output=True, text=True).stdout
    assert "--set" in out and "controller.Kp" in out
