"""quadleg-bridge: iceoryx2 telemetry over zenoh, watched by eclipse-zenoh subscribers."""

import json
import signal
import struct
import subprocess
import sys
import threading
import time

import pytest
import zenoh

from conftest import BRIDGE, CODES, PLANT_MODES, ROOT, documented, shm_fmu, sockets_of, unique_leg, zenoh_client

T = 1e-3
from quadleg_ipc import TELEMETRY_FORMAT as RECORD  # generated from the Rust struct
WATCH = ["q[1]", "q[2]", "q[3]", "tau[1]", "tau[2]", "tau[3]", "rmse_norm", "energy"]


def watched(r):
    """The fields of a record that WATCH names, in that order."""
    return [*r[5:8], *r[20:23], r[32], r[33]]


def paced(s, t0, t1, every=None):
    """Steps at 1 kHz of wall time; returns the watched outputs after each step."""
    rows = []
    start = time.perf_counter()
    for k in range(round((t1 - t0) / T)):
        delay = start + k * T - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        s.fmu.doStep(t0 + k * T, T)
        rows.append(s.get(*WATCH))
        if every:
            every(k)
    return rows


class Collector:
    def __init__(self, session, key):
        self.records, self.sizes, self.encodings = [], [], []
        self.lock = threading.Lock()
        self.sub = session.declare_subscriber(key, self.on)

    def on(self, sample):
        data = sample.payload.to_bytes()
        with self.lock:
            self.sizes.append(len(data))
            self.encodings.append(str(sample.encoding))
            self.records.extend(RECORD.iter_unpack(data))


def wait_alive(session, leg, timeout=5.0):
    """Blocks until the bridge declares the leg alive."""
    appeared = threading.Event()

    def on(sample):
        if sample.kind == zenoh.SampleKind.PUT:
            appeared.set()

    sub = session.liveliness().declare_subscriber(f"quadleg/{leg}/alive", on, history=True)
    assert appeared.wait(timeout), f"leg {leg} never appeared"
    sub.undeclare()


def test_every_tick_arrives_at_1khz_with_the_fmus_values(slave, plant, bridge):
    leg = unique_leg("z")
    plant(leg)
    b = bridge()
    with zenoh_client(b.port) as session:
        got = Collector(session, f"quadleg/{leg}/telemetry")
        s = shm_fmu(slave, leg)
        wait_alive(session, leg)
        rows = paced(s, 0.0, 3.0)
        time.sleep(0.3)
    seqs = [r[2] for r in got.records]
    assert seqs == list(range(3000)), f"{len(seqs)} samples, first gaps at {[i for i, x in enumerate(seqs) if x != i][:5]}"
    assert all(e == "application/octet-stream;quadleg.Telemetry.v1" for e in got.encodings), set(got.encodings)
    for k, (r, row) in enumerate(zip(got.records, rows)):
        assert r[0] == 1 and r[3] == k + 1
        assert watched(r) == row, f"sample {k}"


def test_a_service_made_with_the_earlier_settings_is_opened_as_it_is(slave, bridge):
    """A peer written from the earlier docs/ipc.md made the telemetry service with
    buffer and history 256: the FMU and the bridge open it as it is, the bridge
    says what it lacks, and nothing is lost."""
    import iceoryx2 as iox2

    from quadleg_ipc import TELEMETRY_SETTINGS, Telemetry, services

    leg = unique_leg("earlier")
    node = iox2.NodeBuilder.new().create(iox2.ServiceType.Ipc)
    earlier = dict(TELEMETRY_SETTINGS, subscriber_max_buffer_size=256, history_size=256)
    b = node.service_builder(iox2.ServiceName.new(services(leg)["telemetry"])).publish_subscribe(Telemetry)
    b = b.enable_safe_overflow(True)
    for setting, value in earlier.items():
        b = getattr(b, setting)(value)
    service = b.create()
    br = bridge()
    with zenoh_client(br.port) as session:
        got = Collector(session, f"quadleg/{leg}/telemetry")
        s = shm_fmu(slave, leg, plant_mode=PLANT_MODES["embedded"], telemetry=True)
        wait_alive(session, leg)
        rows = paced(s, 0.0, 1.0)
        time.sleep(0.3)
    seqs = [r[2] for r in got.records]
    assert seqs == list(range(1000)), f"{len(seqs)} samples"
    assert [watched(r) for r in got.records] == rows
    br.stop()
    err = br.proc.stderr.read()
    assert (
        f"the telemetry service of leg `{leg}` was made by a peer with a history of 256 (this build makes 2048), "
        "subscriber buffers of 256 (this build makes 2048)" in err
    ), err
    del service  # the peer's service stayed open throughout


def test_status_queryable_answers_with_the_latest_sample(slave, plant, bridge):
    leg = unique_leg("q")
    plant(leg)
    b = bridge()
    with zenoh_client(b.port) as session:
        s = shm_fmu(slave, leg, controller=CODES["SMC"])
        wait_alive(session, leg)
        rows = paced(s, 0.0, 0.2)
        time.sleep(0.1)
        replies = [r.ok for r in session.get(f"quadleg/{leg}/status") if r.ok]
        assert len(replies) == 1
        status = json.loads(replies[0].payload.to_string())
        assert status["leg"] == leg and status["schema"] == "quadleg.Telemetry.v1"
        assert status["latest"]["tick"] == 200 and status["latest"]["controller"] == 1
        assert status["latest"]["q"] == rows[-1][:3]
        assert status["metrics"]["rmse_norm"] == rows[-1][6] and status["metrics"]["energy"] == rows[-1][7]
        assert status["bridge"] == {"received": 200, "lost": 0, "published": 200}
        assert [r for r in session.get(f"quadleg/{unique_leg('none')}/status")] == []


def test_liveliness_appears_and_disappears(slave, bridge):
    leg = unique_leg("live")
    b = bridge()
    events = []
    with zenoh_client(b.port) as session:
        sub = session.liveliness().declare_subscriber("quadleg/*/alive", lambda s: events.append((str(s.key_expr), s.kind)))
        s = shm_fmu(slave, leg, plant_mode=PLANT_MODES["embedded"], telemetry=True)  # publishing telemetry
        deadline = time.monotonic() + 3
        while (f"quadleg/{leg}/alive", zenoh.SampleKind.PUT) not in events and time.monotonic() < deadline:
            time.sleep(0.02)
        assert (f"quadleg/{leg}/alive", zenoh.SampleKind.PUT) in events
        paced(s, 0.0, 0.05)
        s.close()  # the FMU and its telemetry publisher go away
        deadline = time.monotonic() + 3
        while (f"quadleg/{leg}/alive", zenoh.SampleKind.DELETE) not in events and time.monotonic() < deadline:
            time.sleep(0.02)
        assert (f"quadleg/{leg}/alive", zenoh.SampleKind.DELETE) in events, events
        sub.undeclare()


def test_bridge_killed_and_restarted_mid_run(slave, plant, bridge):
    leg = unique_leg("restart")
    plant(leg)
    first = bridge()
    port = first.port
    with zenoh_client(port) as session:
        got = Collector(session, f"quadleg/{leg}/telemetry")
        s = shm_fmu(slave, leg, controller=CODES["TJ"])
        wait_alive(session, leg)
        reference = shm_fmu(slave, leg, name="reference", plant_mode=PLANT_MODES["embedded"], controller=CODES["TJ"])
        restarted = {}

        def chaos(k):
            if k == 500:
                first.kill(signal.SIGKILL)
            if k == 900:
                restarted["bridge"] = bridge(port=port)

        rows = paced(s, 0.0, 2.0, every=chaos)
        time.sleep(0.3)
    expected = []
    for k in range(2000):
        reference.fmu.doStep(k * T, T)
        expected.append(reference.get(*WATCH))
    assert rows == expected, "the control results do not depend on the bridge"
    seqs = [r[2] for r in got.records]
    assert seqs[:400] == list(range(400)), "before the kill"
    after = [x for x in seqs if x >= 1000]
    assert after and after[-1] == 1999, "telemetry resumed after the restart"
    assert after == list(range(after[0], 2000)), "and has no gaps since"


LOOPBACK = {"0100007F", "00000000000000000000000001000000"}  # 127.0.0.1 and ::1


def test_no_socket_is_opened_beyond_loopback(slave, bridge):
    leg = unique_leg("sock")
    b = bridge()
    with zenoh_client(b.port) as session:
        s = shm_fmu(slave, leg, plant_mode=PLANT_MODES["embedded"], telemetry=True)
        wait_alive(session, leg)
        paced(s, 0.0, 0.1)
        found = sockets_of(b.proc.pid)
    assert found, "the bridge has sockets"
    beyond = [f for f in found if f[1] not in LOOPBACK]
    assert not beyond, beyond
    assert not [f for f in found if f[0].startswith("udp")], "no UDP: multicast scouting is off"
    assert ("tcp", "0100007F", b.port) in found


def test_the_documented_python_subscriber_runs(slave, bridge):
    code = documented("telemetry.md", "subscriber")
    assert 8 <= len(code.strip().splitlines()) <= 16
    assert (ROOT / "docs/examples/subscriber.py").read_text() == code, "docs/examples/subscriber.py is the same code"
    leg = unique_leg("doc")
    b = bridge()
    code = code.replace("7447", str(b.port))
    example = subprocess.Popen([sys.executable, "-c", code, "5"], stdout=subprocess.PIPE, text=True)
    time.sleep(1.0)  # let it connect
    s = shm_fmu(slave, leg, plant_mode=PLANT_MODES["embedded"], telemetry=True)
    paced(s, 0.0, 0.5)
    out, _ = example.communicate(timeout=10)
    lines = out.strip().splitlines()
    assert len(lines) == 5 and all(f"quadleg/{leg}/telemetry seq=" in line for line in lines), out


def test_decimation_and_batching(slave, bridge):
    leg = unique_leg("rate")
    b = bridge("--decimate", "10", "--batch", "5", "--flush-ms", "1000")
    with zenoh_client(b.port) as session:
        got = Collector(session, f"quadleg/{leg}/telemetry")
        s = shm_fmu(slave, leg, plant_mode=PLANT_MODES["embedded"], telemetry=True)
        wait_alive(session, leg)
        paced(s, 0.0, 0.5)
        time.sleep(0.2)
    assert [r[2] for r in got.records] == list(range(0, 500, 10))
    assert set(got.sizes) == {5 * RECORD.size}


def test_a_bad_config_file_is_a_clear_error(tmp_path):
    bad = tmp_path / "bad.json5"
    bad.write_text("{ mode: 'nonsense' ")
    r = subprocess.run([str(BRIDGE), "--config", str(bad)], capture_output=True, text=True, timeout=20)
    assert r.returncode == 1
    assert f"cannot use zenoh config {bad}" in r.stderr, r.stderr


def unpaced_run(slave, leg, name):
    """A whole 3-s shm run at the FMU's full speed, as fmpy users run it."""
    s = shm_fmu(slave, leg, name=name, controller=CODES["TJ"])
    for k in range(3000):
        s.fmu.doStep(k * T, T)
    failures = s.fmu.getInteger([s.vr["telemetry_failures"]])[0]
    s.close()
    return failures


def test_ten_unpaced_runs_under_load_lose_nothing(slave, plant, bridge, cpu_load):
    """Discovery misses no run however short, and nothing is lost on the way, with
    the bridge on its defaults and both cores busy with stress-ng."""
    legs = [unique_leg("fast") for _ in range(10)]
    plant(*legs)
    b = bridge()
    lost = {}
    with zenoh_client(b.port) as session:
        for i, leg in enumerate(legs):
            got = Collector(session, f"quadleg/{leg}/telemetry")
            started = time.perf_counter()
            assert unpaced_run(slave, leg, f"fast{i}") == 0
            took = time.perf_counter() - started
            deadline = time.monotonic() + 10
            while len(got.records) < 3000 and time.monotonic() < deadline:
                time.sleep(0.01)
            seqs = [r[2] for r in got.records]
            if seqs != list(range(3000)):
                lost[leg] = (len(seqs), 3000 - len(set(seqs)), f"{took:.2f} s")
            got.sub.undeclare()
    assert cpu_load.poll() is None, "the load ran throughout"
    assert not lost, f"runs with lost samples (received, missing, run time): {lost}"


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_stops_the_bridge_cleanly(slave, bridge, sig):
    """A signal that lands while the bridge sleeps on its wake-up event is a stop,
    not an error: exit 0 and a last line that says so."""
    b = bridge()
    time.sleep(0.3)
    assert b.kill(sig) == 0
    assert b.proc.stderr.read().strip().splitlines()[-1] == "quadleg-bridge: stopped"
