"""A second, independent FMI master: libcosimpy (libcosim on FMI Library)."""

from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

import pytest

from conftest import CODES, study_run

MS = 1_000_000  # libcosim counts time in nanoseconds


def run(fmu_path, reals=None, ints=None):
    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_step_size(step_size=MS)
    idx = ex.add_local_slave(local_slave=CosimLocalSlave(fmu_path=fmu_path, instance_name="leg"))
    assert idx >= 0
    refs = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}
    for name, value in (reals or {}).items():
        assert ex.real_initial_value(slave_index=idx, variable_reference=refs[name], value=value)
    for name, value in (ints or {}).items():
        assert ex.integer_initial_value(slave_index=idx, variable_reference=refs[name], value=value)
    obs = CosimObserver.create_last_value()
    ex.add_observer(observer=obs)
    assert ex.simulate_until(target_time=3000 * MS)
    names = ["rmse_norm", "energy", "rmse[1]"]
    return dict(zip(names, obs.last_real_values(slave_index=idx, variable_references=[refs[n] for n in names])))


def test_libcosim_instantiates_and_runs_the_fmu(fmu_path, study):
    values = run(fmu_path)
    ref = study_run(study, "ATJ")
    assert values["rmse_norm"] == ref["rmse_norm"]
    assert values["energy"] == ref["energy"]


def test_libcosim_does_not_see_the_shipped_fmus_enumerations(fmu_path):
    """libcosim drops FMI 2.0 Enumeration variables (its issue #246), and the
    shipped FMU has its Enumerations: that is why the SSP carries the other
    dialect."""
    ex = CosimExecution.from_step_size(step_size=MS)
    idx = ex.add_local_slave(local_slave=CosimLocalSlave(fmu_path=fmu_path, instance_name="leg"))
    names = {v.name.decode() for v in ex.slave_variables(idx)}
    assert "rmse_norm" in names and "controller" not in names and "plant" not in names


@pytest.mark.parametrize("controller", ["SMC", "TJ"])
def test_libcosim_sets_the_controller_of_the_ssps_copy(ssp_controller_fmu, study, controller):
    """The SSP's copy writes enumerations as Integers, so libcosim can choose the
    controller."""
    values = run(ssp_controller_fmu, ints={"controller": CODES[controller]})
    assert values["rmse_norm"] == study_run(study, controller)["rmse_norm"]


def test_libcosim_sets_parameters(fmu_path, study):
    values = run(fmu_path, {"mass_uncertainty": 0.25})
    assert values["rmse_norm"] == study_run(study, "ATJ", mass=0.25)["rmse_norm"]
