"""Runs grid points through the FMU with fmpy, one after another in this process:
each run is one instance, set up, initialized and stepped once over the path."""

import atexit
import hashlib
import itertools
import math
import os
import platform
import re
import shutil
import tempfile
import threading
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
_logs = {}  # componentEnvironment -> that runner's log
_keys = itertools.count(1)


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
            # Named by the process, so whoever kills it can find what it left.
            tmp = Path(tempfile.mkdtemp(prefix=f"quadleg-map-{os.getpid()}-"))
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
    """What a failed run's row says: the FMU's last logged error without the FMI
    call's name in front ("fmi2DoStep: "), which is the model's own message, as
    `quadleg map` writes it; else the exception."""
    errors = [m for status, m in log if status >= ERROR]
    return re.sub(r"^fmi[23]\w+: ", "", errors[-1]) if errors else str(exc)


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
    # One doStep covers the whole path when the FMU allows that many ticks in a
    # step; a longer run takes several steps of whole periods, the same ticks.
    ticks = _round(duration / period)
    limit = model.parameters["max_step_ticks"]
    per_step = min(max(limit.start, ticks), int(limit.max))
    values["max_step_ticks"] = per_step
    steps = [per_step * period] * (ticks // per_step)
    if ticks % per_step:
        steps.append((ticks % per_step) * period)
    return values, steps


# FMI 2.0's binaries folder for this machine, by (system, machine). fmpy 0.3.32
# names aarch64 Linux `linux64` (FMPy issue #395) and would load the x86-64
# library; the FMU keeps aarch64's in `aarch64-linux`, FMI 3.0's name for it.
_FMI2_FOLDERS = {
    ("Linux", "x86_64"): ("linux64", ".so"),
    ("Linux", "aarch64"): ("aarch64-linux", ".so"),
    ("Windows", "AMD64"): ("win64", ".dll"),
}


def library_path(unzipdir, identifier):
    """The FMU's shared library for this machine, named to fmpy so that its own
    folder rule is never used."""
    key = (platform.system(), platform.machine())
    if key not in _FMI2_FOLDERS:
        raise RuntimeError(f"the FMU has no binary for {key[0]} on {key[1]}: it carries x86_64-linux, aarch64-linux and x86_64-windows")
    folder, suffix = _FMI2_FOLDERS[key]
    return str(Path(unzipdir, "binaries", folder, identifier + suffix))


class Runner:
    """Runs points in one loaded copy of the FMU's binary."""

    def __init__(self, unzipdir, model):
        self.model = model
        self.outputs = [model.outputs[o] for _, o in table.METRICS]
        self.log = []
        self.key = next(_keys)
        _logs[self.key] = self.log
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = _LOGGER
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self.callbacks.componentEnvironment = self.key
        self.fmu = FMU2Slave(
            guid=model.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=model.identifier,
            instanceName="quadleg-map",
            libraryPath=library_path(unzipdir, model.identifier),
        )

    def run(self, scenario, point):
        """(status, metrics, message) of one point. An instance costs microseconds
        against a run's milliseconds, so every run gets a fresh one: a failed run
        leaves nothing behind for the next."""
        self.log.clear()
        status = "failed"
        try:
            values, steps = settings(self.model, scenario, point)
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
            t = 0.0
            for h in steps:
                self.fmu.doStep(t, h)
                t += h
            return "ok", tuple(self.fmu.getReal(self.outputs)), ""
        except Exception as e:  # a run never takes the map down with it
            return status, NAN, error_message(self.log, e)
        finally:
            if getattr(self.fmu, "component", None):
                self.fmu.fmi2FreeInstance(self.fmu.component)
                self.fmu.component = None

    def close(self):
        self.fmu.freeLibrary()
        del _logs[self.key]


def run_chunk(sha, fmu, scenario, start, stop):
    """The table rows of the points `start..stop`, as a DataFrame."""
    runner = Runner(*unpacked(sha, fmu))
    try:
        rows = [table.row(p, *runner.run(scenario, p)) for p in scenario.points(start, stop)]
    finally:
        runner.close()
    return table.frame(table.columns(scenario), rows)
