"""First contact on a fresh machine and in other tools: the set-up finds libclang the way
bindgen does, every FMU runs alone on its DefaultExperiment, the binaries load on glibc 2.17
hosts and carry no debug info, and the cross-check folders pass fmpy's vendor-repository
validator with fmpy's own results."""
import os
import pathlib
import shutil
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from elftools.elf.elffile import ELFFile
from fmpy import read_model_description, simulate_fmu
from fmpy.cross_check.validate_vendor_repo import validate_repo
from fmpy.util import read_csv, read_ref_opt_file, write_csv

from conftest import FMU_DIR, ROOT, fmu_path

#: Every FMU the project ships, with the interfaces it offers.
INTERFACES = {
    "it2flc_controller": ["CoSimulation"],
    "delta_robot": ["CoSimulation", "ModelExchange"],
    "delta_trajectory": ["CoSimulation"],
}
RUNS = [(i, t) for i, types in INTERFACES.items() for t in types]

LIBCLANG_SH = ROOT / "scripts" / "libclang.sh"
ELF64 = b"\x7fELF\x02\x01\x01" + bytes(9)


def find_libclang(*dirs, env=None):
    """Runs the set-up's find_libclang in bash; returns (exit code, printed path)."""
    quoted = " ".join(f"'{d}'" for d in dirs)
    r = subprocess.run(
        ["bash", "-c", f"source '{LIBCLANG_SH}' && find_libclang {quoted}"],
        capture_output=True, text=True, env=env if env is not None else os.environ.copy(),
    )
    return r.returncode, r.stdout.strip()


def test_setup_never_takes_libclang_cpp_for_libclang(tmp_path):
    only_cpp = tmp_path / "only-cpp"
    only_cpp.mkdir()
    (only_cpp / "libclang-cpp.so.14").write_bytes(ELF64)
    (only_cpp / "libclang-cpp.so").write_bytes(ELF64)
    assert find_libclang(only_cpp) == (1, "")
    # LIBCLANG_PATH alone decides when set, as in clang-sys: a folder with libclang-cpp only.
    env = dict(os.environ, LIBCLANG_PATH=str(only_cpp))
    assert find_libclang(env=env) == (1, "")
    env["LIBCLANG_PATH"] = str(only_cpp / "libclang-cpp.so.14")
    assert find_libclang(env=env) == (1, "")


def test_setup_takes_the_names_bindgen_loads(tmp_path):
    d = tmp_path / "llvm"
    d.mkdir()
    (d / "libclang-cpp.so.14").write_bytes(ELF64)
    (d / "libclang.so.1").write_text("not a shared library")
    assert find_libclang(d) == (1, ""), "a file that is not a 64-bit ELF is no libclang"
    for name in ("libclang.so", "libclang-14.so", "libclang.so.14", "libclang-14.so.1"):
        e = tmp_path / name.replace(".", "_")
        e.mkdir()
        (e / "libclang-cpp.so.14").write_bytes(ELF64)
        (e / name).write_bytes(ELF64)
        assert find_libclang(e) == (0, str(e / name))
        env = dict(os.environ, LIBCLANG_PATH=str(e / name))
        assert find_libclang(env=env) == (0, str(e / name))


def test_setup_finds_this_machines_libclang():
    # scripts/test.sh ran the set-up, so bindgen's libclang is here, and it is not libclang-cpp.
    code, path = find_libclang(env={k: v for k, v in os.environ.items() if k != "LIBCLANG_PATH"})
    assert code == 0 and "-cpp." not in pathlib.Path(path).name


@pytest.mark.parametrize("model_identifier,fmi_type", RUNS)
def test_every_fmu_runs_alone_on_its_default_experiment(model_identifier, fmi_type):
    path = fmu_path(model_identifier)
    md = read_model_description(str(path))
    de = md.defaultExperiment
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (0.0, 4.0, 0.001)
    result = simulate_fmu(str(path), fmi_type=fmi_type)
    assert result["time"][0] == 0.0 and result["time"][-1] == pytest.approx(4.0)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    assert outputs and set(outputs) <= set(result.dtype.names)
    for name in outputs:
        assert np.all(np.isfinite(result[name])), name


def glibc_versions(elf):
    section = elf.get_section_by_name(".gnu.version_r")
    versions = []
    for _, auxiliaries in section.iter_versions():
        for aux in auxiliaries:
            if aux.name.startswith("GLIBC_"):
                versions.append(tuple(int(p) for p in aux.name[len("GLIBC_"):].split(".")))
    return versions


@pytest.mark.parametrize("model_identifier", list(INTERFACES))
def test_binaries_need_at_most_glibc_2_17_and_are_stripped(model_identifier, tmp_path):
    so = tmp_path / f"{model_identifier}.so"
    with zipfile.ZipFile(fmu_path(model_identifier)) as z:
        so.write_bytes(z.read(f"binaries/linux64/{model_identifier}.so"))
    with open(so, "rb") as f:
        elf = ELFFile(f)
        versions = glibc_versions(elf)
        assert versions, "the library links glibc, so it names glibc symbol versions"
        assert max(versions) <= (2, 17), f"needs GLIBC_{'.'.join(map(str, max(versions)))}"
        sections = [s.name for s in elf.iter_sections()]
        assert not [s for s in sections if s.startswith(".debug")], sections
        assert ".symtab" not in sections, "symbols not stripped"
        exported = {s.name for s in elf.get_section_by_name(".dynsym").iter_symbols()}
        assert {"fmi2Instantiate", "fmi2DoStep", "fmi2GetReal"} <= exported
    assert so.stat().st_size < 2_000_000


def test_cross_check_folders_pass_fmpys_vendor_validator_with_fmpys_results(tmp_path):
    import fmpy

    repo = tmp_path / "vendor"
    shutil.copytree(FMU_DIR / "cross-check", repo)
    simulated = 0
    for fmi_type in ("cs", "me"):
        base = repo / "fmus" / "2.0" / fmi_type / "linux64" / "it2flc-delta"
        for model_dir in sorted(p for p in base.glob("*/*") if p.is_dir()):
            model = model_dir.name
            opts = read_ref_opt_file(str(model_dir / f"{model}_ref.opt"))
            reference = read_csv(str(model_dir / f"{model}_ref.csv"))
            in_csv = model_dir / f"{model}_in.csv"
            result = simulate_fmu(
                str(model_dir / f"{model}.fmu"),
                fmi_type="CoSimulation" if fmi_type == "cs" else "ModelExchange",
                start_time=opts["StartTime"], stop_time=opts["StopTime"],
                step_size=opts["StepSize"] if fmi_type == "cs" else None,
                output_interval=opts["StepSize"] if fmi_type == "cs" else 0.01,
                relative_tolerance=opts["RelTol"],
                input=read_csv(str(in_csv)) if in_csv.is_file() else None,
                output=list(reference.dtype.names[1:]),
            )
            out = (repo / "results" / "2.0" / fmi_type / "linux64" / "fmpy" / fmpy.__version__
                   / "it2flc-delta" / model_dir.parent.name / model)
            out.mkdir(parents=True)
            write_csv(str(out / f"{model}_out.csv"), result)
            (out / "passed").touch()
            simulated += 1
    fmu_count, result_count, problems = validate_repo(str(repo))
    assert problems == []
    assert fmu_count == len(RUNS) == simulated == result_count
    cli = subprocess.run(
        [sys.executable, "-m",
         "fmpy.cross_check.validate_vendor_repo", str(repo)],
        capture_output=True, text=True,
    )
    assert cli.returncode == 0, cli.stdout + cli.stderr
    assert "0 problems found" in cli.stdout
