"""A loop of FMUs from another exporter tunes through a problem file like ours (docs/problems.md).

pythonfmu builds two Co-Simulation FMUs written here: a PI controller and a mass-spring-damper.
They exchange a Real (the position, the force) and an Integer (the controller's step count),
the plant reports a Boolean, and the controller takes a String parameter that it checks. Their
binaries call into the Python library of the process that loads them, so the master runs with
libpython preloaded (`LD_PRELOAD`), as any non-Python importer of pythonfmu FMUs must.

`master tune --problem` minimises the IAE of the position against 1 and the mean control effort
over (Kp, Ki); its best-IAE point is checked against a brute-force grid evaluated by our own
Gauss-Seidel loop over fmpy's FMU2Slave, and re-evaluated there to the same IAE.
"""
import csv
import json
import os
import pathlib
import subprocess
import sysconfig

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

PI = '''
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Boolean, Integer, Real, String


class PiController(Fmi2Slave):
    description = "PI controller u = Kp e + Ki integral(e), e = r - y"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.Kp = 1.0
        self.Ki = 0.0
        self.r = 1.0
        self.y = 0.0
        self.u = 0.0
        self.k = 0
        self.enabled = False
        self.tag = "unset"
        self.integral = 0.0
        tunable = dict(causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable)
        self.register_variable(Real("Kp", **tunable))
        self.register_variable(Real("Ki", **tunable))
        self.register_variable(Real("r", **tunable))
        self.register_variable(String("tag", **tunable))
        self.register_variable(Real("y", causality=Fmi2Causality.input))
        self.register_variable(Real("u", causality=Fmi2Causality.output))
        self.register_variable(Integer("k", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete))
        self.register_variable(Boolean("enabled", causality=Fmi2Causality.input, variability=Fmi2Variability.discrete))

    def do_step(self, t, h):
        if self.tag != "pi":
            return False  # the String parameter did not arrive
        e = self.r - self.y
        self.integral += e * h
        self.u = self.Kp * e + self.Ki * self.integral
        if self.enabled:  # the Boolean arrived: the plant's in_step, true at every step
            self.k += 1
        return True
'''

MSD = '''
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Boolean, Integer, Real


class MassSpringDamper(Fmi2Slave):
    description = "m x'' + c x' + k x = F, semi-implicit Euler in 20 sub-steps"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.m = 1.0
        self.c = 0.5
        self.stiffness = 1.0
        self.F = 0.0
        self.k_in = 0
        self.x = 0.0
        self.v = 0.0
        self.in_step = True
        self.count = 0
        tunable = dict(causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable)
        self.register_variable(Real("m", **tunable))
        self.register_variable(Real("c", **tunable))
        self.register_variable(Real("stiffness", **tunable))
        self.register_variable(Real("F", causality=Fmi2Causality.input))
        self.register_variable(Integer("k_in", causality=Fmi2Causality.input, variability=Fmi2Variability.discrete))
        self.register_variable(Real("x", causality=Fmi2Causality.output))
        self.register_variable(Real("v", causality=Fmi2Causality.output))
        self.register_variable(Boolean("in_step", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete))

    def do_step(self, t, h):
        dt = h / 20
        for _ in range(20):
            self.v += dt * (self.F - self.c * self.v - self.stiffness * self.x) / self.m
            self.x += dt * self.v
        self.count += 1
        self.in_step = self.k_in == self.count  # the Integer arrived, in step
        return True
'''

LOOP = '''
stop_time = 10.0
step = 0.05
record = [{ var = "pi.k" }, { var = "plant.in_step" }, { var = "plant.x" }]

[[fmu]]
name = "pi"
path = "PiController.fmu"
[fmu.parameters]
tag = "pi"

[[fmu]]
name = "plant"
path = "MassSpringDamper.fmu"

[[connection]]
from = "plant.x"
to = "pi.y"
[[connection]]
from = "pi.u"
to = "plant.F"
[[connection]]
from = "pi.k"
to = "plant.k_in"
[[connection]]
from = "plant.in_step"
to = "pi.enabled"
'''

PROBLEM = '''
system = "loop.toml"

[[variable]]
var = "pi.Kp"
lower = 0.1
upper = 10.0

[[variable]]
var = "pi.Ki"
lower = 0.01
upper = 5.0
scale = "log"

[[objective]]
name = "iae"
measure = "iae"
signal = ["plant.x"]
reference = [1.0]

[[objective]]
name = "effort"
measure = "mean_abs"
signal = ["pi.u"]

# The Boolean arrives: the plant saw every step's count.
[[constraint]]
name = "in_step"
measure = "final_abs"
signal = ["plant.in_step"]
lower = 1.0
'''

STOP, STEP = 10.0, 0.05
N = int(round(STOP / STEP))


def libpython() -> str:
    path = pathlib.Path(sysconfig.get_config_var("LIBDIR")) / sysconfig.get_config_var("LDLIBRARY")
    assert path.is_file(), f"the Python library {path} is missing (pythonfmu FMUs need it)"
    return str(path)


@pytest.fixture(scope="module")
def loop(tmp_path_factory):
    """The two FMUs, the loop and the problem in one folder."""
    folder = tmp_path_factory.mktemp("foreign")
    for name, source in [("pi.py", PI), ("msd.py", MSD)]:
        (folder / name).write_text(source)
        subprocess.run(["pythonfmu", "build", "-f", str(folder / name), "-d", str(folder)],
                       check=True, capture_output=True, cwd=folder,
                       env={**os.environ, "PATH": f"{pathlib.Path(os.sys.executable).parent}:{os.environ['PATH']}"})
    assert (folder / "PiController.fmu").is_file() and (folder / "MassSpringDamper.fmu").is_file()
    (folder / "loop.toml").write_text(LOOP)
    (folder / "problem.toml").write_text(PROBLEM)
    return folder


def master(master_bin, *args):
    env = {**os.environ, "LD_PRELOAD": libpython()}
    done = subprocess.run([str(master_bin), *args], capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    return done


class Loop:
    """The loop in fmpy: instantiate both FMUs, Gauss-Seidel in the system's order (the
    controller, then the plant), rows at t_k before the steps, as the master records them."""

    def __init__(self, folder):
        self.fmus = {}
        for name, file in [("pi", "PiController.fmu"), ("plant", "MassSpringDamper.fmu")]:
            md = read_model_description(str(folder / file))
            self.fmus[name] = (md, extract(str(folder / file)), {v.name: v.valueReference for v in md.modelVariables})

    def run(self, kp, ki):
        slaves = {}
        for name, (md, unzipdir, _) in self.fmus.items():
            s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                          modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
            s.instantiate()
            s.setupExperiment(startTime=0.0, stopTime=STOP)
            slaves[name] = s
        vr = {name: f[2] for name, f in self.fmus.items()}
        pi, plant = slaves["pi"], slaves["plant"]
        pi.setReal([vr["pi"]["Kp"], vr["pi"]["Ki"]], [kp, ki])
        pi.setString([vr["pi"]["tag"]], ["pi"])
        for s in slaves.values():
            s.enterInitializationMode()
        for s in slaves.values():
            s.exitInitializationMode()
        x = plant.getReal([vr["plant"]["x"]])[0]
        u = pi.getReal([vr["pi"]["u"]])[0]
        in_step = plant.getBoolean([vr["plant"]["in_step"]])[0]
        rows = [(0.0, x, u)]
        for k in range(N):
            t = k * STEP
            pi.setReal([vr["pi"]["y"]], [x])
            pi.setBoolean([vr["pi"]["enabled"]], [in_step])
            pi.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
            u = pi.getReal([vr["pi"]["u"]])[0]
            count = pi.getInteger([vr["pi"]["k"]])[0]
            plant.setReal([vr["plant"]["F"]], [u])
            plant.setInteger([vr["plant"]["k_in"]], [count])
            plant.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
            x = plant.getReal([vr["plant"]["x"]])[0]
            in_step = plant.getBoolean([vr["plant"]["in_step"]])[0]
            rows.append((t + STEP, x, u))
        for s in slaves.values():
            s.terminate()
            s.freeInstance()
        return np.array(rows)

    @staticmethod
    def iae(rows):
        t, e = rows[:, 0], np.abs(1.0 - rows[:, 1])
        return float(np.sum(0.5 * (t[1:] - t[:-1]) * (e[:-1] + e[1:])))


def test_the_master_exchanges_integer_and_boolean_and_sets_a_string(master_bin, loop, tmp_path):
    out = tmp_path / "run.csv"
    master(master_bin, "simulate", "--system", str(loop / "loop.toml"), "--out", str(out),
           "--set", "pi.Kp=2.0")
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == N + 1
    # pi.k counts the controller's steps that had the plant's Boolean in_step (true at every
    # step) as its input `enabled` (false until set); the plant saw each count in its own step.
    assert [int(float(r["pi.k"])) for r in rows] == list(range(N + 1))
    assert all(r["plant.in_step"] == "1.0" for r in rows[1:]), rows[:3]
    assert float(rows[-1]["plant.x"]) != 0.0
    # Without the String parameter, the controller refuses its first step; pythonfmu says so by
    # fmi2Discard with fmi2Terminated, and the run ends there, cleanly, after its first row.
    (tmp_path / "untagged.toml").write_text(
        LOOP.replace('tag = "pi"', "").replace('"PiController.fmu"', f'"{loop / "PiController.fmu"}"')
        .replace('"MassSpringDamper.fmu"', f'"{loop / "MassSpringDamper.fmu"}"'))
    env = {**os.environ, "LD_PRELOAD": libpython()}
    failed = subprocess.run([str(master_bin), "simulate", "--system", str(tmp_path / "untagged.toml"),
                             "--out", str(tmp_path / "untagged.csv")],
                            capture_output=True, text=True, env=env)
    assert failed.returncode == 0, failed.stderr
    assert "the FMU pi asked to end the simulation at t = 0 s" in failed.stdout, failed.stdout
    ended = json.loads((tmp_path / "untagged.csv.json").read_text())
    assert ended["terminated_by"] == ["pi", 0.0] and ended["rows"] == 1 and not ended["complete"], ended


def test_a_foreign_loop_tunes_through_a_problem_file_to_the_grid_optimum(master_bin, loop, tmp_path):
    out = tmp_path / "tuned"
    master(master_bin, "tune", "--problem", str(loop / "problem.toml"), "--pop", "20", "--gen", "10",
           "--out", str(out), "--quiet")
    summary = json.loads((out / "problem_summary.json").read_text())
    assert summary["columns"] == ["Kp", "Ki", "iae", "effort", "in_step"]
    best = next(b["point"] for b in summary["best"] if b["name"] == "min_iae")
    assert best["in_step"] == 1.0
    # Our own loop in fmpy gives the master's IAE at the master's best point.
    fmpy_loop = Loop(loop)
    again = Loop.iae(fmpy_loop.run(best["Kp"], best["Ki"]))
    assert again == pytest.approx(best["iae"], rel=1e-12), (again, best)
    # No point of a 12 x 12 grid over the same box (Ki log-spaced) is better.
    grid = [(kp, ki) for kp in np.linspace(0.1, 10.0, 12) for ki in np.geomspace(0.01, 5.0, 12)]
    grid_iae = [(Loop.iae(fmpy_loop.run(kp, ki)), kp, ki) for kp, ki in grid]
    grid_best = min(grid_iae)
    assert best["iae"] <= grid_best[0] * (1 + 1e-9), (best, grid_best)
    with open(out / "problem_pareto.csv") as f:
        front = list(csv.DictReader(f))
    assert len(front) >= 2
    assert all(0.1 <= float(r["Kp"]) <= 10.0 and 0.01 <= float(r["Ki"]) <= 5.0 for r in front)
