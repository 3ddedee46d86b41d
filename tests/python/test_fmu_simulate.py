"""fmpy's simulate_fmu runs the paper's closed loop and reproduces the study."""

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import CODES, study_run

OUTPUTS = ["rmse[1]", "rmse[2]", "rmse[3]", "rmse_norm", "energy"]


def close(a, b, rel=1e-9):
    return abs(a - b) <= rel * max(abs(a), abs(b))


@pytest.mark.parametrize("controller", ["SMC", "TJ", "ATJ"])
def test_simulate_fmu_matches_the_study(fmu_path, study, controller):
    ref = study_run(study, controller)
    result = simulate_fmu(fmu_path, stop_time=3, output_interval=0.001, start_values={"controller": CODES[controller]}, output=OUTPUTS)
    assert len(result) == 3001 and result["time"][-1] == pytest.approx(3.0)
    last = result[-1]
    for i in range(3):
        assert close(last[f"rmse[{i + 1}]"], ref["rmse"][i]), (i, last[f"rmse[{i + 1}]"], ref["rmse"][i])
    assert close(last["rmse_norm"], ref["rmse_norm"])
    assert close(last["energy"], ref["energy"])


def test_default_is_atj_and_any_interval_gives_the_same_end(fmu_path, study):
    # No start values, fmpy's own output interval (5 ms for 3 s).
    result = simulate_fmu(fmu_path, stop_time=3, output=OUTPUTS)
    assert len(result) < 3001
    assert close(result[-1]["rmse_norm"], study_run(study, "ATJ")["rmse_norm"])


@pytest.mark.parametrize("controller,mass,deviation", [("SMC", 0.2, [20.0, 4.0, -12.0]), ("TJ", 0.0, [5.0, 1.0, -3.0])])
def test_parameters_reach_the_model(fmu_path, study, controller, mass, deviation):
    ref = study_run(study, controller, deviation, mass)
    start = {"controller": CODES[controller], "mass_uncertainty": mass}
    start.update({f"deviation[{i + 1}]": d * 1e-3 for i, d in enumerate(deviation)})
    result = simulate_fmu(fmu_path, stop_time=3, output_interval=0.001, start_values=start, output=OUTPUTS)
    assert close(result[-1]["rmse_norm"], ref["rmse_norm"])
    assert close(result[-1]["energy"], ref["energy"])


def test_outputs_are_consistent(fmu_path):
    names = [f"{b}[{i}]" for b in ["p", "p_d", "e", "tau", "Kp"] for i in (1, 2, 3)]
    r = simulate_fmu(fmu_path, stop_time=3, output_interval=0.001, output=names)
    for i in (1, 2, 3):
        np.testing.assert_allclose(r[f"e[{i}]"], r[f"p_d[{i}]"] - r[f"p[{i}]"], atol=1e-15)
    # Initial state: p(0) = p_start + Δ4, and no torque yet.
    assert r["p[1]"][0] == pytest.approx(-0.63) and r["p[3]"][0] == pytest.approx(-0.112)
    # ATJ starts its reference model at the foot, so its first torque is zero too.
    assert r["tau[1]"][0] == 0.0 and r["tau[1]"][1] == 0.0 and r["tau[1]"][2] != 0.0
    # ATJ adapts its gains, starting from the TJ gains.
    assert 699.0 < r["Kp[1]"][1] < 701.0
    assert np.ptp(np.asarray(r["Kp[3]"][1:])) > 0.0
