"""quadleg's shared-memory contract for Python peers: message layouts, codes and
names. Generated from msgs/src/ by `cargo xtask generate`; do not edit.
Needs nothing but the standard library."""

import ctypes
import struct
from collections import namedtuple

PROTOCOL_VERSION = 1
ROOT = "quadleg"

KIND_STEP, KIND_RESET, KIND_CONFIGURE = 1, 2, 3
FLAG_NOTIFY = 1
STATUS = {0: "ok", 1: "bad version", 2: "bad request", 3: "not ready", 4: "diverged"}


def services(leg):
    """The iceoryx2 service names of one leg."""
    return {
        "request": f"quadleg/{leg}/plant/request",
        "response": f"quadleg/{leg}/plant/response",
        "plant_wake": f"quadleg/{leg}/plant/wake",
        "controller_wake": f"quadleg/{leg}/controller/wake",
        "telemetry": f"quadleg/{leg}/telemetry",
    }


def realtime_services(leg):
    """Protocol 2: the iceoryx2 service names of one leg."""
    return {
        "state": f"quadleg/{leg}/rt/state",
        "command": f"quadleg/{leg}/rt/command",
        "wake": f"quadleg/{leg}/rt/wake",
    }


def zenoh_keys(leg):
    """The zenoh key expressions the bridge declares for one leg."""
    return {"telemetry": f"quadleg/{leg}/telemetry", "status": f"quadleg/{leg}/status", "alive": f"quadleg/{leg}/alive"}


# The telemetry service's settings: a peer that opens or creates it asks for exactly these.
TELEMETRY_SETTINGS = {"subscriber_max_buffer_size": 2048, "history_size": 2048, "max_subscribers": 8, "max_publishers": 4, "max_nodes": 16}
# The wake-up event all telemetry publishers notify: its name, settings and event ids.
TELEMETRY_WAKE = "quadleg/telemetry/wake"
TELEMETRY_WAKE_SETTINGS = {"max_nodes": 128, "max_notifiers": 128, "max_listeners": 8, "event_id_max_value": 2}
WAKE_SAMPLES, WAKE_ANNOUNCED = 1, 2


# Protocol 2 (a plant that keeps its own time).
REALTIME_VERSION = 2
STATE_WAITING, STATE_MISSED, STATE_WATCHDOG, STATE_SATURATED, STATE_SAFE, STATE_DIVERGED = 1, 2, 4, 8, 16, 32
COMMAND_SAFE = 1
# Service settings: a peer that opens or creates a protocol-2 service asks for these.
REALTIME_SETTINGS = {"max_nodes": 16, "state_subscriber_max_buffer_size": 256, "command_subscriber_max_buffer_size": 8}

class PlantParams(ctypes.Structure):
    """136 bytes."""

    _fields_ = [
        ("mass", ctypes.c_double * 3),  # link masses, kg (nominal)
        ("length", ctypes.c_double * 3),  # link lengths, m
        ("com", ctypes.c_double * 3),  # joint-to-COM distances, m
        ("inertia", ctypes.c_double * 3),  # transverse inertias, kg·m²
        ("gravity", ctypes.c_double * 3),  # gravity in the base frame (x up), m/s²
        ("mass_uncertainty", ctypes.c_double),  # u: the plant uses masses and inertias × (1 + u); > −1
        ("substeps", ctypes.c_uint32),  # RK4 substeps per step, 1 to 100
        ("reserved", ctypes.c_uint32),  # 0 (not checked)
    ]

PLANT_PARAMS_FORMAT = struct.Struct("<3d3d3d3d3ddII")
assert ctypes.sizeof(PlantParams) == PLANT_PARAMS_FORMAT.size == 136


class PlantRequest(ctypes.Structure):
    """248 bytes, controller → plant."""

    _fields_ = [
        ("version", ctypes.c_uint32),  # 1
        ("kind", ctypes.c_uint32),  # 1 = STEP, 2 = RESET, 3 = CONFIGURE
        ("seq", ctypes.c_uint64),  # increases by one per request; echoed in the response
        ("flags", ctypes.c_uint32),  # bit 0 NOTIFY: after responding, notify `…/controller/wake`
        ("reserved", ctypes.c_uint32),  # 0 (not checked)
        ("tau", ctypes.c_double * 3),  # STEP: joint torques to hold, N·m
        ("dt", ctypes.c_double),  # STEP: how long to hold them, s (> 0)
        ("q", ctypes.c_double * 3),  # RESET: joint angles, rad
        ("qd", ctypes.c_double * 3),  # RESET: joint rates, rad/s
        ("t", ctypes.c_double),  # RESET: the plant's clock, s
        ("params", PlantParams),  # CONFIGURE: the leg
    ]

    @staticmethod
    def type_name():
        """The iceoryx2 type name a peer must declare."""
        return "quadleg::PlantRequest.v1"


PLANT_REQUEST_FORMAT = struct.Struct("<IIQII3dd3d3dd3d3d3d3d3ddII")
assert ctypes.sizeof(PlantRequest) == PLANT_REQUEST_FORMAT.size == 248


class PlantResponse(ctypes.Structure):
    """72 bytes, plant → controller."""

    _fields_ = [
        ("version", ctypes.c_uint32),  # 1
        ("status", ctypes.c_uint32),  # 0 OK, 1 bad version, 2 bad request, 3 not ready, 4 diverged (see below)
        ("seq", ctypes.c_uint64),  # the request's `seq`
        ("t", ctypes.c_double),  # the plant's clock after the request, s
        ("q", ctypes.c_double * 3),  # joint angles after the request, rad
        ("qd", ctypes.c_double * 3),  # joint rates after the request, rad/s
    ]

    @staticmethod
    def type_name():
        """The iceoryx2 type name a peer must declare."""
        return "quadleg::PlantResponse.v1"


PLANT_RESPONSE_FORMAT = struct.Struct("<IIQd3d3d")
assert ctypes.sizeof(PlantResponse) == PLANT_RESPONSE_FORMAT.size == 72


class Telemetry(ctypes.Structure):
    """264 bytes, controller → readers, one per control tick."""

    _fields_ = [
        ("version", ctypes.c_uint32),  # 1
        ("controller", ctypes.c_uint32),  # 1 SMC, 2 TJ, 3 ATJ
        ("seq", ctypes.c_uint64),  # 0, 1, 2, … per publisher: a gap is a lost sample
        ("tick", ctypes.c_uint64),  # k: the sample describes t_k
        ("t", ctypes.c_double),  # t_k, s
        ("q", ctypes.c_double * 3),  # joint angles at t_k, rad
        ("qd", ctypes.c_double * 3),  # joint rates, rad/s
        ("p", ctypes.c_double * 3),  # foot position FK(q), m
        ("p_d", ctypes.c_double * 3),  # desired foot position, m
        ("e", ctypes.c_double * 3),  # p_d − p, m
        ("tau", ctypes.c_double * 3),  # the torque held over [t_{k−1}, t_k], N·m
        ("kp", ctypes.c_double * 3),  # the proportional gains it used, N/m
        ("kd", ctypes.c_double * 3),  # the derivative gains, N·s/m
        ("rmse", ctypes.c_double * 3),  # RMSE per axis over [0, t_k], m
        ("rmse_norm", ctypes.c_double),  # its norm, m
        ("energy", ctypes.c_double),  # control energy over [0, t_k], J
    ]

    @staticmethod
    def type_name():
        """The iceoryx2 type name a peer must declare."""
        return "quadleg::Telemetry.v1"


TELEMETRY_FORMAT = struct.Struct("<IIQQd3d3d3d3d3d3d3d3d3ddd")
assert ctypes.sizeof(Telemetry) == TELEMETRY_FORMAT.size == 264


class JointState(ctypes.Structure):
    """144 bytes, protocol 2, real-time plant → controller, once per period."""

    _fields_ = [
        ("version", ctypes.c_uint32),  # 2
        ("status", ctypes.c_uint32),  # bits: 1 WAITING, 2 MISSED, 4 WATCHDOG, 8 SATURATED, 16 SAFE, 32 DIVERGED (see below)
        ("k", ctypes.c_uint64),  # the period this state starts; a command for it carries the same k
        ("t", ctypes.c_double),  # t_k = k T, s
        ("stamp_ns", ctypes.c_uint64),  # CLOCK_MONOTONIC at publication, ns
        ("period_start_ns", ctypes.c_uint64),  # CLOCK_MONOTONIC of period k's scheduled start, ns
        ("period_ns", ctypes.c_uint64),  # T, ns
        ("deadline_ns", ctypes.c_uint64),  # D: the command for k must arrive by period_start_ns + D, ns
        ("q", ctypes.c_double * 3),  # joint angles at t_k, rad
        ("qd", ctypes.c_double * 3),  # joint rates at t_k, rad/s
        ("tau", ctypes.c_double * 3),  # the torque applied over period k − 1 (after limits, hold or safe action), N·m
        ("misses", ctypes.c_uint64),  # periods whose command missed its deadline, since the plant started
        ("saturations", ctypes.c_uint64),  # periods whose torque was clipped, since the plant started
    ]

    @staticmethod
    def type_name():
        """The iceoryx2 type name a peer must declare."""
        return "quadleg::JointState.v2"


JOINT_STATE_FORMAT = struct.Struct("<IIQdQQQQ3d3d3dQQ")
assert ctypes.sizeof(JointState) == JOINT_STATE_FORMAT.size == 144


class JointCommand(ctypes.Structure):
    """56 bytes, protocol 2, controller → real-time plant, once per period."""

    _fields_ = [
        ("version", ctypes.c_uint32),  # 2
        ("flags", ctypes.c_uint32),  # bit 0 SAFE: apply the safe action instead of `tau`
        ("k", ctypes.c_uint64),  # the period it is for: the `k` of the state it answers
        ("tau", ctypes.c_double * 3),  # joint torques to hold over period k, N·m (finite)
        ("state_stamp_ns", ctypes.c_uint64),  # the answered state's `stamp_ns` (for latency; not checked)
        ("sent_ns", ctypes.c_uint64),  # CLOCK_MONOTONIC when sent, ns (not checked)
    ]

    @staticmethod
    def type_name():
        """The iceoryx2 type name a peer must declare."""
        return "quadleg::JointCommand.v2"


JOINT_COMMAND_FORMAT = struct.Struct("<IIQ3dQQ")
assert ctypes.sizeof(JointCommand) == JOINT_COMMAND_FORMAT.size == 56


TelemetryRecord = namedtuple("TelemetryRecord", [f[0] for f in Telemetry._fields_])


def decode_telemetry(payload):
    """The telemetry records in `payload` (one or more 264-byte records, as the
    bridge sends them), each a TelemetryRecord with 3-vectors as tuples."""
    out = []
    for r in TELEMETRY_FORMAT.iter_unpack(bytes(payload)):
        head, rest = list(r[:5]), r[5:]
        vectors = [tuple(rest[i:i + 3]) for i in range(0, 27, 3)]
        out.append(TelemetryRecord(*head, *vectors, rest[27], rest[28]))
    return out
