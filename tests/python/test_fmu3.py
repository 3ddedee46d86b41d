"""The FMI 3.0 FMUs from fmpy: valid, the study's numbers bit for bit, vectors as
arrays, misuse answered with errors (never a crash), and FMU states that restore
and serialize a run bit for bit."""

import ctypes
import shutil
from ctypes import byref, c_double, c_size_t, c_void_p

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave, fmi3FMUState, fmi3ValueReference
from fmpy.validation import validate_fmu

from conftest import CODES, ERROR, FMU, PLANT_FMU3, fails, study_run

OUTPUTS = ["rmse", "rmse_norm", "energy"]


@pytest.fixture(scope="session")
def md3(fmu3_path):
    return read_model_description(fmu3_path)


@pytest.fixture(scope="session")
def unzipped3(fmu3_path):
    d = extract(fmu3_path)
    yield d
    shutil.rmtree(d, ignore_errors=True)


class Slave3:
    """An FMU3Slave whose log messages the test can read, and variables by name
    with their element counts."""

    def __init__(self, md, unzipped, name="leg3", token=None):
        self.messages = []

        def log(env, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self._log = log
        self.fmu = FMU3Slave(
            guid=token or md.guid,
            unzipDirectory=unzipped,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.n = {v.name: int(np.prod(v.shape)) if v.shape else 1 for v in md.modelVariables}

    def instantiate(self, logging_on=False):
        self.fmu.instantiate(loggingOn=logging_on, logMessage=self._log)
        return self

    def start(self, stop_time=3.0, **enums):
        self.instantiate()
        for name, code in enums.items():
            self.fmu.setInt64([self.vr[name]], [code])
        self.fmu.enterInitializationMode(startTime=0.0, stopTime=stop_time)
        self.fmu.exitInitializationMode()
        return self

    def get(self, *names):
        n = sum(self.n[name] for name in names)
        return self.fmu.getFloat64([self.vr[name] for name in names], n)

    def run(self, k0, k1, h=1e-3, record=("q", "qd", "tau", "Kp", "rmse_norm", "energy")):
        rows = []
        for k in range(k0, k1):
            self.fmu.doStep(k * h, h)
            rows.append(self.get(*record))
        return rows

    def last_error(self):
        errors = [m for s, _, m in self.messages if s >= ERROR]
        return errors[-1] if errors else ""

    @property
    def c(self):
        return c_void_p(self.fmu.component)

    def close(self):
        # freeInstance would unload the library for every other instance too.
        self.fmu.fmi3FreeInstance(self.fmu.component)
        self.fmu.component = None


@pytest.fixture
def slave3(md3, unzipped3):
    made = []

    def make(name="leg3", token=None):
        s = Slave3(md3, unzipped3, name=name, token=token)
        made.append(s)
        return s

    yield make
    for s in made:
        if getattr(s.fmu, "component", None):
            s.close()


@pytest.mark.parametrize("path", ["controller", "plant"])
def test_fmpy_validate_reports_no_problem(fmu3_path, path):
    fmu = fmu3_path if path == "controller" else str(PLANT_FMU3)
    assert validate_fmu(fmu) == []


def test_vectors_are_arrays_and_value_references_count_from_time(md3):
    assert md3.fmiVersion == "3.0"
    by_name = {v.name: v for v in md3.modelVariables}
    assert by_name["time"].valueReference == 0 and by_name["time"].causality == "independent"
    for name in ["q", "qd", "tau", "p", "p_d", "e", "rmse", "Kp", "Kd", "q_meas", "qd_meas", "deviation", "leg.mass"]:
        assert by_name[name].shape == (3,), name
        assert f"{name}[1]" not in by_name
    assert by_name["rmse_norm"].shape == ()
    assert by_name["deviation"].start == "0.02 0.004 -0.012"
    assert by_name["controller"].type == "Enumeration" and by_name["controller"].declaredType.name == "Controller"
    refs = sorted(v.valueReference for v in md3.modelVariables)
    assert refs == list(range(len(refs))), "dense from 0"
    assert md3.coSimulation.canGetAndSetFMUstate and md3.coSimulation.canSerializeFMUstate


@pytest.mark.parametrize("controller", ["SMC", "TJ", "ATJ"])
def test_simulate_fmu_reproduces_the_study_bit_for_bit(fmu3_path, study, controller):
    ref = study_run(study, controller)
    r = simulate_fmu(fmu3_path, stop_time=3, output_interval=0.001, start_values={"controller": CODES[controller]}, output=OUTPUTS)
    assert len(r) == 3001 and r["time"][-1] == pytest.approx(3.0)
    last = r[-1]
    assert list(last["rmse"]) == ref["rmse"]
    assert last["rmse_norm"] == ref["rmse_norm"]
    assert last["energy"] == ref["energy"]


def test_array_parameters_reach_the_model(fmu3_path, study):
    deviation = [5.0, 1.0, -3.0]
    ref = study_run(study, "TJ", deviation, 0.0)
    start = {"controller": CODES["TJ"], "deviation": [d * 1e-3 for d in deviation]}
    r = simulate_fmu(fmu3_path, stop_time=3, output_interval=0.001, start_values=start, output=OUTPUTS)
    assert r[-1]["rmse_norm"] == ref["rmse_norm"] and r[-1]["energy"] == ref["energy"]


def test_every_output_equals_the_fmi2_fmus_at_every_step(fmu3_path):
    names = ["q", "qd", "p", "p_d", "e", "tau", "Kp", "Kd", "rmse", "rmse_norm", "energy"]
    r3 = simulate_fmu(fmu3_path, stop_time=1, output_interval=0.001, output=names)
    scalars = [f"{n}[{i}]" for n in names if n not in ("rmse_norm", "energy") for i in (1, 2, 3)]
    r2 = simulate_fmu(str(FMU), stop_time=1, output_interval=0.001, output=scalars + ["rmse_norm", "energy"])
    for n in names:
        if n in ("rmse_norm", "energy"):
            np.testing.assert_array_equal(r3[n], r2[n])
        else:
            for i in range(3):
                np.testing.assert_array_equal(r3[n][:, i], r2[f"{n}[{i + 1}]"], err_msg=n)


def test_misuse_is_answered_with_errors(slave3):
    s = slave3(token="{00000000-0000-0000-0000-000000000000}")
    with pytest.raises(Exception, match="Failed to instantiate"):
        s.instantiate()
    assert "instantiationToken {00000000-0000-0000-0000-000000000000} does not match" in s.last_error()

    s = slave3().instantiate()
    fails(s, s.fmu.doStep, 0.0, 1e-3, message="illegal call sequence: fmi3DoStep is not allowed in the Instantiated state")
    s.fmu.reset()
    fails(s, s.fmu.getFloat64, [s.vr["q"]], 1, message="nValues = 1, but the 1 value references hold 3 values")
    s.fmu.reset()
    fails(s, s.fmu.setFloat64, [s.vr["tj.Kp"]], [700.0, float("nan"), 700.0], message="`tj.Kp[2]` = NaN is not a finite number")
    s.fmu.reset()
    fails(s, s.fmu.setFloat64, [s.vr["control_period"]], [0.0], message="`control_period` = 0 is out of range")
    s.fmu.reset()
    fails(s, s.fmu.setInt64, [s.vr["controller"]], [4], message="`controller` = 4 is not an item of Controller: SMC = 1, TJ = 2, ATJ = 3")
    s.fmu.reset()
    fails(s, s.fmu.getInt32, [s.vr["controller"]], message="enumerations are read and written with fmi3GetInt64")
    s.fmu.reset()
    fails(s, s.fmu.getFloat32, [s.vr["q"]], 3, message="a Float64 variable, not Float32")
    s.fmu.reset()
    assert s.fmu.getFloat32([], 0) == []
    fails(s, s.fmu.getFloat64, [99999], message="unknown value reference 99999")
    s.fmu.reset()
    fails(s, s.fmu.setFloat64, [0], [1.0], message="`time`, the independent variable")
    s.fmu.reset()
    s.fmu.enterInitializationMode(startTime=0.0, stopTime=3.0)
    s.fmu.exitInitializationMode()
    fails(s, s.fmu.setFloat64, [s.vr["tj.Kp"]], [1.0] * 3, message="fixed parameter and cannot be set in the StepMode state (only before fmi3ExitInitializationMode)")
    s.fmu.reset()
    fails(s, s.fmu.enterEventMode, message="fmi3EnterEventMode: not supported: hasEventMode is false")
    s.fmu.reset()
    # Functions fmpy has no wrapper for, called as a C host would.
    lib = s.fmu.dll
    n = c_size_t(7)
    assert lib.fmi3GetNumberOfContinuousStates(s.c, byref(n)) == ERROR and n.value == 7
    assert "supports Co-Simulation only" in s.last_error()
    lib.fmi3InstantiateModelExchange.restype = c_void_p
    assert lib.fmi3InstantiateModelExchange(b"me", s.fmu.guid.encode(), None, False, False, None, s.fmu.logMessage) is None
    assert "no <ModelExchange> interface" in s.messages[-1][2]


def test_mixed_up_pointers_are_errors_and_the_instance_lives_on(slave3):
    s = slave3().start()
    lib = s.fmu.dll
    state = s.fmu.getFMUState()
    flag, last = ctypes.c_bool(), c_double()
    args = (c_double(0.0), c_double(1e-3), True, byref(flag), byref(flag), byref(flag), byref(last))
    assert lib.fmi3DoStep(state, *args) == ERROR
    assert "the instance argument is an FMU state" in s.last_error()
    assert lib.fmi3SetFMUState(s.c, s.c) == ERROR
    assert "`FMUState` is an instance, not an FMU state" in s.last_error()
    s.fmu.reset()
    assert lib.fmi3DoStep(None, *args) == ERROR
    lib.fmi3FreeInstance(state)  # ignored: a state is no instance
    s.fmu.setFMUState(state)
    s.fmu.doStep(0.0, 1e-3)
    s.fmu.freeFMUState(state)


def test_fmu_state_restores_a_run_bit_for_bit(slave3):
    s = slave3().start(controller=CODES["ATJ"])
    s.run(0, 1500)
    state = s.fmu.getFMUState()
    first = s.run(1500, 3000)
    s.fmu.setFMUState(state)
    assert s.run(1500, 3000) == first
    s.fmu.freeFMUState(state)


def test_serialized_state_continues_in_a_fresh_instance_bit_for_bit(slave3):
    s = slave3("one").start(controller=CODES["SMC"])
    s.run(0, 1500)
    state = s.fmu.getFMUState()
    data = s.fmu.serializeFMUState(state)
    assert data[:8] == b"FMI3STv1"
    first = s.run(1500, 3000)

    t = slave3("two").instantiate()
    restored = t.fmu.deserializeFMUState(data)
    t.fmu.setFMUState(restored)
    assert t.run(1500, 3000) == first
    # Bytes this FMU did not write are refused.
    with pytest.raises(FMICallException):
        t.fmu.deserializeFMUState(b"FMI2STv1" + data[8:])
    assert "not one this FMU wrote" in t.last_error()


def test_the_plant_fmu3_equals_its_fmi2_twin():
    from conftest import PLANT_FMU

    r3 = simulate_fmu(str(PLANT_FMU3), stop_time=0.2, output_interval=0.001, start_values={"tau": [1.0, -0.5, 0.25]}, output=["q", "qd", "p"])
    start2 = {f"tau[{i + 1}]": x for i, x in enumerate([1.0, -0.5, 0.25])}
    names2 = [f"{n}[{i}]" for n in ["q", "qd", "p"] for i in (1, 2, 3)]
    r2 = simulate_fmu(str(PLANT_FMU), stop_time=0.2, output_interval=0.001, start_values=start2, output=names2)
    for n in ["q", "qd", "p"]:
        for i in range(3):
            np.testing.assert_array_equal(r3[n][:, i], r2[f"{n}[{i + 1}]"], err_msg=n)
