"""plant = external: the FMU as a pure controller inside someone else's loop."""

import numpy as np
import pytest

import leg
from conftest import CODES, PLANT_MODES

T = 1e-3
JOINTS = ["q[1]", "q[2]", "q[3]", "qd[1]", "qd[2]", "qd[3]"]
TAU = ["tau[1]", "tau[2]", "tau[3]"]


def meas(q, qd):
    return {**{f"q_meas[{i + 1}]": q[i] for i in range(3)}, **{f"qd_meas[{i + 1}]": qd[i] for i in range(3)}}


@pytest.mark.parametrize("controller", ["SMC", "TJ", "ATJ"])
def test_external_mode_reproduces_the_embedded_torques_exactly(slave, controller):
    """Fed the embedded plant's state, the external controller computes the same τ_k."""
    code = CODES[controller]
    embedded = slave("embedded").start(ints={"controller": code})
    external = slave("external").start(ints={"controller": code, "plant": PLANT_MODES["external"]})
    state = embedded.get(*JOINTS)
    for k in range(1000):
        external.set_real(meas(state[:3], state[3:]))
        external.fmu.doStep(k * T, T)
        embedded.fmu.doStep(k * T, T)
        assert external.get(*TAU) == embedded.get(*TAU), f"tick {k}"
        state = embedded.get(*JOINTS)


def test_closed_loop_around_a_plant_the_test_integrates(slave):
    """TJ closed around the numpy leg: the run tracks the embedded one."""
    embedded = slave("embedded").start(ints={"controller": CODES["TJ"]}, stop_time=0.5)
    external = slave("external").start(ints={"controller": CODES["TJ"], "plant": PLANT_MODES["external"]}, stop_time=0.5)
    q = np.array(embedded.get("q[1]", "q[2]", "q[3]"))
    qd = np.zeros(3)
    worst = 0.0
    for k in range(500):
        external.set_real(meas(q, qd))
        external.fmu.doStep(k * T, T)
        tau = np.array(external.get(*TAU))
        q, qd = leg.rk4(q, qd, tau, T)
        embedded.fmu.doStep(k * T, T)
        worst = max(worst, np.abs(q - np.array(embedded.get("q[1]", "q[2]", "q[3]"))).max())
    # Finite-difference dynamics differ from the closed form at about 1e-9.
    assert worst < 1e-6, worst
    e = np.array(external.get("e[1]", "e[2]", "e[3]"))
    assert np.linalg.norm(e) < 0.01


def test_external_outputs_describe_the_measurement(slave):
    s = slave().start(ints={"plant": PLANT_MODES["external"]})
    q = [0.0, -3.4, 0.84]
    s.set_real(meas(q, [0.1, 0.2, 0.3]))
    s.fmu.doStep(0.0, T)
    assert s.get("q[1]", "q[2]", "q[3]") == q
    assert s.get("qd[3]") == [0.3]
    p = np.array(s.get("p[1]", "p[2]", "p[3]"))
    p_d = np.array(s.get("p_d[1]", "p_d[2]", "p_d[3]"))
    np.testing.assert_allclose(p_d, [-0.65, 0.12, -0.10], atol=1e-15)
    np.testing.assert_allclose(np.array(s.get("e[1]", "e[2]", "e[3]")), p_d - p, atol=1e-15)
