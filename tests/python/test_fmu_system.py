"""QuadLegSystem.ssp: the controller and the plant FMU as one system, in two SSP
masters. Both step Jacobi-style (every FMU from t_k on the inputs of the last
exchange), so the torque computed at t_k acts over [t_k+1, t_k+2]: the study's
loop with io_delay = 1. See docs/fmu.md, "Timing, per master"."""

import zipfile
from pathlib import Path

import fmpy
import pytest
from fmpy.ssp.ssd import Parameter, ParameterSet, find_components, read_ssd
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver

from conftest import CODES, PLANT_MODES, ROOT

MS = 1_000_000  # libcosim counts time in nanoseconds
STEPS = 3000
Q = ["q[1]", "q[2]", "q[3]"]
TAU = ["tau[1]", "tau[2]", "tau[3]"]


def test_the_ssd_is_valid_ssp_1_0_and_its_parameter_sets_are_valid_ssv(ssp_path):
    from lxml import etree

    schema_dir = Path(fmpy.__file__).parent / "ssp" / "schema"
    ssd_schema = etree.XMLSchema(etree.parse(str(schema_dir / "SystemStructureDescription.xsd")))
    ssv_schema = etree.XMLSchema(etree.parse(str(schema_dir / "SystemStructureParameterValues.xsd")))
    ssd = etree.fromstring(zipfile.ZipFile(ssp_path).read("SystemStructure.ssd"))
    assert ssd_schema.validate(ssd), ssd_schema.error_log
    ns = {"ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
    sets = ssd.findall(".//ssv:ParameterSet", ns)
    assert len(sets) == 2
    for s in sets:
        assert ssv_schema.validate(etree.ElementTree(s)), ssv_schema.error_log
    # fmpy's reader (which validates too) sees both components and every wire.
    system = read_ssd(ssp_path).system
    assert sorted(c.name for c in find_components(system)) == ["controller", "plant"]
    assert len(system.connections) == 9


def test_the_ssp_holds_the_packaged_fmus_in_the_integer_dialect(ssp_path, fmu_path, plant_fmu_path):
    """Each copy is the packaged FMU, every platform's binary byte for byte, with
    its description in the integer-enumerations dialect (libcosim drops
    Enumeration variables)."""
    import io

    z = zipfile.ZipFile(ssp_path)
    for shipped, tracked in [(fmu_path, "modelDescription.xml"), (plant_fmu_path, "QuadLegPlant.xml")]:
        copy = zipfile.ZipFile(io.BytesIO(z.read(f"resources/{Path(shipped).name}")))
        ship = zipfile.ZipFile(shipped)
        assert sorted(copy.namelist()) == sorted(ship.namelist())
        for name in ship.namelist():
            if name == "modelDescription.xml":
                dialect = ROOT / "modelDescription/integer-enumerations" / tracked
                assert copy.read(name).decode() == dialect.read_text(), "run `cargo xtask fmu`"
            else:
                assert copy.read(name) == ship.read(name), name


def libcosim_run(ssp_path):
    """3 s of the SSP in libcosim: every step's plant state and controller torque."""
    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_ssp_file(ssp_path)  # the step from the SSD's OSP annotation
    c = ex.slave_index_from_instance_name("controller")
    p = ex.slave_index_from_instance_name("plant")
    cref = {v.name.decode(): v.reference for v in ex.slave_variables(c)}
    pref = {v.name.decode(): v.reference for v in ex.slave_variables(p)}
    series = CosimObserver.create_time_series(buffer_size=STEPS + 10)
    ex.add_observer(series)
    watched = [(p, pref[n]) for n in Q] + [(c, cref[n]) for n in TAU]
    for idx, ref in watched:
        series.start_time_series(idx, value_reference=ref, variable_type=CosimVariableType.REAL)
    last = CosimObserver.create_last_value()
    ex.add_observer(last)
    assert ex.simulate_until(target_time=STEPS * MS)
    plant_mode = last.last_integer_values(c, [cref["plant"]])[0]
    # From step 1: libcosimpy drops the last sample when asked from step 0.
    # Each is (time points, step numbers, values).
    columns = [series.time_series_real_samples(idx, ref, from_step=1, sample_count=STEPS)[2] for idx, ref in watched]
    metrics = dict(zip(["rmse_norm", "energy"], last.last_real_values(c, [cref["rmse_norm"], cref["energy"]])))
    return plant_mode, columns, metrics


def embedded_run(slave, io_delay, steps=STEPS, controller="ATJ"):
    """The controller FMU's embedded loop, step by step: q(t_k+1) and τ_k after step k."""
    s = slave(f"embedded-delay-{io_delay}").start(ints={"controller": CODES[controller], "io_delay": io_delay})
    q, tau = [], []
    for k in range(steps):
        s.fmu.doStep(k * 1e-3, 1e-3)
        q.append(s.get(*Q))
        tau.append(s.get(*TAU))
    return q, tau, dict(zip(["rmse_norm", "energy"], s.get("rmse_norm", "energy")))


def test_libcosim_runs_the_ssp_as_the_embedded_loop_with_one_period_of_delay(ssp_path, slave):
    plant_mode, columns, _ = libcosim_run(ssp_path)
    assert plant_mode == 2, "the SSD's plant = external reached the controller"
    q_cosim = [list(row) for row in zip(*columns[:3])]
    tau_cosim = [list(row) for row in zip(*columns[3:])]
    assert len(q_cosim) == STEPS
    q, tau, _ = embedded_run(slave, io_delay=1)
    # After libcosim's step n the plant is at q(t_n), and the controller shows the
    # torque it computed at t_(n-1): the same instants as the embedded run's step n-1.
    for n in range(STEPS):
        assert q_cosim[n] == q[n], f"q after step {n + 1}"
        assert tau_cosim[n] == tau[n], f"tau after step {n + 1}"
    # And it is not the undelayed loop: the delay is real, and this test can tell.
    q0, _, _ = embedded_run(slave, io_delay=0)
    assert q_cosim[-1] != q0[-1]


def parameter_set_from_ssd(ssp_path):
    """fmpy's simulate_ssp reads the SSD's parameter bindings but never applies
    them; pass them explicitly. It cannot set Strings, and would turn the text
    "false" into True, so Booleans are passed as numbers."""
    ps = ParameterSet(name="ssd")
    for comp in find_components(read_ssd(ssp_path).system):
        for binding in comp.parameterBindings:
            for values in binding.parameterValues:
                for p in values.parameters:
                    value = p.value
                    if p.type == "String":
                        continue  # `leg`: its start value is the bound value
                    if p.type == "Boolean":
                        value = 1.0 if value in ("true", "1") else 0.0
                    ps.parameters.append(Parameter(name=f"{comp.name}.{p.name}", type=p.type, value=value))
    return ps


def fmpy_ssp(ssp_path, steps, controller="ATJ"):
    from fmpy.ssp.simulation import simulate_ssp

    ps = parameter_set_from_ssd(ssp_path)
    for p in ps.parameters:
        if p.name == "controller.controller":
            p.value = str(CODES[controller])
    h = 1e-3
    # fmpy accumulates time += h, so stopping at N h would take N + 1 steps.
    return simulate_ssp(ssp_path, stop_time=(steps - 0.5) * h, step_size=h, parameter_set=ps)


def test_fmpy_ssp_measures_q_equal_zero_first(ssp_path, slave):
    """fmpy's master starts every connection at 0.0 and exchanges nothing during
    initialization: the controller's first measurement is q = 0, not q(0).
    (TJ: ATJ's first torque is zero whatever it measures, its gains starting at 0.)"""
    result = fmpy_ssp(ssp_path, steps=1, controller="TJ")
    first = [result[f"controller.tau[{i}]"][0] for i in (1, 2, 3)]
    probe = slave("probe").start(ints={"controller": CODES["TJ"], "plant": PLANT_MODES["external"]})
    probe.fmu.doStep(0.0, 1e-3)  # q_meas, qd_meas at their start value 0
    assert first == probe.get(*TAU)
    _, tau, _ = embedded_run(slave, io_delay=1, steps=1, controller="TJ")
    assert first != tau[0], "the delayed loop's first torque answers q(0)"


def test_fmpy_ssp_cannot_run_the_nominal_system(ssp_path):
    """What that start does, measured: ATJ's gains answer a foot 0.7 m off the
    path with torques of 1e5 N.m, and the plant diverges in the third step. The
    FMUs are not bent to this master: documented in docs/fmu.md."""
    from fmpy.fmi1 import FMICallException

    with pytest.raises(FMICallException):
        fmpy_ssp(ssp_path, steps=STEPS)
    result = fmpy_ssp(ssp_path, steps=2)
    assert max(abs(result[f"controller.tau[{i}]"][-1]) for i in (1, 2, 3)) > 1e4
