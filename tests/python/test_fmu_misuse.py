"""The misuse catalogue: every bad call gets its status and a clear message, and the
host process survives."""

import ctypes
import math

import pytest
from fmpy.fmi2 import fmi2CallbackFunctions

from conftest import ERROR, PLANT_MODES, fails



def test_wrong_guid_and_empty_name_are_refused(slave):
    s = slave(guid="{00000000-0000-0000-0000-000000000000}")
    with pytest.raises(Exception, match="Failed to instantiate"):
        s.instantiate()
    assert "does not match this FMU" in s.last_error()
    s = slave(name="")
    with pytest.raises(Exception, match="Failed to instantiate"):
        s.instantiate()
    assert "`instanceName` is empty" in s.last_error()


def test_null_logger_and_null_callbacks_are_refused(slave):
    s = slave()
    lib = s.fmu.dll
    lib.fmi2Instantiate.restype = ctypes.c_void_p
    cb = fmi2CallbackFunctions()  # every pointer NULL
    guid = s.fmu.guid.encode()
    assert lib.fmi2Instantiate(b"x", 1, guid, None, ctypes.byref(cb), 0, 0) is None
    assert lib.fmi2Instantiate(b"x", 1, guid, None, None, 0, 0) is None


def test_null_pointers_are_errors(slave):
    s = slave().start()
    lib = s.fmu.dll
    assert lib.fmi2DoStep(None, ctypes.c_double(0.0), ctypes.c_double(1e-3), 1) == ERROR
    assert lib.fmi2GetReal(ctypes.c_void_p(s.fmu.component), None, ctypes.c_size_t(1), None) == ERROR
    assert "`vr` is NULL" in s.last_error()
    assert lib.fmi2Reset(ctypes.c_void_p(s.fmu.component)) == 0


def test_unknown_value_references(slave):
    s = slave().start()
    fails(s, s.fmu.getReal, [99999], message="unknown value reference 99999")
    s.fmu.reset()
    s.fmu.enterInitializationMode()
    fails(s, s.fmu.getInteger, [s.vr["tau[1]"]], message="a Real variable, not Integer")


@pytest.mark.parametrize("name,value,message", [
    ("tj.Kp[1]", math.nan, "`tj.Kp[1]` = NaN is not a finite number"),
    ("atj.omega_n", math.inf, "is not a finite number"),
    ("tj.Kd[2]", -7.0, "`tj.Kd[2]` = -7 is out of range: it must lie in [0, ∞)"),
    ("control_period", 0.0, "`control_period` = 0 is out of range: it must lie in [1e-5, 1]"),
    ("control_period", -1e-3, "it must lie in [1e-5, 1]"),
    ("control_period", 1e-300, "it must lie in [1e-5, 1]"),
    ("path.duration", 1e15, "`path.duration` = 1e15 is out of range: it must lie in (0, 3600]"),
    ("smc.Phi", 0.0, "`smc.Phi` = 0 is out of range: it must lie in (0, ∞)"),
    ("mass_uncertainty", -1.0, "`mass_uncertainty` = -1 is out of range: it must lie in (-1, ∞)"),
    ("shm_timeout", 1e9, "`shm_timeout` = 1e9 is out of range: it must lie in (0, 60]"),
    ("deviation[1]", math.nan, "not a finite number"),
])
def test_bad_parameter_values(slave, name, value, message):
    s = slave().instantiate()
    fails(s, s.set_real, {name: value}, message=message)
    # The instance is unusable until reset, then fine again.
    fails(s, s.fmu.enterInitializationMode, message="illegal call sequence")
    s.fmu.reset()
    s.fmu.setupExperiment(startTime=0.0, stopTime=3.0)
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    s.fmu.doStep(0.0, 1e-3)


def test_bad_enumeration_and_integer_values(slave):
    s = slave().instantiate()
    fails(s, s.fmu.setInteger, [s.vr["controller"]], [4], message="`controller` = 4 is not an item of Controller: SMC = 1, TJ = 2, ATJ = 3")
    s.fmu.reset()
    fails(s, s.fmu.setInteger, [s.vr["plant"]], [4], message="`plant` = 4 is not an item of PlantMode: embedded = 1, external = 2, shm = 3")
    s.fmu.reset()
    fails(s, s.fmu.setInteger, [s.vr["plant_substeps"]], [0], message="`plant_substeps` = 0 is out of range: it must lie in [1, 100]")
    s.fmu.reset()
    fails(s, s.fmu.setInteger, [s.vr["plant_substeps"]], [2**31 - 1], message="it must lie in [1, 100]")
    s.fmu.reset()
    fails(s, s.fmu.setInteger, [s.vr["max_step_ticks"]], [0], message="`max_step_ticks` = 0 is out of range")


@pytest.mark.parametrize("tolerance", [math.nan, -1e-6, math.inf])
def test_a_defined_tolerance_must_be_a_usable_number(slave, tolerance):
    s = slave().instantiate()
    fails(s, s.fmu.setupExperiment, tolerance, 0.0, None, message="must be a finite number not below zero")


@pytest.mark.parametrize("h", [1e300, 1.7976931348623157e308, 1e6])
def test_a_step_beyond_max_step_ticks_fails_at_once_and_names_the_limit(slave, h):
    s = slave().start(stop_time=None)
    fails(s, s.fmu.doStep, 0.0, h, message="one step may take at most max_step_ticks = 100000 control periods")


def test_a_step_past_the_stop_time_is_refused_first(slave):
    s = slave().start(stop_time=3.0)
    fails(s, s.fmu.doStep, 0.0, 1e300, message="a step to t = 1e300 s would pass the stop time 3 s")


def test_nan_inputs_in_external_mode(slave):
    s = slave().start(ints={"plant": PLANT_MODES["external"]})
    fails(s, s.set_real, {"q_meas[2]": math.nan}, message="`q_meas[2]` = NaN is not a finite number")
    s.fmu.reset()
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    fails(s, s.set_real, {"qd_meas[1]": -math.inf}, message="`qd_meas[1]` = -inf is not a finite number")


def test_unreachable_path_fails_initialization(slave):
    s = slave().instantiate()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.set_real({"path.step_length": 2.5})
    fails(s, s.fmu.exitInitializationMode, message="out of the leg's reach")


def test_duration_not_a_multiple_of_the_period(slave):
    s = slave().instantiate()
    s.fmu.enterInitializationMode()
    s.set_real({"path.duration": 3.0005})
    fails(s, s.fmu.exitInitializationMode, message="not a whole number of control periods")


def test_illegal_call_sequences(slave):
    s = slave().instantiate()
    fails(s, s.fmu.doStep, 0.0, 1e-3, message="illegal call sequence: fmi2DoStep is not allowed in the Instantiated state")
    s.fmu.reset()
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    fails(s, s.set_real, {"tj.Kp[1]": 1.0}, message="fixed parameter and cannot be set in the StepComplete state")
    s.fmu.reset()
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    fails(s, s.set_real, {"tau[1]": 1.0}, message="`tau[1]` is an output and cannot be set")
    s.fmu.reset()
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    s.fmu.terminate()
    fails(s, s.fmu.doStep, 0.0, 1e-3, message="not allowed in the Terminated state")


def test_bad_steps(slave):
    cases = [
        (0.0, 0.0, "communicationStepSize = 0 must be greater than zero"),
        (0.0, -1e-3, "must be greater than zero"),
        (0.5, 1e-3, "currentCommunicationPoint = 0.5 does not continue from the last communication point 0"),
        (0.0, 1.5e-3, "is not a whole multiple of control_period"),
        (0.0, 3.5, "would pass the stop time 3 s"),
    ]
    for point, h, message in cases:
        s = slave().start()
        fails(s, s.fmu.doStep, point, h, message=message)
        # After the error nothing steps until a reset or a restored state.
        fails(s, s.fmu.doStep, 0.0, 1e-3, message="illegal call sequence")
        s.close()


def test_set_state_recovers_from_an_error(slave):
    s = slave().start()
    s.fmu.doStep(0.0, 1e-3)
    state = s.fmu.getFMUstate()
    fails(s, s.fmu.doStep, 0.0, 1e-3, message="does not continue")
    s.fmu.setFMUstate(state)
    s.fmu.doStep(1e-3, 1e-3)
    s.fmu.freeFMUstate(state)


def test_garbage_serialized_state(slave):
    s = slave().instantiate()
    fails(s, s.fmu.deSerializeFMUstate, b"\x07" * 64, message="not one this FMU wrote")


def test_unsupported_functions_say_why(slave):
    s = slave().start()
    fails(s, s.fmu.getDirectionalDerivative, [s.vr["tau[1]"]], [s.vr["q_meas[1]"]], [1.0], message="not supported: providesDirectionalDerivative is false")
    s.fmu.reset()
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    fails(s, s.fmu.cancelStep, message="fmi2CancelStep")


def test_log_messages_survive_printf(slave):
    # Category names are echoed in the warning; fmpy's proxy passes the message to
    # vsnprintf, which would read garbage for %s and write for %n if not escaped.
    s = slave().instantiate()
    s.fmu.setDebugLogging(True, ["%s%n%x", "logCalls"])
    warnings = [m for st, c, m in s.messages if st == 1]
    assert warnings and '["%s%n%x"]' in warnings[-1], warnings
    s.fmu.setupExperiment(startTime=0.0)
    assert any(m == "fmi2SetupExperiment" for st, c, m in s.messages if c == "logCalls")
