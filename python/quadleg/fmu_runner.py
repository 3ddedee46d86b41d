"""Runs grid points through the FMU with fmpy, one after another in this process:
each run is one instance, set up, initialized and stepped once over the path."""

import atexit
import hashlib
import math
import shutil
import tempfile
import threading
from ctypes import byref, c_void_p
from pathlib import Path

from fmpy import calloc, extract, free
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

from . import table
from .model import Model

ERROR = 3  # fmi2Error; fmi2Fatal is 4
NAN = (math.nan,) * len(table.METRICS)

# The FMU logs with no variadic arguments and every '%' doubled (quadleg_fmi's
# printf_safe), so a plain ctypes callback reads its text exactly. fmpy's logging
# proxy is not used: it forwards to one global Python logger per process, which
# would take over the logger of any other fmpy host in the process (the tests').
_logs = {}
_log_lock = threading.Lock()
_keys = iter(range(1, 2**62))


def _record(env, _instance, status, _category, message):
    log = _logs.get(env)
    if log is not None:
        log.append((status, message.decode(errors="replace").replace("%%", "%")))


_LOGGER = fmi2CallbackLoggerTYPE(_record)

# One unpacked copy of each FMU per process, by the SHA-256 of its bytes.
_unpacked = {}
_unpack_lock = threading.Lock()


def unpacked(sha, fmu):
    """(unzip directory, Model) of the FMU whose bytes hash to `sha`; `fmu` is its
    path, or its bytes, which are written to a temporary file first."""
    with _unpack_lock:
        if sha not in _unpacked:
            tmp = Path(tempfile.mkdtemp(prefix="quadleg-map-"))
            atexit.register(shutil.rmtree, tmp, ignore_errors=True)
            if isinstance(fmu, bytes):
                path = tmp / "QuadLegController.fmu"
                path.write_bytes(fmu)
                fmu = path
            _unpacked[sha] = (extract(str(fmu), unzipdir=str(tmp / "unzipped")), Model.read(fmu))
        return _unpacked[sha]


def sha256(data):
    return hashlib.sha256(data).hexdigest()


def error_message(log, exc):
    """What a failed run's row says: the FMU's last logged error, else the exception."""
    errors = [m for status, m in log if status >= ERROR]
    return errors[-1] if errors else str(exc)


def _round(x):
    """Rust's f64::round: halves away from zero."""
    t = math.trunc(x)
    return int(t + math.copysign(1.0, x)) if abs(x - t) >= 0.5 else int(t)


def settings(model, scenario, point):
    """{FMU parameter: value} for `point`, everything the run sets."""
    values = dict(scenario.fixed)
    for param, (_, x) in zip(scenario.params, point.params):
        values.update((e, int(x) if model.parameters[e].integer else x) for e in param.elements)
    values["controller"] = model.controllers[point.controller]
    values["mass_uncertainty"] = point.mass_uncertainty
    values.update((f"deviation[{i}]", x) for i, x in enumerate(point.deviation_m, 1))
    duration, period = (values.get(n, model.parameters[n].start) for n in ("path.duration", "control_period"))
    # One doStep covers the whole path, so it may take all of the run's ticks.
    values["max_step_ticks"] = max(model.parameters["max_step_ticks"].start, _round(duration / period))
    return values, duration


class Runner:
    """Runs points in one loaded copy of the FMU's binary."""

    def __init__(self, unzipdir, model):
        self.model = model
        self.outputs = [model.outputs[o] for _, o in table.METRICS]
        self.log = []
        self.key = next(_keys)
        with _log_lock:
            _logs[self.key] = self.log
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = _LOGGER
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self.callbacks.componentEnvironment = c_void_p(self.key)
        self.fmu = FMU2Slave(guid=model.guid, unzipDirectory=unzipdir, modelIdentifier=model.identifier, instanceName="quadleg-map")

    def run(self, scenario, point):
        """(status, metrics, message) of one point. An instance costs microseconds
        against a run's milliseconds, so every run gets a fresh one: a failed run
        leaves nothing behind for the next."""
        self.log.clear()
        status = "failed"
        try:
            values, duration = settings(self.model, scenario, point)
            p = self.model.parameters
            ints = {p[n].vr: v for n, v in values.items() if p[n].integer}
            reals = {p[n].vr: v for n, v in values.items() if not p[n].integer}
            self.fmu.instantiate(callbacks=self.callbacks)
            self.fmu.setInteger(list(ints), list(ints.values()))
            self.fmu.setReal(list(reals), list(reals.values()))
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
            self.fmu.exitInitializationMode()
            status = "diverged"
            self.fmu.doStep(0.0, duration)
            return "ok", tuple(self.fmu.getReal(self.outputs)), ""
        except Exception as e:  # a run never takes the map down with it
            return status, NAN, error_message(self.log, e)
        finally:
            if getattr(self.fmu, "component", None):
                self.fmu.fmi2FreeInstance(self.fmu.component)
                self.fmu.component = None

    def close(self):
        self.fmu.freeLibrary()
        with _log_lock:
            del _logs[self.key]


def run_chunk(sha, fmu, scenario, start, stop):
    """The table rows of the points `start..stop`, as a DataFrame."""
    runner = Runner(*unpacked(sha, fmu))
    try:
        rows = [table.row(p, *runner.run(scenario, p)) for p in scenario.points(start, stop)]
    finally:
        runner.close()
    return table.frame(table.columns(scenario), rows)
