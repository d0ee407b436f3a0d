"""An importer's view of the FMU libraries' memory: load, use and unload each packed library many
times, as fmpy's simulate_fmu does once per run, and check that the process does not grow.

A library that kept heap memory in a static (a cache, a logger, a function table) would lose it
on every unload: 10,000 loads of a library that loses 166 bytes each grow the process by about
2 MB. The bound is 1 MB over the whole loop, after a warm-up of 2,000 loads that lets Python's
and the C library's allocators reach their steady state.
"""
import os
import pathlib

import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

from conftest import fmu_path

ALL_FMUS = ["it2flc_controller", "delta_robot", "delta_trajectory"]
#: Growth of the resident set allowed over a whole loop.
MAX_GROWTH_BYTES = 1 << 20
#: Loads (or runs) before the measurement: the first few thousand loads grow Python's and the C
#: library's arenas by up to about 0.7 MB, once; after them the growth of a sound library is 0.
WARM_UP = 2000


def resident_bytes() -> int:
    """The resident set of this process (Linux: /proc/self/statm, in pages)."""
    pages = int(pathlib.Path("/proc/self/statm").read_text().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE")


def mapped(library: pathlib.Path) -> bool:
    """Whether the shared library is mapped into this process now."""
    return str(library.resolve()) in pathlib.Path("/proc/self/maps").read_text()


@pytest.fixture(scope="module", params=ALL_FMUS)
def unpacked(request):
    path = fmu_path(request.param)
    md = read_model_description(str(path))
    unzipdir = pathlib.Path(extract(str(path)))
    library = unzipdir / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"
    assert library.is_file(), library
    return md, unzipdir, library


def load_use_unload(md, unzipdir: pathlib.Path) -> None:
    """One run as simulate_fmu makes it: load, instantiate, initialize, step, free, unload."""
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=str(unzipdir),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="leak",
    )
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    fmu.terminate()
    fmu.freeInstance()
    fmu.freeLibrary()


def test_ten_thousand_loads_and_unloads_keep_the_process_size(unpacked):
    md, unzipdir, library = unpacked
    for _ in range(WARM_UP):
        load_use_unload(md, unzipdir)
    # The library really leaves the process: else a leak could hide in a mapping that stays.
    assert not mapped(library), f"{library} is still mapped after freeLibrary (dlclose)"
    before = resident_bytes()
    for _ in range(10_000):
        load_use_unload(md, unzipdir)
    growth = resident_bytes() - before
    assert not mapped(library)
    assert growth < MAX_GROWTH_BYTES, (
        f"{md.modelName}: the process grew by {growth} bytes over 10,000 loads and unloads"
    )


def test_a_thousand_simulate_fmu_runs_keep_the_process_size(unpacked):
    md, unzipdir, library = unpacked

    def run():
        result = simulate_fmu(
            str(unzipdir), model_description=md, fmi_type="CoSimulation",
            stop_time=0.01, output_interval=1e-3,
        )
        assert len(result) == 11

    for _ in range(WARM_UP // 10):
        run()
    assert not mapped(library)
    before = resident_bytes()
    for _ in range(1_000):
        run()
    growth = resident_bytes() - before
    assert growth < MAX_GROWTH_BYTES, (
        f"{md.modelName}: the process grew by {growth} bytes over 1,000 simulate_fmu runs"
    )
