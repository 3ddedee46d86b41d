"""A host that has its own iceoryx2 node, in the same process as the FMU: it keeps
its node, its services and its samples, and the FMU keeps working, in every plant
mode. The FMU never cleans up "dead" nodes, because a node that another copy of
iceoryx2 made in the same process looks dead to it (docs/ipc.md)."""

import ctypes

import iceoryx2 as iox2
import pytest

from conftest import CODES, PLANT_MODES, unique_leg
from quadleg_ipc import TELEMETRY_SETTINGS, Telemetry, services

T = 1e-3
TICKS = 3000


class Ping(ctypes.Structure):
    """The host's own message on a service of its own."""

    _fields_ = [("n", ctypes.c_uint64)]

    @staticmethod
    def type_name():
        return "quadleg_test::Ping"


def telemetry_service(node, leg):
    """The telemetry service with the settings the FMU opens it with (docs/ipc.md)."""
    b = node.service_builder(iox2.ServiceName.new(services(leg)["telemetry"])).publish_subscribe(Telemetry)
    b = b.enable_safe_overflow(True)
    for setting, value in TELEMETRY_SETTINGS.items():
        b = getattr(b, setting)(value)
    return b.open_or_create()


def drain(subscriber, into):
    while True:
        sample = subscriber.receive()
        if sample is None:
            return
        m = sample.payload().contents
        into.append((m.seq, m.tick, m.controller, m.rmse_norm))
        sample.delete()


@pytest.mark.parametrize("mode", ["embedded", "external", "shm"])
def test_a_host_with_its_own_iceoryx2_node_keeps_it_and_gets_every_sample(slave, plant, mode):
    check_coexistence(slave, plant, mode)


def test_coexistence_holds_with_both_cores_busy(slave, plant, cpu_load):
    """The same shm run, unpaced, while stress-ng keeps both cores busy."""
    check_coexistence(slave, plant, "shm")
    assert cpu_load.poll() is None, "the load ran throughout"


def check_coexistence(slave, plant, mode):
    assert ctypes.sizeof(Telemetry) == 264
    leg = unique_leg("coexist")
    if mode == "shm":
        plant(leg)
    iox2.set_log_level_from_env_or(iox2.LogLevel.Warn)
    node = iox2.NodeBuilder.new().create(iox2.ServiceType.Ipc)
    own = node.service_builder(iox2.ServiceName.new(f"quadleg-test/{leg}/ping")).publish_subscribe(Ping).open_or_create()
    ping_out = own.publisher_builder().create()
    ping_in = own.subscriber_builder().create()
    subscriber = telemetry_service(node, leg).subscriber_builder().create()

    s = slave(f"coexist-{mode}").instantiate()
    s.fmu.setupExperiment(startTime=0.0, stopTime=3.0)
    s.fmu.enterInitializationMode()
    s.fmu.setInteger([s.vr["controller"], s.vr["plant"]], [CODES["TJ"], PLANT_MODES[mode]])
    s.fmu.setString([s.vr["leg"]], [leg])
    s.fmu.setBoolean([s.vr["telemetry"]], [True])
    s.fmu.exitInitializationMode()
    got = []
    for k in range(TICKS):
        if mode == "external":
            s.set_real({"q_meas[1]": 0.01 * k / TICKS, "q_meas[2]": 1.0, "q_meas[3]": -1.5})
        s.fmu.doStep(k * T, T)  # unpaced: as fast as the FMU goes
        if k % 100 == 99:
            drain(subscriber, got)
    drain(subscriber, got)
    failures = s.fmu.getInteger([s.vr["telemetry_failures"]])[0]
    rmse = s.get("rmse_norm")[0]
    s.close()

    assert failures == 0
    assert [g[0] for g in got] == list(range(TICKS)), "every sample, in order, none lost"
    # The tick a sample describes: in external mode the measurement's, in the
    # closed loops the state the tick produced (docs/telemetry.md).
    first = 0 if mode == "external" else 1
    assert [g[1] for g in got] == list(range(first, first + TICKS))
    assert {g[2] for g in got} == {CODES["TJ"]}
    if mode != "external":
        assert got[-1][3] > 0.0
    # After the FMU came and went, the host's own ports still work.
    ping_out.send_copy(Ping(n=42))
    sample = ping_in.receive()
    assert sample is not None and sample.payload().contents.n == 42
    sample.delete()
    assert rmse == rmse  # the FMU worked: a number, not NaN
    # No error was logged by the FMU in any of this.
    assert not [m for st, _, m in s.messages if st >= 2], s.messages[-3:]
