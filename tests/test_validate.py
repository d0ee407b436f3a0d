"""Every packed FMU passes fmpy's validation (XML schema, ModelStructure, start values, units)."""
import zipfile

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from conftest import FMU_IDS, fmu_path

#: The FMUs validated here: every shipped one, the reference FMU included.
VALIDATED_IDS = FMU_IDS + [i for i in ("delta_trajectory",) if i not in FMU_IDS]


@pytest.mark.parametrize("model_identifier", VALIDATED_IDS)
def test_fmpy_validation_finds_no_problem(model_identifier):
    path = fmu_path(model_identifier)
    assert validate_fmu(str(path)) == []


@pytest.mark.parametrize("model_identifier", VALIDATED_IDS)
def test_archive_layout_and_capabilities(model_identifier):
    path = fmu_path(model_identifier)
    names = set(zipfile.ZipFile(path).namelist())
    assert {"modelDescription.xml", f"binaries/linux64/{model_identifier}.so", "documentation/index.html"} <= names
    md = read_model_description(str(path))
    assert md.fmiVersion == "2.0"
    cs = md.coSimulation
    assert cs is not None and cs.modelIdentifier == model_identifier
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert not cs.canBeInstantiatedOnlyOncePerProcess
    # Every Real variable with a physical meaning has a declared unit.
    units = {u.name for u in md.unitDefinitions}
    for v in md.modelVariables:
        if v.unit is not None:
            assert v.unit in units
