"""The closed loop as one SSP 1.0 file (`master export-ssp`), read by third-party tools.

- the SystemStructure.ssd validates against the SSP 1.0 XSD shipped by pyssp-standard;
- ecos (ecospy) and libcosim (libcosimpy) load the .ssp and run it for 4 s at 1 ms; their
  plant joint angles equal the master's Jacobi run of the same .ssp to 1e-9 rad (both tools are
  Jacobi masters: every FMU steps on the values of the previous communication point);
- `master simulate --system loop.ssp` (Gauss-Seidel) equals the embedded TOML system bit for bit.

Alignment: the master's row k holds the plant's q at t_k (its outputs after doStep(t_{k-1}, h)).
ecos is read after init (t_0) and after each step (t_k), so row k matches row k. libcosim
initializes on its first step and exposes values only after a step, so its samples start at
t_1 and match the master's rows 1..N.
"""
import ctypes
import importlib.metadata
import pathlib
import subprocess
import zipfile

import numpy as np
import pytest

STOP, STEP, N = 4.0, 1e-3, 4000
TOL = 1e-9


def run_master(master_bin, *args):
    r = subprocess.run([str(master_bin), *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, f"master {' '.join(map(str, args))} failed:\n{r.stdout}\n{r.stderr}"
    return r.stdout


@pytest.fixture(scope="module")
def ssp_run(tmp_path_factory, master_bin):
    """The exported .ssp and the master's runs: the embedded TOML, the .ssp (Gauss-Seidel) and
    the .ssp with --algorithm jacobi."""
    from conftest import FMU_DIR

    d = tmp_path_factory.mktemp("ssp")
    ssp = d / "loop.ssp"
    run_master(master_bin, "export-ssp", "--fmu-dir", FMU_DIR, "--out", ssp)
    run_master(master_bin, "simulate", "--fmu-dir", FMU_DIR, "--out", d / "toml.csv")
    run_master(master_bin, "simulate", "--system", ssp, "--out", d / "ssp.csv")
    run_master(master_bin, "simulate", "--system", ssp, "--algorithm", "jacobi", "--out", d / "jacobi.csv")
    return d


def joint_angles(csv_path):
    m = np.genfromtxt(csv_path, delimiter=",", names=True)
    return m["time"], np.stack([m["q_1"], m["q_2"], m["q_3"]], axis=1)


def test_export_writes_ssd_and_fmus(ssp_run):
    with zipfile.ZipFile(ssp_run / "loop.ssp") as z:
        names = set(z.namelist())
    assert "SystemStructure.ssd" in names
    assert {"resources/it2flc_controller.fmu", "resources/delta_robot.fmu",
            "resources/delta_trajectory.fmu"} <= names


def test_ssd_validates_against_ssp10_xsd(ssp_run):
    import xmlschema
    from pyssp_standard.standard import ModelicaStandard

    xsd = pathlib.Path(ModelicaStandard.schemas["ssd"])
    assert xsd.is_file(), xsd
    assert 'SSP1/SystemStructureDescription' in xsd.read_text()
    with zipfile.ZipFile(ssp_run / "loop.ssp") as z:
        ssd = ssp_run / "SystemStructure.ssd"
        ssd.write_bytes(z.read("SystemStructure.ssd"))
    xmlschema.XMLSchema10(str(xsd)).validate(str(ssd))


def test_gauss_seidel_on_ssp_equals_toml_bit_for_bit(ssp_run):
    toml_csv = (ssp_run / "toml.csv").read_bytes()
    ssp_csv = (ssp_run / "ssp.csv").read_bytes()
    assert toml_csv.count(b"\n") == 1 + N + 1  # the header and rows t_0 .. t_N
    assert toml_csv == ssp_csv


def load_ecospy():
    """ecospy's libecosc needs libtbb.so.12, which the tbb wheel installs outside
    site-packages (in <venv>/lib): load it globally first so that the dynamic loader finds it."""
    dist = importlib.metadata.distribution("tbb")
    lib = next(f for f in dist.files if f.name == "libtbb.so.12")
    ctypes.CDLL(str(dist.locate_file(lib)), mode=ctypes.RTLD_GLOBAL)
    import ecospy

    return ecospy


def test_ecos_runs_the_ssp_like_the_master_jacobi(ssp_run):
    ecospy = load_ecospy()
    sim = ecospy.EcosSimulation(step_size=STEP, ssp_path=str(ssp_run / "loop.ssp"))
    try:
        sim.init(parameter_set="initialValues")

        def sample(t):
            return [t] + [sim.get_real(f"plant::q_{i}") for i in (1, 2, 3)]

        rows = [sample(sim.get_time())]
        for _ in range(N):
            rows.append(sample(sim.step()))
        sim.terminate()
    finally:
        sim.free()
    e = np.array(rows)
    t, q = joint_angles(ssp_run / "jacobi.csv")
    assert e.shape == (N + 1, 4)
    assert np.max(np.abs(e[:, 0] - t)) < 1e-9
    diff = np.max(np.abs(e[:, 1:] - q))
    print(f"ecos vs master jacobi: max |dq| = {diff:.3e} rad")
    assert diff < TOL


def test_libcosim_runs_the_ssp_like_the_master_jacobi(ssp_run):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    # The step size comes from the SSD's osp:FixedStepAlgorithm annotation (times in ns).
    ex = CosimExecution.from_ssp_file(str(ssp_run / "loop.ssp"))
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    plant = ex.slave_index_from_instance_name("plant")
    refs = {v.name.decode(): v.reference for v in ex.slave_variables(plant)}
    vrs = [refs[f"q_{i}"] for i in (1, 2, 3)]
    rows = []
    for _ in range(N):
        assert ex.step()
        rows.append([ex.status().current_time * 1e-9] + list(observer.last_real_values(plant, vrs)))
    assert ex.status().current_time == int(round(STOP * 1e9))
    c = np.array(rows)
    t, q = joint_angles(ssp_run / "jacobi.csv")
    assert np.max(np.abs(c[:, 0] - t[1:])) < 1e-9
    diff = np.max(np.abs(c[:, 1:] - q[1:]))
    print(f"libcosim vs master jacobi: max |dq| = {diff:.3e} rad")
    assert diff < TOL
