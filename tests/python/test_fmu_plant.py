"""QuadLegPlant.fmu: the leg's plant as an FMU, alone, under misuse, and closed
around the controller FMU by a hand-written Gauss-Seidel master."""

import ctypes
import zipfile
from pathlib import Path

import pytest
from fmpy.validation import validate_fmu

from conftest import CODES, ERROR, PLANT_MODES, ROOT, fails

T = 1e-3
Q = ["q[1]", "q[2]", "q[3]"]
QD = ["qd[1]", "qd[2]", "qd[3]"]
TAU = ["tau[1]", "tau[2]", "tau[3]"]


def test_fmpy_validate_and_the_xsd_accept_it(plant_fmu_path):
    import fmpy
    from lxml import etree

    assert validate_fmu(plant_fmu_path) == []
    xsd = Path(fmpy.__file__).parent / "schema" / "fmi2" / "fmi2ModelDescription.xsd"
    schema = etree.XMLSchema(etree.parse(str(xsd)))
    xml = etree.fromstring(zipfile.ZipFile(plant_fmu_path).read("modelDescription.xml"))
    assert schema.validate(xml), schema.error_log


def test_the_shipped_description_is_the_generated_one(plant_fmu_path):
    packaged = zipfile.ZipFile(plant_fmu_path).read("modelDescription.xml").decode()
    assert packaged == (ROOT / "modelDescription/QuadLegPlant.xml").read_text(), "run `cargo xtask fmu`"


def test_its_variables_are_the_issues(plant_md):
    by_name = {v.name: v for v in plant_md.modelVariables}
    for base, causality in [("tau", "input"), ("q", "output"), ("qd", "output"), ("p", "output"), ("deviation", "parameter"), ("gravity", "parameter")]:
        for i in (1, 2, 3):
            assert by_name[f"{base}[{i}]"].causality == causality, base
    assert by_name["mass_uncertainty"].causality == "parameter"
    assert by_name["plant_substeps"].type == "Integer"
    assert by_name["leg.mass[2]"].unit == "kg"
    assert plant_md.coSimulation.canGetAndSetFMUstate and plant_md.coSimulation.canSerializeFMUstate


def test_outputs_before_initialization_ends_show_the_initial_state(plant_slave, slave):
    """q(0) = IK(path.start + deviation), the same as the controller's embedded plant."""
    p = plant_slave().instantiate()
    p.fmu.setupExperiment(startTime=0.0)
    p.fmu.enterInitializationMode()
    c = slave().start()
    assert p.get(*Q) == c.get(*Q)
    assert p.get(*QD) == [0.0, 0.0, 0.0]
    assert p.get("p[1]", "p[2]", "p[3]") == c.get("p[1]", "p[2]", "p[3]")


@pytest.mark.parametrize("controller", ["SMC", "TJ", "ATJ"])
def test_gauss_seidel_around_the_controller_is_the_embedded_loop_bit_for_bit(plant_slave, slave, controller):
    """Controller first, then the plant, within each step: the study's loop, where
    τ_k acts over [t_k, t_k+1]. Every tick's torque and state equal the embedded run's."""
    code = CODES[controller]
    reals = {"mass_uncertainty": 0.25}
    embedded = slave("embedded").start(ints={"controller": code}, reals=reals)
    ctrl = slave("controller").start(ints={"controller": code, "plant": PLANT_MODES["external"]}, reals=reals)
    plant = plant_slave("plant").start(reals=reals)
    for k in range(3000):
        state = plant.get(*Q, *QD)
        ctrl.set_real({**{f"q_meas[{i}]": state[i - 1] for i in (1, 2, 3)}, **{f"qd_meas[{i}]": state[i + 2] for i in (1, 2, 3)}})
        ctrl.fmu.doStep(k * T, T)
        tau = ctrl.get(*TAU)
        plant.set_real(dict(zip(TAU, tau)))
        plant.fmu.doStep(k * T, T)
        embedded.fmu.doStep(k * T, T)
        assert tau == embedded.get(*TAU), f"tau at tick {k}"
        assert plant.get(*Q, *QD) == embedded.get(*Q, *QD), f"state at tick {k + 1}"


def test_state_save_restore_and_serialization(plant_slave):
    s = plant_slave("a").start()
    s.set_real({"tau[1]": 0.5, "tau[2]": -0.3, "tau[3]": 0.1})
    for k in range(200):
        s.fmu.doStep(k * T, T)
    state = s.fmu.getFMUstate()
    blob = s.fmu.serializeFMUstate(state)
    for k in range(200, 400):
        s.fmu.doStep(k * T, T)
    first = s.get(*Q, *QD)
    s.fmu.setFMUstate(state)
    s.fmu.freeFMUstate(state)
    for k in range(200, 400):
        s.fmu.doStep(k * T, T)
    assert s.get(*Q, *QD) == first
    fresh = plant_slave("b").instantiate()
    restored = fresh.fmu.deSerializeFMUstate(blob)
    fresh.fmu.setFMUstate(restored)
    fresh.fmu.freeFMUstate(restored)
    assert fresh.get("tau[1]") == [0.5]
    fresh.fmu.doStep(0.2, 0.2)  # one step of 200 periods
    assert fresh.get(*Q, *QD) == first


def test_the_misuse_catalogue(plant_slave):
    s = plant_slave().instantiate()
    fails(s, s.fmu.doStep, 0.0, T, message="fmi2DoStep is not allowed in the Instantiated state")
    s.fmu.reset()
    fails(s, s.set_real, {"tau[1]": float("nan")}, message="`tau[1]` = NaN is not a finite number")
    s.fmu.reset()
    fails(s, s.set_real, {"leg.mass[1]": -1.0}, message="`leg.mass[1]` = -1 is out of range")
    s.fmu.reset()
    fails(s, s.fmu.getReal, [s.vr["q[1]"]], message="fmi2GetReal is not allowed in the Instantiated state")
    s.fmu.reset()
    s.fmu.enterInitializationMode()
    fails(s, s.fmu.getReal, [99999], message="unknown value reference 99999")
    s.fmu.reset()
    s.fmu.enterInitializationMode()
    fails(s, s.fmu.getInteger, [s.vr["q[1]"]], message="a Real variable, not Integer")
    s.fmu.reset()
    fails(s, s.fmu.setupExperiment, float("nan"), 0.0, message="tolerance = NaN")
    s.fmu.reset()
    # An unreachable initial foot position fails initialization and names it.
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.set_real({"deviation[1]": 5.0})
    fails(s, s.fmu.exitInitializationMode, message="the initial foot position")

    s = plant_slave().instantiate()
    s.fmu.setupExperiment(startTime=0.0)  # no stop time: only max_step_ticks bounds a step
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    fails(s, s.fmu.doStep, 0.0, 1e300, message="max_step_ticks")
    s.fmu.reset()
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    fails(s, s.fmu.doStep, 0.0, 1.5e-3, message="not a whole multiple of control_period")
    s.fmu.reset()
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    fails(s, s.set_real, {"q[1]": 1.0}, message="`q[1]` is an output and cannot be set")
    fails(s, s.fmu.deSerializeFMUstate, b"\x07" * 64, message="not one this FMU wrote")
    fails(s, s.fmu.getDirectionalDerivative, [s.vr["q[1]"]], [s.vr["tau[1]"]], [1.0], message="not supported")


def test_mixed_up_and_dead_pointers_are_answered(plant_slave):
    s = plant_slave().start()
    lib = s.fmu.dll
    component = ctypes.c_void_p(s.fmu.component)
    state = s.fmu.getFMUstate()
    # The state passed as the instance, and the instance as the state.
    assert lib.fmi2DoStep(state, ctypes.c_double(0.0), ctypes.c_double(T), 1) == ERROR
    assert lib.fmi2SetFMUstate(component, component) == ERROR
    assert "is an instance, not an FMU state" in s.last_error()
    assert lib.fmi2DoStep(None, ctypes.c_double(0.0), ctypes.c_double(T), 1) == ERROR
    assert lib.fmi2DoStep(ctypes.c_void_p(0xDEAD0), ctypes.c_double(0.0), ctypes.c_double(T), 1) == ERROR
    # The error state is left by restoring a saved state, and the instance steps on.
    s.fmu.setFMUstate(state)
    s.fmu.freeFMUstate(state)
    s.fmu.doStep(0.0, T)
