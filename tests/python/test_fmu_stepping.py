"""Driving the FMU by hand with FMU2Slave: stepping, FMU states, several instances."""

import pytest

from conftest import CODES, study_run

T = 1e-3
WATCH = ["q[1]", "q[2]", "q[3]", "tau[1]", "tau[2]", "tau[3]", "rmse_norm", "energy", "Kp[1]"]


def run(s, t0, t1, h=T):
    """Steps from t0 to t1 and returns the watched outputs after each step."""
    rows = []
    n = round((t1 - t0) / h)
    for k in range(n):
        s.fmu.doStep(t0 + k * h, h)
        rows.append(s.get(*WATCH))
    return rows


def test_stepping_by_hand_matches_the_study(slave, study):
    s = slave().start(ints={"controller": CODES["TJ"]})
    rows = run(s, 0.0, 3.0)
    assert rows[-1][6] == study_run(study, "TJ")["rmse_norm"]
    assert rows[-1][7] == study_run(study, "TJ")["energy"]
    s.fmu.terminate()


def test_variable_step_sizes_give_the_same_run(slave):
    a = slave("uniform").start()
    b = slave("varied").start()
    run(a, 0.0, 1.0)
    t = 0.0
    for h in [T, 5 * T, 2 * T, 10 * T, 7 * T, 75 * T] * 5:
        if t + h > 1.0 + 1e-12:
            break
        b.fmu.doStep(t, h)
        t += h
    run(b, t, 1.0)
    assert a.get(*WATCH) == b.get(*WATCH)


def test_state_restore_continues_bit_for_bit(slave):
    s = slave().start(ints={"controller": CODES["ATJ"]})
    run(s, 0.0, 1.5)
    state = s.fmu.getFMUstate()
    first = run(s, 1.5, 3.0)
    s.fmu.setFMUstate(state)
    assert s.fmu.getRealStatus(2) == pytest.approx(1.5)  # fmi2LastSuccessfulTime
    again = run(s, 1.5, 3.0)
    assert again == first
    s.fmu.freeFMUstate(state)


def test_serialized_state_continues_in_a_fresh_instance(slave):
    s = slave("original").start(ints={"controller": CODES["SMC"]}, reals={"mass_uncertainty": 0.1})
    run(s, 0.0, 0.8)
    state = s.fmu.getFMUstate()
    blob = s.fmu.serializeFMUstate(state)
    s.fmu.freeFMUstate(state)
    first = run(s, 0.8, 2.0)

    fresh = slave("fresh").instantiate()
    restored = fresh.fmu.deSerializeFMUstate(blob)
    fresh.fmu.setFMUstate(restored)
    fresh.fmu.freeFMUstate(restored)
    assert fresh.fmu.getInteger([fresh.vr["controller"]]) == [CODES["SMC"]]
    assert fresh.get("mass_uncertainty") == [0.1]
    assert run(fresh, 0.8, 2.0) == first


def test_four_legs_in_one_process(slave, study):
    legs = [slave(f"leg{i}").start(ints={"controller": c}) for i, c in enumerate([1, 2, 3, 2])]
    for k in range(3000):
        for leg in legs:  # interleaved, as a master stepping four legs would
            leg.fmu.doStep(k * T, T)
    for leg, name in zip(legs, ["SMC", "TJ", "ATJ", "TJ"]):
        assert leg.get("rmse_norm") == [study_run(study, name)["rmse_norm"]]
