"""plant = shm: the FMU in lock-step with a quadleg-plant process over iceoryx2."""

import signal
import threading
import time

import pytest

from conftest import CODES, unique_leg

T = 1e-3
SHM = 3
OUT = ["rmse_norm", "energy", "q[1]", "q[2]", "q[3]", "tau[1]", "tau[2]", "tau[3]"]


def start(slave, name, controller, plant_mode, leg, timeout=1.0, **reals):
    s = slave(name).instantiate()
    s.fmu.setupExperiment(startTime=0.0, stopTime=3.0)
    s.fmu.enterInitializationMode()
    s.fmu.setInteger([s.vr["controller"], s.vr["plant"]], [controller, plant_mode])
    s.fmu.setString([s.vr["leg"]], [leg])
    s.set_real({"shm_timeout": timeout, **reals})
    try:
        s.fmu.exitInitializationMode()
    except Exception as e:
        raise AssertionError(s.last_error()) from e
    return s


def trajectory(s, t0, t1):
    rows = []
    for k in range(round((t1 - t0) / T)):
        s.fmu.doStep(t0 + k * T, T)
        rows.append(s.get(*OUT))
    return rows


@pytest.mark.parametrize("controller", ["SMC", "TJ", "ATJ"])
def test_shm_equals_embedded_bit_for_bit(slave, plant, controller):
    leg = unique_leg()
    plant(leg)
    shm = start(slave, "shm", CODES[controller], SHM, leg)
    emb = start(slave, "embedded", CODES[controller], 1, leg)
    assert trajectory(shm, 0.0, 3.0) == trajectory(emb, 0.0, 3.0)


def test_four_legs_against_one_plant_process(slave, plant, study):
    legs = [unique_leg("four") for _ in range(4)]
    plant(*legs)
    codes = [1, 2, 3, 2]
    fmus = [start(slave, leg, c, SHM, leg, mass_uncertainty=0.05 * i) for i, (leg, c) in enumerate(zip(legs, codes))]
    for k in range(3000):
        for f in fmus:
            f.fmu.doStep(k * T, T)
    for i, (f, c) in enumerate(zip(fmus, codes)):
        alone = start(slave, f"alone{i}", c, 1, legs[i], mass_uncertainty=0.05 * i)
        trajectory(alone, 0.0, 3.0)
        assert f.get("rmse_norm", "energy") == alone.get("rmse_norm", "energy")


def test_no_plant_fails_initialization_quickly_and_says_what_to_do(slave):
    leg = unique_leg("absent")
    s = slave().instantiate()
    s.fmu.enterInitializationMode()
    s.fmu.setInteger([s.vr["plant"]], [SHM])
    s.fmu.setString([s.vr["leg"]], [leg])
    started = time.monotonic()
    with pytest.raises(Exception):
        s.fmu.exitInitializationMode()
    assert time.monotonic() - started < 1.0
    message = s.last_error()
    assert f"no plant serves leg `{leg}`" in message and f"quadleg/{leg}/plant/request" in message, message
    assert f"quadleg-plant --leg {leg}" in message


def test_plant_killed_mid_run_gives_a_clean_error_within_the_timeout(slave, plant):
    leg = unique_leg("killed")
    p = plant(leg)
    s = start(slave, "victim", CODES["TJ"], SHM, leg, timeout=0.3)
    trajectory(s, 0.0, 1.0)
    assert p.kill(signal.SIGKILL) == -signal.SIGKILL
    started = time.monotonic()
    with pytest.raises(Exception):
        s.fmu.doStep(1.0, T)
    elapsed = time.monotonic() - started
    assert 0.29 < elapsed < 1.0, elapsed
    assert "no response from the plant" in s.last_error() and leg in s.last_error()
    # The host lives on, and the instance can still be reset.
    s.fmu.reset()


def test_a_restarted_plant_after_sigkill_serves_a_new_run(slave, plant):
    leg = unique_leg("stale")
    first = plant(leg)
    s = start(slave, "before", CODES["ATJ"], SHM, leg)
    trajectory(s, 0.0, 0.2)
    first.kill(signal.SIGKILL)  # leaves its shared memory behind
    s.close()
    plant(leg)  # no manual cleanup
    shm = start(slave, "after", CODES["ATJ"], SHM, leg)
    emb = start(slave, "reference", CODES["ATJ"], 1, leg)
    assert trajectory(shm, 0.0, 0.5) == trajectory(emb, 0.0, 0.5)


def test_a_second_plant_for_the_same_leg_is_refused(plant):
    leg = unique_leg("twice")
    plant(leg)
    from conftest import PLANT
    import subprocess

    r = subprocess.run([str(PLANT), "--leg", leg], capture_output=True, text=True, timeout=10)
    assert r.returncode == 1
    assert f"leg `{leg}` is already served by another plant process" in r.stderr


def test_bad_leg_names_are_refused(slave):
    s = slave().instantiate()
    with pytest.raises(Exception):
        s.fmu.setString([s.vr["leg"]], ["bad leg/name"])
    assert "invalid leg name `bad leg/name`" in s.last_error()


def test_state_restore_resyncs_the_remote_plant(slave, plant):
    leg = unique_leg("restore")
    plant(leg)
    s = start(slave, "shm", CODES["SMC"], SHM, leg)
    trajectory(s, 0.0, 0.5)
    state = s.fmu.getFMUstate()
    first = trajectory(s, 0.5, 1.0)
    s.fmu.setFMUstate(state)
    assert trajectory(s, 0.5, 1.0) == first
    s.fmu.freeFMUstate(state)


def test_parallel_runs_do_not_collide(slave, plant):
    """Two plant processes and two FMUs running at once, on their own services."""
    legs = [unique_leg("par"), unique_leg("par")]
    for leg in legs:
        plant(leg)
    fmus = [start(slave, f"p{i}", CODES["TJ"], SHM, leg) for i, leg in enumerate(legs)]
    results = {}

    def run(i):
        results[i] = trajectory(fmus[i], 0.0, 1.0)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results[0] == results[1]
