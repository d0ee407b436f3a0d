"""The master's closed loop against the same three packed FMUs (trajectory, controller, plant)
stepped by fmpy's FMU2Slave in the normative Gauss-Seidel order of docs/model.md (controller
first, then the plant, the trajectory last), with the robot's q0 set to q_ref(t0) in
Initialization Mode, the run's stop time passed and every FMU terminated."""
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


def fmpy_loop(controller_fmu, plant_fmu, trajectory_fmu, n, parameters, h=1e-3):
    ctrl = Slave(controller_fmu, "controller")
    plant = Slave(plant_fmu, "plant")
    traj = Slave(trajectory_fmu, "trajectory")
    names = lambda p: [f"{p}_{i}" for i in (1, 2, 3)]
    inputs = names("q_ref") + names("qd_ref") + names("q") + names("qd")
    for s in (ctrl, plant, traj):
        s.fmu.setupExperiment(startTime=0.0, stopTime=n * h)
    ctrl.set(**parameters)
    for s in (ctrl, plant, traj):
        s.fmu.enterInitializationMode()
    reference = traj.get(*names("q_ref"), *names("qd_ref"))
    plant.set(**dict(zip(names("q0"), reference[:3])))
    ctrl.set(**dict(zip(inputs, reference + plant.get(*names("q"), *names("qd")))))
    for s in (ctrl, plant, traj):
        s.fmu.exitInitializationMode()
    t = np.arange(n + 1) * h
    q_log = np.zeros((n + 1, 3))
    q_ref_log = np.zeros((n + 1, 3))
    tau_log = np.zeros((n + 1, 3))
    for k in range(n + 1):
        # get plant q, qd and the reference (at t_k) -> set controller inputs -> controller
        # doStep -> get tau_k -> set plant tau -> plant doStep -> trajectory doStep. The run ends
        # at t_N: no FMU steps there, the last row holds tau_{N-1}.
        state = plant.get(*names("q"), *names("qd"))
        reference = traj.get(*names("q_ref"), *names("qd_ref"))
        q_log[k] = state[:3]
        q_ref_log[k] = reference[:3]
        if k < n:
            ctrl.set(**dict(zip(inputs, reference + state)))
            ctrl.fmu.doStep(k * h, h)
            tau = ctrl.get(*names("tau"))
            plant.set(**dict(zip(names("tau"), tau)))
            plant.fmu.doStep(k * h, h)
            traj.fmu.doStep(k * h, h)
        tau_log[k] = tau
    for s in (ctrl, plant, traj):
        s.close()
    return t, q_log, q_ref_log, tau_log


def test_master_matches_an_fmpy_gauss_seidel_loop(master_bin, controller_fmu, plant_fmu, trajectory_fmu,
                                                  tmp_path):
    parameters = {"Kp": 12.0, "Ki": 0.5}
    data, summary = run_master(master_bin, tmp_path, "--set", "controller.Kp=12", "--set", "controller.Ki=0.5")
    assert summary["complete"]
    ref = reference(master_bin, tmp_path)
    t, q, q_ref, tau = fmpy_loop(controller_fmu, plant_fmu, trajectory_fmu, len(ref) - 1, parameters)
    q_master = np.column_stack([data[f"q_{i}"] for i in (1, 2, 3)])
    tau_master = np.column_stack([data[f"tau_{i}"] for i in (1, 2, 3)])
    # The trajectory FMU's reference is the master's `reference` command's, to the last bit of the
    # time (the FMU evaluates at t_k + h, the command at (k + 1) h).
    assert np.max(np.abs(q_ref - np.column_stack([ref[f"q_ref_{i}"] for i in (1, 2, 3)]))) <= 1e-14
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
