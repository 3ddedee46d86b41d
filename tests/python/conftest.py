"""Shared fixtures and helpers: the packaged FMU, its variables, the study's
numbers, an fmpy slave whose log messages the tests can read, the processes a
test starts, the FMU in shm mode, the sockets of a process, a zenoh client and
the docs' runnable examples."""

import json
import os
import re
import shutil
import subprocess
import tempfile
from ctypes import byref
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy import calloc, free
from fmpy.fmi1 import FMICallException
from fmpy.logging import addLoggerProxy

ROOT = Path(__file__).resolve().parents[2]
# The generated contract module (python/quadleg_ipc.py), importable without a build.
import sys

sys.path.insert(0, str(ROOT / "python"))
FMU = Path(os.environ.get("QUADLEG_FMU", ROOT / "target/fmu/QuadLegController.fmu"))
QUADLEG = Path(os.environ.get("QUADLEG_BIN", ROOT / "target/release/quadleg"))
PLANT = Path(os.environ.get("QUADLEG_PLANT", ROOT / "target/release/quadleg-plant"))
BRIDGE = Path(os.environ.get("QUADLEG_BRIDGE", ROOT / "target/release/quadleg-bridge"))
RUN = Path(os.environ.get("QUADLEG_RUN", ROOT / "target/release/quadleg-run"))
# The FMI 3.0 FMUs, written by `cargo xtask fmu` under fmi3/ beside the FMI 2.0 ones.
FMU3 = Path(os.environ.get("QUADLEG_FMU3", FMU.parent / "fmi3" / FMU.name))
PLANT_FMU3 = FMU3.parent / "QuadLegPlant.fmu"
# Written beside the controller FMU by `cargo xtask fmu`.
PLANT_FMU = FMU.parent / "QuadLegPlant.fmu"
SSP = FMU.parent / "QuadLegSystem.ssp"
def _items(type_name):
    """An enumeration's items from the tracked model description: the codes are
    defined once, on the Rust enums, and reach Python only through the XML."""
    md = read_model_description(str(ROOT / "modelDescription/modelDescription.xml"))
    (t,) = [t for t in md.typeDefinitions if t.name == type_name]
    return {i.name: int(i.value) for i in t.items}


CODES = _items("Controller")
PLANT_MODES = _items("PlantMode")
NOMINAL_MM = [20.0, 4.0, -12.0]

# The status a refused FMI call returns (fmi2Error, fmi3Error).
ERROR = 3


def fails(s, call, *args, message):
    """`call(*args)` is refused with an error status and `message` in the log."""
    with pytest.raises(FMICallException) as e:
        call(*args)
    assert e.value.status == ERROR
    assert message in s.last_error(), s.messages[-3:]


def shm_fmu(slave, leg, name="fmu", plant_mode=PLANT_MODES["shm"], controller=CODES["ATJ"], telemetry=False):
    """A controller instance on `leg`, initialized and ready to step."""
    s = slave(name).instantiate()
    s.fmu.setupExperiment(startTime=0.0, stopTime=3.0)
    s.fmu.enterInitializationMode()
    s.fmu.setInteger([s.vr["controller"], s.vr["plant"]], [controller, plant_mode])
    s.fmu.setString([s.vr["leg"]], [leg])
    s.fmu.setBoolean([s.vr["telemetry"]], [telemetry])
    s.fmu.exitInitializationMode()
    return s


def sockets_of(pid, listening=False):
    """(protocol, local address, port) of every socket the process has open; with
    `listening`, its listening TCP sockets only."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            m = re.match(r"socket:\[(\d+)\]", str(fd.readlink()))
        except OSError:
            continue
        if m:
            inodes.add(m.group(1))
    found = []
    for proto in ["tcp", "tcp6"] if listening else ["tcp", "tcp6", "udp", "udp6"]:
        for line in Path(f"/proc/{pid}/net/{proto}").read_text().splitlines()[1:]:
            fields = line.split()
            if fields[9] in inodes and (not listening or fields[3] == "0A"):  # 0A: LISTEN
                address, port = fields[1].split(":")
                found.append((proto, address, int(port, 16)))
    return found


def documented(doc, name):
    """The fenced block of `docs/<doc>` marked `<!-- example: NAME -->`."""
    m = re.search(rf"<!-- example: {re.escape(name)} -->\n```\w+\n(.*?)```", (ROOT / "docs" / doc).read_text(), re.S)
    assert m, f"docs/{doc} has no `{name}` example"
    return m.group(1)


@pytest.fixture(scope="session")
def fmu_path():
    assert FMU.is_file(), f"{FMU} is missing: run `cargo xtask fmu` first"
    return str(FMU)


@pytest.fixture(scope="session")
def fmu3_path():
    assert FMU3.is_file(), f"{FMU3} is missing: run `cargo xtask fmu` first"
    return str(FMU3)


@pytest.fixture(scope="session")
def ssp_controller_fmu(tmp_path_factory):
    """The SSP's own copy of the controller FMU (integer-enumerations dialect)."""
    import zipfile

    path = tmp_path_factory.mktemp("ssp") / "QuadLegController.fmu"
    path.write_bytes(zipfile.ZipFile(SSP).read("resources/QuadLegController.fmu"))
    return str(path)


@pytest.fixture(scope="session")
def md(fmu_path):
    return read_model_description(fmu_path)


@pytest.fixture(scope="session")
def vr(md):
    """Variable name -> value reference."""
    return {v.name: v.valueReference for v in md.modelVariables}


@pytest.fixture(scope="session")
def unzipped(fmu_path):
    d = extract(fmu_path)
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="session")
def plant_fmu_path():
    assert PLANT_FMU.is_file(), f"{PLANT_FMU} is missing: run `cargo xtask fmu` first"
    return str(PLANT_FMU)


@pytest.fixture(scope="session")
def plant_md(plant_fmu_path):
    return read_model_description(plant_fmu_path)


@pytest.fixture(scope="session")
def plant_unzipped(plant_fmu_path):
    d = extract(plant_fmu_path)
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="session")
def ssp_path():
    assert SSP.is_file(), f"{SSP} is missing: run `cargo xtask fmu` first"
    return str(SSP)


@pytest.fixture(scope="session")
def study():
    """The study's summary.json for the paper scenario, run fresh by the CLI."""
    out = Path(tempfile.mkdtemp(prefix="quadleg-pytest-study-")) / "results"
    subprocess.run([str(QUADLEG), "study", "--quiet", "--out", str(out)], check=True)
    summary = json.loads((out / "summary.json").read_text())
    shutil.rmtree(out.parent, ignore_errors=True)
    return summary


def study_run(summary, controller, deviation_mm=NOMINAL_MM, mass=0.0):
    runs = [
        r
        for r in summary["runs"]
        if r["controller"] == controller and r["deviation_mm"] == deviation_mm and abs(r["mass_uncertainty"] - mass) < 1e-12
    ]
    assert len(runs) == 1, (controller, deviation_mm, mass)
    return runs[0]


# fmpy's logger proxy (the C function that formats a message with vsnprintf, as FMI
# Library does) forwards to ONE global Python logger: each addLoggerProxy call
# replaces it. Registering a logger per instance would leave the proxy calling a
# freed ctypes callback once that instance is collected, and the next FMU that logs
# through any fmpy host in the process (simulate_fmu, simulate_ssp) would crash the
# interpreter. So the proxy is installed once, for the session, around one
# dispatcher that hands each message to the instance named by its
# componentEnvironment.
_LOGGERS = {}


def _dispatch(env, instance, status, category, message):
    record = _LOGGERS.get(env)
    if record is not None:
        record((status, category.decode(), message.decode()))


_DISPATCH = fmi2CallbackLoggerTYPE(_dispatch)
_PROXY = fmi2CallbackFunctions()
_PROXY.logger = _DISPATCH
addLoggerProxy(byref(_PROXY))
_keys = iter(range(1, 1_000_000_000))


class Slave:
    """An FMU2Slave with a logger that records (status, category, message)."""

    def __init__(self, md, unzipped, name="leg", guid=None):
        self.messages = []
        key = next(_keys)
        _LOGGERS[key] = self.messages.append
        cb = fmi2CallbackFunctions()
        cb.logger = _PROXY.logger  # the proxy, which formats, then calls _dispatch
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        cb.componentEnvironment = key
        self.callbacks = cb
        self.fmu = FMU2Slave(
            guid=guid or md.guid,
            unzipDirectory=unzipped,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.vr = {v.name: v.valueReference for v in md.modelVariables}

    def instantiate(self, logging_on=False):
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging_on)
        return self

    def start(self, stop_time=3.0, reals=None, ints=None):
        self.instantiate()
        self.fmu.setupExperiment(startTime=0.0, stopTime=stop_time)
        self.fmu.enterInitializationMode()
        if reals:
            self.set_real(reals)
        if ints:
            self.fmu.setInteger([self.vr[k] for k in ints], list(ints.values()))
        self.fmu.exitInitializationMode()
        return self

    def set_real(self, values):
        self.fmu.setReal([self.vr[k] for k in values], list(values.values()))

    def get(self, *names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def last_error(self):
        errors = [m for s, c, m in self.messages if s >= 3]
        return errors[-1] if errors else ""

    def close(self):
        # FMU2Slave.freeInstance also unloads the library; keep it loaded for
        # the other instances of the session.
        self.fmu.fmi2FreeInstance(self.fmu.component)
        self.fmu.component = None


def _slaves(md, unzipped):
    made = []

    def make(name="leg", guid=None):
        s = Slave(md, unzipped, name=name, guid=guid)
        made.append(s)
        return s

    yield make
    for s in made:
        if getattr(s.fmu, "component", None):
            s.close()


@pytest.fixture
def slave(md, unzipped):
    """Controller instances, freed after the test."""
    yield from _slaves(md, unzipped)


@pytest.fixture
def plant_slave(plant_md, plant_unzipped):
    """Plant FMU instances, freed after the test."""
    yield from _slaves(plant_md, plant_unzipped)


_legs = iter(range(1_000_000))


def unique_leg(tag="t"):
    """A leg name no other test or test run uses: service names derive from it."""
    return f"{tag}{os.getpid()}x{next(_legs)}"


class Process:
    """A process this test started, ready once a stderr line says `ready`; stopped
    by its PID. Log lines before it are allowed (iceoryx2 warns when it first reads
    its global config, which a start-up does when it cleans up after a dead
    process), as the Rust test kit allows them."""

    MAX_EARLY_LINES = 16

    def __init__(self, args, ready):
        self.proc = subprocess.Popen(args, stderr=subprocess.PIPE, text=True)
        said = []
        for _ in range(self.MAX_EARLY_LINES + 1):
            line = self.proc.stderr.readline()
            said.append(line)
            if not line or ready in line:
                break
        assert ready in said[-1], "".join(said)

    def kill(self, sig):
        self.proc.send_signal(sig)
        return self.proc.wait(timeout=10)

    def stop(self):
        if self.proc.poll() is None:
            import signal

            return self.kill(signal.SIGTERM)
        return self.proc.returncode


class PlantProcess(Process):
    """quadleg-plant serving `legs`; it reports on stderr once its services exist."""

    def __init__(self, *legs):
        assert PLANT.is_file(), f"{PLANT} is missing: run `cargo build --release -p quadleg-plant`"
        self.legs = legs
        super().__init__([str(PLANT)] + [a for leg in legs for a in ("--leg", leg)], "serving")


@pytest.fixture
def plant():
    started = []

    def start(*legs):
        p = PlantProcess(*legs)
        started.append(p)
        return p

    yield start
    for p in started:
        p.stop()


def free_port():
    import socket

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


class BridgeProcess(Process):
    """quadleg-bridge on its own port."""

    def __init__(self, *args, port=None):
        assert BRIDGE.is_file(), f"{BRIDGE} is missing: run `cargo build --release -p quadleg-bridge`"
        self.port = port or free_port()
        super().__init__([str(BRIDGE), "--port", str(self.port), *args], "zenoh on")


@pytest.fixture
def bridge():
    started = []

    def start(*args, port=None):
        b = BridgeProcess(*args, port=port)
        started.append(b)
        return b

    yield start
    for b in started:
        b.stop()


def zenoh_client_config(endpoint, ca=None):
    """A zenoh client of `endpoint` that scouts nothing (TLS with `ca` when given)."""
    import zenoh

    conf = zenoh.Config()
    conf.insert_json5("mode", '"client"')
    conf.insert_json5("connect/endpoints", json.dumps([endpoint]))
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("scouting/gossip/enabled", "false")
    if ca:
        conf.insert_json5("transport/link/tls/root_ca_certificate", json.dumps(str(ca)))
    return conf


def zenoh_client(port):
    """A zenoh session, a client of the bridge on loopback `port`."""
    import zenoh

    return zenoh.open(zenoh_client_config(f"tcp/127.0.0.1:{port}"))


@pytest.fixture
def cpu_load():
    """Two CPU-bound processes (`stress-ng --cpu 2`) for as long as the test runs,
    stopped by their PID. `cargo xtask test` installs stress-ng when it is missing."""
    import signal

    proc = subprocess.Popen(["stress-ng", "--cpu", "2", "--quiet", "--timeout", "600s"])
    yield proc
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=10)
