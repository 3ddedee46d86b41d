"""The .fmu archive and its model description."""

import zipfile
from pathlib import Path

from fmpy.validation import validate_fmu

from conftest import ROOT


def test_fmpy_validate_reports_no_problem(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_the_shipped_library_is_stripped_and_small(fmu_path):
    info = zipfile.ZipFile(fmu_path).getinfo("binaries/linux64/QuadLegController.so")
    assert info.file_size <= 4 * 1024 * 1024, info.file_size
    sections = elf_sections(zipfile.ZipFile(fmu_path).read("binaries/linux64/QuadLegController.so"))
    assert ".dynsym" in sections and ".text" in sections, sections
    assert not [n for n in sections if n.startswith(".debug") or n == ".symtab"], sections


def elf_sections(so):
    """The section names of a 64-bit little-endian ELF file."""
    import struct

    assert so[:4] == b"\x7fELF" and so[4] == 2 and so[5] == 1
    shoff, = struct.unpack_from("<Q", so, 0x28)
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", so, 0x3A)
    def header(i):
        return struct.unpack_from("<IIQQQQ", so, shoff + i * shentsize)
    names_at = header(shstrndx)[4]
    def name(offset):
        end = so.index(b"\0", names_at + offset)
        return so[names_at + offset:end].decode()
    return [name(header(i)[0]) for i in range(shnum)]


def test_archive_layout(fmu_path):
    names = set(zipfile.ZipFile(fmu_path).namelist())
    assert {"modelDescription.xml", "binaries/linux64/QuadLegController.so", "documentation/index.html"} <= names
    assert not any(n.startswith("binaries/linux64/lib") for n in names)


def test_shipped_model_description_is_the_generated_one(fmu_path):
    packaged = zipfile.ZipFile(fmu_path).read("modelDescription.xml").decode()
    shipped = (ROOT / "modelDescription/modelDescription.xml").read_text()
    assert packaged == shipped, "run `cargo xtask fmu` and commit modelDescription/"


def test_every_variable_has_a_description_and_reals_have_units(md):
    assert md.coSimulation.modelIdentifier == "QuadLegController"
    assert md.coSimulation.canHandleVariableCommunicationStepSize
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    for v in md.modelVariables:
        assert v.description, v.name
        if v.type == "Real":
            assert v.unit, v.name
    by_name = {v.name: v for v in md.modelVariables}
    assert by_name["p[1]"].displayUnit == "mm" and by_name["q[2]"].displayUnit == "deg"
    # Enumerations are Enumerations of their declared types, as FMI 2.0 and
    # Simulink's drop-down lists want them.
    controller = by_name["controller"]
    assert controller.type == "Enumeration" and controller.declaredType.name == "Controller"
    assert controller.start == "3"
    assert by_name["plant"].type == "Enumeration" and by_name["plant"].declaredType.name == "PlantMode"
    assert "SMC = 1" not in controller.description, "the items are the type's, not the description's"
    types = {t.name: {i.name: i.value for i in t.items} for t in md.typeDefinitions}
    assert types["Controller"] == {"SMC": "1", "TJ": "2", "ATJ": "3"}
    assert types["PlantMode"] == {"embedded": "1", "external": "2", "shm": "3"}
    assert by_name["plant_substeps"].type == "Integer" and by_name["plant_substeps"].max == "100"
    assert by_name["smc.Phi"].min == "0" and by_name["control_period"].max == "1"


def test_the_model_description_is_valid_against_the_fmi_2_xsd(fmu_path):
    """fmpy ships the standard's schema files; lxml checks the XML against them."""
    import fmpy
    from lxml import etree

    xsd = Path(fmpy.__file__).parent / "schema" / "fmi2" / "fmi2ModelDescription.xsd"
    schema = etree.XMLSchema(etree.parse(str(xsd)))
    xml = etree.fromstring(zipfile.ZipFile(fmu_path).read("modelDescription.xml"))
    assert schema.validate(xml), schema.error_log
    # And the schema does reject a broken one: the check can fail.
    broken = etree.fromstring(zipfile.ZipFile(fmu_path).read("modelDescription.xml"))
    broken.find("ModelVariables")[0].set("causality", "sideways")
    assert not schema.validate(broken)


def test_the_variables_of_the_issue_exist(vr):
    names = ["controller", "plant", "mass_uncertainty", "control_period", "plant_substeps"]
    for base in ["deviation", "gravity", "q_meas", "qd_meas", "tau", "q", "qd", "p", "p_d", "e", "rmse", "Kp", "Kd"]:
        names += [f"{base}[{i}]" for i in (1, 2, 3)]
    names += ["rmse_norm", "energy", "tj.Kp[1]", "atj.Gamma_PP[3]", "atj.omega_n", "smc.lambda[2]", "smc.Phi", "path.step_length"]
    missing = [n for n in names if n not in vr]
    assert not missing


def test_documentation_covers_variables_and_simulink(unzipped, vr):
    html = Path(unzipped, "documentation/index.html").read_text()
    assert "Simulink" in html and "FMU Import" in html
    for name in ["q_meas[1]", "tau[3]", "atj.Gamma_dI[2]", "rmse_norm"]:
        assert f"<code>{name}</code>" in html, name


def test_the_ssp_copy_writes_enumerations_as_integers_for_libcosim(ssp_controller_fmu, md):
    """The SSP's controller is the same binary with its description in the
    integer-enumerations dialect, so libcosim (which drops Enumeration variables)
    can set `plant = external`. It is valid FMI 2.0 with a GUID of its own, and
    the binary accepts both GUIDs."""
    from fmpy import read_model_description
    from fmpy.validation import validate_fmu

    assert validate_fmu(ssp_controller_fmu) == []
    copy = read_model_description(ssp_controller_fmu)
    assert copy.guid != md.guid
    by_name = {v.name: v for v in copy.modelVariables}
    controller = by_name["controller"]
    assert controller.type == "Integer" and controller.start == "3"
    assert (controller.min, controller.max) == ("1", "3")
    assert "SMC = 1, TJ = 2, ATJ = 3" in controller.description
    assert "embedded = 1, external = 2, shm = 3" in by_name["plant"].description
    assert {t.name for t in copy.typeDefinitions} == {t.name for t in md.typeDefinitions}
    # Everything but the enumerations' form is the shipped description's.
    shipped = {v.name: (v.valueReference, v.causality, v.variability) for v in md.modelVariables}
    assert {v.name: (v.valueReference, v.causality, v.variability) for v in copy.modelVariables} == shipped
    packaged = zipfile.ZipFile(ssp_controller_fmu).read("modelDescription.xml").decode()
    tracked = ROOT / "modelDescription/integer-enumerations/modelDescription.xml"
    assert packaged == tracked.read_text(), "run `cargo xtask fmu`"
