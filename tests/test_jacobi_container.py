"""The master's Jacobi loop (`master simulate --algorithm jacobi`) against fmpy's container FMU, a
third-party Jacobi master, on the same two packed FMUs.

The container (fmpy.container_fmu, the Rust container_fmu.so shipped with fmpy 0.3.32) wraps the
controller and the plant in one FMI 2.0 Co-Simulation FMU. It is configured here with inputs
q_ref_1..3, qd_ref_1..3 (mapped straight onto the controller's inputs), parameters Kp, Ki (mapped
onto the controller, set from their start values when the container is instantiated) and outputs
q_1..3, qd_1..3 (plant) and tau_1..3 (controller); connections plant.q_i, plant.qd_i ->
controller.q_i, controller.qd_i, then controller.tau_i -> plant.tau_i. Its value exchange (read in
its source, confirmed by this test):

- a set or get on a container variable goes straight to the component (no buffering);
- fmi2ExitInitializationMode: still in Initialization Mode, for each connection in the listed order
  get the source outputs and set them on the destination ("updateConnections"), then exit
  initialization for all components;
- fmi2DoStep(t_k, h): every component steps on the inputs it holds, then updateConnections passes
  the outputs at t_{k+1} on for the next step. So at step k all components see the values of t_k:
  a Jacobi loop. `parallelDoStep` would only run those doSteps on threads; in fmpy 0.3.32's binary
  it is a `todo!()` that aborts the process, so the components step one after the other, which
  exchanges exactly the same values because no connection is updated between them.

The master (cosim/src/runner.rs) in Jacobi mode: after initialization (enter init for all, read all
outputs, set all inputs, the reference at t_0, exit init for all, read all outputs) each step k sets
every FMU's inputs from the outputs read after step k-1 (after initialization for k = 0) and the
reference at t_k, then steps all of them. Hence over [t_k, t_k + h) the plant receives the
controller output read after the controller's doStep at t_{k-1}, i.e. tau_{k-1}; for k = 0 it
receives the controller's Initialization-Mode output, the law at the initial inputs with I = 0.
The container gives the plant the same value at k = 0 only because the plant -> controller
connections come first: the controller's Initialization-Mode output is read after its q, qd inputs
were set to the plant's initial state (the reference was set by us during initialization). With
the controller -> plant connection first the plant would receive the law at the controller's start
inputs q = qd = 0; test_the_initial_exchange_follows_the_connection_order shows that this changes
the trajectory from q(t_1) on.

Row convention. The master's CSV row k holds q(t_k), qd(t_k) (plant outputs read before its step k)
and tau_k, the controller's output from its doStep(t_k, h) (sampled, held over [t_k, t_k + h)); the
run ends at t_N, so the last row N repeats tau_{N-1}. Reading the container's outputs after its
doStep(t_k, h), fmpy-style at time t_{k+1}, gives q(t_{k+1}) but tau_k. So with read j = 0 taken
after initialization and read j = k + 1 after doStep(t_k, h) (k = 0..N; one extra step from t_N to
t_N + h supplies tau_N), master row k must equal the container's q, qd from read k and its tau from
read k + 1: q without shift, tau shifted by one communication point.

The reference inputs are set at every communication point from `master reference` (t_k = k h,
printed in shortest round-trip form), so there is no interpolation. Both masters call the same FMUs
with the same inputs in the same order per FMU, so the agreement is expected to be exact; the
tolerance is 1e-9.

One fmpy quirk is worked around here: fmpy's write_configuration copies the connectors' type
verbatim into container.json, and an FMI 2.0 component's "Real" is not a type the container
accepts ("unknown variant `Real`, expected one of `Float32`, `Float64`, ..."); the connectors are
therefore passed as Float64 variables carrying the same value references.
"""
import json
import pathlib
import subprocess
import time

import numpy as np
from fmpy import extract, read_model_description
from fmpy.container_fmu.cli import create_container_fmu
from fmpy.container_fmu.config import Component, Configuration, Connection
from fmpy.fmi2 import FMU2Slave
from fmpy.model_description import CoSimulation, DefaultExperiment, ModelDescription, ModelVariable

from conftest import FMU_DIR, Slave

H = 1e-3
JOINTS = (1, 2, 3)
PARAMETERS = {"Kp": "12", "Ki": "0.5"}
REF_NAMES = [f"q_ref_{i}" for i in JOINTS] + [f"qd_ref_{i}" for i in JOINTS]
OUT_NAMES = [f"q_{i}" for i in JOINTS] + [f"qd_{i}" for i in JOINTS] + [f"tau_{i}" for i in JOINTS]


def names(prefix):
    return [f"{prefix}_{i}" for i in JOINTS]


def run_master(master_bin, tmp_path, *args):
    out = tmp_path / "master.csv"
    sets = [a for name, value in PARAMETERS.items() for a in ("--set", f"controller.{name}={value}")]
    subprocess.run([str(master_bin), "simulate", "--fmu-dir", str(FMU_DIR), "--out", str(out), *sets, *args],
                   check=True, capture_output=True, text=True)
    data = np.genfromtxt(out, delimiter=",", names=True)
    summary = json.loads(pathlib.Path(f"{out}.json").read_text())
    return data, summary


def reference(master_bin, tmp_path):
    out = tmp_path / "ref.csv"
    subprocess.run([str(master_bin), "reference", "--out", str(out)], check=True, capture_output=True)
    return np.genfromtxt(out, delimiter=",", names=True)


def columns(data, prefix):
    return np.column_stack([data[n] for n in names(prefix)])


def as_float64(variable):
    """The connector as container.json needs it: same value reference, type Float64."""
    return ModelVariable(name=variable.name, valueReference=variable.valueReference, type="Float64",
                         causality=variable.causality, variability=variable.variability)


def build_container(controller_fmu, plant_fmu, directory, plant_first=True):
    """Packs the Jacobi container of the closed loop; returns its path."""
    cmd = read_model_description(str(controller_fmu))
    pmd = read_model_description(str(plant_fmu))
    cvar = {v.name: v for v in cmd.modelVariables}
    pvar = {v.name: v for v in pmd.modelVariables}
    controller = Component(name="controller", filename=pathlib.Path(controller_fmu), modelDescription=cmd)
    plant = Component(name="plant", filename=pathlib.Path(plant_fmu), modelDescription=pmd)

    def real(name, causality, variability="continuous", start=None):
        return ModelVariable(type="Real", name=name, causality=causality, variability=variability, start=start)

    # The container maps value reference i >= 1 to the i-th mapping; 0 is its time.
    variables = [real("time", "independent")]
    mappings = {}
    for name in REF_NAMES:
        v = real(name, "input", start="0.0")
        variables.append(v)
        mappings[v] = [(controller, cvar[name])]
    for name, value in PARAMETERS.items():
        v = real(name, "parameter", "fixed", start=value)
        variables.append(v)
        mappings[v] = [(controller, cvar[name])]
    for name in OUT_NAMES:
        v = real(name, "output")
        variables.append(v)
        mappings[v] = [(controller, cvar[name])] if name.startswith("tau") else [(plant, pvar[name])]
    state = names("q") + names("qd")
    plant_to_controller = Connection(plant, [as_float64(pvar[n]) for n in state],
                                     controller, [as_float64(cvar[n]) for n in state])
    controller_to_plant = Connection(controller, [as_float64(cvar[n]) for n in names("tau")],
                                     plant, [as_float64(pvar[n]) for n in names("tau")])
    md = ModelDescription(
        fmiVersion="2.0", modelName="DeltaRobotJacobiContainer", instantiationToken="{delta-robot-jacobi-container}",
        coSimulation=CoSimulation(modelIdentifier="container_fmu", fixedInternalStepSize=H),
        defaultExperiment=DefaultExperiment(startTime="0", stopTime="4", stepSize=str(H)),
        modelVariables=variables)
    config = Configuration(
        parallelDoStep=False, modelDescription=md, components=[controller, plant],
        connections=[plant_to_controller, controller_to_plant] if plant_first
        else [controller_to_plant, plant_to_controller],
        variableMappings=mappings)
    directory.mkdir(parents=True)
    build_dir = directory / "build"
    build_dir.mkdir()
    path = directory / "container.fmu"
    create_container_fmu(config, build_dir, path)
    return path


def run_container(path, ref, unzipdir):
    """Drives the container with FMU2Slave; returns the reads j = 0..N+1 (after initialization and
    after each doStep(t_k, h), k = 0..N) of q, qd, tau as an (N + 2, 9) array."""
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    ref_vrs = [vr[n] for n in REF_NAMES]
    out_vrs = [vr[n] for n in OUT_NAMES]
    refs = np.column_stack([ref[n] for n in REF_NAMES])
    n = len(refs) - 1
    messages = []

    def log(component_environment, instance_name, status, category, message):
        messages.append(message.decode())

    extract(str(path), unzipdir=str(unzipdir))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(unzipdir), modelIdentifier="container_fmu",
                    instanceName="container")
    reads = np.zeros((n + 2, len(OUT_NAMES)))
    try:
        fmu.instantiate(loggingOn=False, callbacks=Slave._callbacks(log))
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.setReal(ref_vrs, list(refs[0]))
        fmu.exitInitializationMode()
        reads[0] = fmu.getReal(out_vrs)
        for k in range(n + 1):
            fmu.setReal(ref_vrs, list(refs[k]))
            fmu.doStep(k * H, H)
            reads[k + 1] = fmu.getReal(out_vrs)
        fmu.terminate()
    except Exception as e:
        raise AssertionError(f"the container failed: {e}; its messages: {messages}") from e
    finally:
        fmu.freeInstance()
    return reads


def rows_of(reads):
    """The container's reads in the master's row convention: q, qd of row k from read k, tau_k from
    read k + 1 (the controller's output after its doStep(t_k, h)); the master's last row N holds
    tau_{N-1} (its run ends at t_N), which is read N."""
    tau = np.vstack([reads[1:-1, 6:9], reads[-2:-1, 6:9]])
    return reads[:-1, 0:3], reads[:-1, 3:6], tau


def test_master_jacobi_matches_fmpy_container(master_bin, controller_fmu, plant_fmu, tmp_path):
    data, summary = run_master(master_bin, tmp_path, "--algorithm", "jacobi")
    assert summary["complete"] and summary["algorithm"] == "jacobi"
    ref = reference(master_bin, tmp_path)
    n = len(ref) - 1
    assert n == 4000 and len(data) == n + 1
    t = np.arange(n + 1) * H
    assert np.allclose(data["time"], t, rtol=0, atol=1e-12)
    assert np.allclose(ref["time"], t, rtol=0, atol=1e-12)
    # The master's recorded reference is the one fed to the container.
    assert np.max(np.abs(columns(data, "q_ref") - columns(ref, "q_ref"))) <= 1e-14

    start = time.perf_counter()
    reads = run_container(build_container(controller_fmu, plant_fmu, tmp_path / "container"), ref,
                          tmp_path / "container_unzipped")
    elapsed = time.perf_counter() - start
    q, qd, tau = rows_of(reads)
    dq = np.max(np.abs(columns(data, "q") - q))
    dqd = np.max(np.abs(columns(data, "qd") - qd))
    dtau = np.max(np.abs(columns(data, "tau") - tau))
    print(f"container run {elapsed:.2f} s; max |dq| = {dq:.3e} rad, max |dqd| = {dqd:.3e} rad/s, "
          f"max |dtau| = {dtau:.3e} N m")
    assert dq <= 1e-9, dq
    assert dqd <= 1e-9, dqd
    assert dtau <= 1e-9, dtau

    # The robot starts at rest at q_ref(0) and moves: the comparison is not between constants.
    assert np.allclose(q[0], columns(ref, "q_ref")[0], rtol=0, atol=1e-12) and np.all(qd[0] == 0.0)
    assert np.max(np.abs(q - q[0])) > 1e-3 and np.max(np.abs(tau)) > 1.0

    # The container's output after initialization is the law at the initial inputs with I = 0,
    # which is also tau_0 (the controller's doStep at t_0 on the same inputs, I_0 = 0). So in both
    # loops the plant is driven by tau_0 over [t_0, t_1) and again over [t_1, t_2), then by
    # tau_{k-1} over [t_k, t_k + h).
    assert np.max(np.abs(reads[0, 6:9] - tau[0])) <= 1e-12

    # Objectives from the container's samples against the master's summary.
    e = np.abs(columns(ref, "q_ref") - q)
    f1 = sum(np.trapezoid(t * e[:, i], t) for i in range(3))
    f2 = sum(np.mean(np.abs(tau[:-1, i])) for i in range(3))
    assert abs(summary["f1"] - f1) <= 1e-9 * abs(f1)
    assert abs(summary["f2"] - f2) <= 1e-9 * abs(f2)

    # The comparison tells the algorithms apart: the master's Gauss-Seidel loop (controller first,
    # tau_k acts over [t_k, t_k + h)) is measurably different from the container.
    gs, gs_summary = run_master(master_bin, tmp_path)
    assert gs_summary["algorithm"] == "gauss-seidel"
    assert np.max(np.abs(columns(gs, "q") - q)) > 1e-6
    assert np.max(np.abs(columns(gs, "tau") - tau)) > 1e-3
    # ... and without the one-step shift of tau the Jacobi rows would not match either.
    assert np.max(np.abs(columns(data, "tau") - reads[:-1, 6:9])) > 1e-3


def test_the_initial_exchange_follows_the_connection_order(master_bin, controller_fmu, plant_fmu, tmp_path):
    """The container's updateConnections at initialization is a sequential pass in the order of
    the connections. With controller.tau -> plant.tau listed first, the plant starts with the law
    evaluated at the controller's start inputs (q = qd = 0, the reference already set), not at the
    robot's initial state: q(t_0) and tau_0 are unchanged, q(t_1) differs. The master's Jacobi
    convention (the plant's first input is the controller's output after initialization) is the
    container's with plant -> controller first, as in the test above."""
    data, _ = run_master(master_bin, tmp_path, "--algorithm", "jacobi")
    ref = reference(master_bin, tmp_path)
    reads = run_container(build_container(controller_fmu, plant_fmu, tmp_path / "container", plant_first=False),
                          ref, tmp_path / "container_unzipped")
    q, _, tau = rows_of(reads)
    dq = np.max(np.abs(columns(data, "q") - q), axis=1)
    dtau = np.max(np.abs(columns(data, "tau") - tau), axis=1)
    assert dq[0] == 0.0 and dtau[0] == 0.0
    assert dq[1] > 1e-9
    assert np.max(dq) > 1e-5 and np.max(dtau) > 1e-2
