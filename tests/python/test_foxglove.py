"""quadleg-bridge --foxglove: the live view over the Foxglove WebSocket protocol
(served by the Foxglove SDK), watched by a Python client that speaks the
protocol (`websockets`, subprotocol foxglove.sdk.v1) and decodes the CDR
messages with mcap-ros2-support's dynamic decoder."""

import asyncio
import json
import re
import socket
import subprocess
import struct
import threading
import time

import pytest
import websockets
from mcap_ros2._dynamic import generate_dynamic

from conftest import CODES, FMU, PLANT, ROOT, RUN, Process, shm_fmu, sockets_of, unique_leg

T = 1e-3
URDF = (ROOT / "urdf/quadleg_leg.urdf").read_text()
URDF_URI = "package://quadleg/urdf/quadleg_leg.urdf"
SUBPROTOCOL = "foxglove.sdk.v1"  # the SDK refuses the older foxglove.websocket.v1
OUTPUTS = [f"{n}[{i}]" for n in ["q", "qd", "p", "p_d", "e", "tau", "Kp", "Kd", "rmse"] for i in (1, 2, 3)] + ["rmse_norm", "energy"]


def live_bridge(bridge, *args, addr="127.0.0.1:0"):
    b = bridge("--foxglove", *([addr] if addr else []), *args)
    line = b.proc.stderr.readline()
    m = re.search(r"Foxglove live view on (ws://\S+)", line)
    assert m, line
    return b, m.group(1)


class Watcher(threading.Thread):
    """A Foxglove client on its own thread: subscribes to `topics` as they are
    advertised, fetches the URDF, and keeps every message it receives."""

    def __init__(self, url, topics, seconds):
        super().__init__(daemon=True)
        self.url, self.topics, self.seconds = url, topics, seconds
        self.server_info, self.channels, self.messages = None, {}, []
        self.assets, self.statuses = {}, []
        self.subscribed = threading.Event()
        self.error = None

    def run(self):
        try:
            asyncio.run(self.watch())
        except Exception as e:  # reported by the test
            self.error = e
            self.subscribed.set()

    async def watch(self):
        async with websockets.connect(self.url, subprotocols=[SUBPROTOCOL], max_size=None) as ws:
            assert ws.subprotocol == SUBPROTOCOL
            subs, next_id = {}, 1
            await ws.send(json.dumps({"op": "fetchAsset", "uri": URDF_URI, "requestId": 1}))
            await ws.send(json.dumps({"op": "fetchAsset", "uri": "package://quadleg/nothing", "requestId": 2}))
            # Read-only: a client channel is refused.
            await ws.send(json.dumps({"op": "advertise", "channels": [{"id": 1, "topic": "/cmd", "encoding": "json", "schemaName": "x"}]}))
            # Until the stream has been quiet for a second, or at most `seconds`.
            end, quiet_since = time.monotonic() + self.seconds, None
            while time.monotonic() < end:
                try:
                    frame = await asyncio.wait_for(ws.recv(), 0.2)
                    quiet_since = None
                except asyncio.TimeoutError:
                    quiet_since = quiet_since or time.monotonic()
                    if self.messages and time.monotonic() - quiet_since > 1.0:
                        break
                    continue
                now = time.time_ns()
                if isinstance(frame, str):
                    m = json.loads(frame)
                    if m["op"] == "serverInfo":
                        self.server_info = m
                    elif m["op"] == "advertise":
                        new = []
                        for c in m["channels"]:
                            self.channels[c["id"]] = c
                            if c["topic"] in self.topics and c["id"] not in subs.values():
                                subs[next_id] = c["id"]
                                new.append({"id": next_id, "channelId": c["id"]})
                                next_id += 1
                        if new:
                            await ws.send(json.dumps({"op": "subscribe", "subscriptions": new}))
                        if len(subs) == len(self.topics):
                            self.subscribed.set()
                    elif m["op"] == "status":
                        self.statuses.append(m)
                elif frame[0] == 1:  # MessageData: op, subscription id, log time, payload
                    sub, log_time = struct.unpack_from("<IQ", frame, 1)
                    c = self.channels[subs[sub]]
                    self.messages.append((c["topic"], log_time, now, frame[13:]))
                elif frame[0] == 4:  # FetchAssetResponse: op, request id, status, error, data
                    req, status, n = struct.unpack_from("<IBI", frame, 1)
                    self.assets[req] = (status, frame[10 : 10 + n].decode(), frame[10 + n :])

    def decoded(self, topic):
        (c,) = [c for c in self.channels.values() if c["topic"] == topic]
        assert (c["encoding"], c["schemaEncoding"]) == ("cdr", "ros2msg")
        decode = generate_dynamic(c["schemaName"], c["schema"])[c["schemaName"]]
        return [(lt, now, decode(p)) for t, lt, now, p in self.messages if t == topic], c["schemaName"]


def pct(xs, p):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(p / 100 * (len(xs) - 1)))]


def test_the_live_view_streams_every_tick_at_1khz_with_the_fmus_values(slave, plant, bridge):
    leg = unique_leg("fox")
    plant(leg)
    b, url = live_bridge(bridge)
    topics = {f"/quadleg/{leg}/{n}" for n in ["joint_states", "foot", "foot_desired", "metrics"]} | {"/tf", "/robot_description"}
    watcher = Watcher(url, topics, seconds=20.0)
    watcher.start()
    s = shm_fmu(slave, leg, controller=CODES["ATJ"])
    # The leg's channels are advertised with its first samples, and the watcher
    # subscribes at once: a live view has no history, so it sees the run from then.
    began = time.time_ns()
    outputs = paced_from(s, 0, 3000)
    produced = 3000 / ((time.time_ns() - began) / 1e9)
    assert watcher.subscribed.is_set() and watcher.error is None, watcher.error
    watcher.join(20)
    assert watcher.error is None, watcher.error

    info = watcher.server_info
    assert info["name"] == "quadleg-bridge" and "assets" in info["capabilities"]
    assert not {"clientPublish", "parameters", "services"} & set(info["capabilities"]), "read-only"
    assert any("clientPublish" in st["message"] for st in watcher.statuses), watcher.statuses
    assert watcher.assets[1] == (0, "", URDF.encode()), "the URDF through fetchAsset"
    assert watcher.assets[2][0] == 1 and "no asset" in watcher.assets[2][1]

    (rd,), name = watcher.decoded("/robot_description")
    assert name == "std_msgs/msg/String" and rd[2].data == URDF, "the URDF, latched to the new subscriber"

    js, _ = watcher.decoded(f"/quadleg/{leg}/joint_states")
    foot, _ = watcher.decoded(f"/quadleg/{leg}/foot")
    foot_d, _ = watcher.decoded(f"/quadleg/{leg}/foot_desired")
    metrics, name = watcher.decoded(f"/quadleg/{leg}/metrics")
    tf, _ = watcher.decoded("/tf")
    assert name == "quadleg_msgs/msg/LegMetrics"
    ticks = [m.tick for _, _, m in metrics]
    # Subscribed within the first 0.2 s: every later sample arrives, in order.
    assert ticks[0] <= 200 and ticks == list(range(ticks[0], 3001)), f"{len(ticks)} samples from tick {ticks[0]}"
    # The subscriptions began a sample or two apart: match the messages by log time.
    by_time = [{lt: msg for lt, _, msg in topic} for topic in (js, foot, foot_d, tf)]
    assert all(len(t) >= len(metrics) - 5 for t in by_time), [len(t) for t in by_time]
    for lt, _, m in metrics[5:]:
        j, f, fd, frames = (t[lt] for t in by_time)
        assert j.header.stamp.sec * 10**9 + j.header.stamp.nanosec == lt
        assert [t.child_frame_id for t in frames.transforms] == ["link1", "link2", "link3", "foot"]
        values = [*j.position, *j.velocity, f.point.x, f.point.y, f.point.z, fd.point.x, fd.point.y, fd.point.z]
        values += [*m.e, *j.effort, *m.kp, *m.kd, *m.rmse, m.rmse_norm, m.energy]
        # The sample published after step k is the FMU's outputs after that step.
        assert values == outputs[m.tick - 1], f"tick {m.tick}"
        assert m.controller == CODES["ATJ"] and j.name == ["joint1", "joint2", "joint3"]

    # The live view keeps the producer's pace (fmpy's paced loop, about 1 kHz on
    # a quiet machine): test_the_live_view_keeps_a_real_time_run_at_1khz checks 1 kHz itself.
    stamps = [lt for lt, _, _ in metrics]
    rate = (len(stamps) - 1) / ((stamps[-1] - stamps[0]) / 1e9)
    print(f"\nlive view of a paced fmpy run: {len(stamps)} samples, {rate:.1f} Hz by log time, the loop ran at {produced:.1f} Hz")
    assert abs(rate / produced - 1) < 0.05, (rate, produced)


def stream_report(what, metrics):
    """Ticks per second of log time, gaps, receipt rate and latency; printed."""
    stamps = [lt for lt, _, _ in metrics]
    rate = (metrics[-1][2].tick - metrics[0][2].tick) / ((stamps[-1] - stamps[0]) / 1e9)
    gaps = sorted(b - a for a, b in zip(stamps, stamps[1:]))
    arrivals = [now for _, now, _ in metrics]
    received = (len(arrivals) - 1) / ((arrivals[-1] - arrivals[0]) / 1e9)
    latency = [now - lt for lt, now, _ in metrics]
    print(
        f"\n{what}: {len(stamps)} samples, {rate:.1f} ticks/s by log time (gap p50 {pct(gaps, 50) / 1e6:.3f} ms, "
        f"max {gaps[-1] / 1e6:.2f} ms), received at {received:.1f} samples/s; bridge receipt → Python client p50 "
        f"{pct(latency, 50) / 1e6:.2f} ms, p99 {pct(latency, 99) / 1e6:.2f} ms, max {max(latency) / 1e6:.2f} ms"
    )
    return rate, received, gaps


def paced_from(s, k0, k1):
    out = []
    start = time.perf_counter() - k0 * T
    for k in range(k0, k1):
        delay = start + k * T - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        s.fmu.doStep(k * T, T)
        out.append(s.get(*OUTPUTS))
    return out


def listening_ports(pid):
    """(address, port) of every TCP port the process listens on."""
    return {(address, port) for _, address, port in sockets_of(pid, listening=True)}


def test_the_live_view_is_off_by_default(bridge):
    b = bridge()
    time.sleep(0.3)
    assert listening_ports(b.proc.pid) == {("0100007F", b.port)}, "only zenoh's loopback port"


def test_without_an_address_it_serves_on_127_0_0_1_8765(bridge):
    with socket.socket() as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind(("127.0.0.1", 8765))
        except OSError:
            pytest.skip("port 8765 is taken on this machine")
    b, url = live_bridge(bridge, addr=None)
    assert url == "ws://127.0.0.1:8765"
    assert ("0100007F", 8765) in listening_ports(b.proc.pid)

    async def hello():
        async with websockets.connect(url, subprotocols=[SUBPROTOCOL]) as ws:
            return json.loads(await asyncio.wait_for(ws.recv(), 5))

    assert asyncio.run(hello())["op"] == "serverInfo"


def test_the_live_view_keeps_a_real_time_run_at_1khz(bridge, tmp_path):
    """A real run: quadleg-run steps the FMU on quadleg-plant --real-time's clock,
    1 kHz; the client receives every sample from its subscription on, 1 ms apart."""
    leg = unique_leg("rt")
    plant = Process([str(PLANT), "--real-time", "--leg", leg], "serving")
    try:
        b, url = live_bridge(bridge)
        topics = {f"/quadleg/{leg}/{n}" for n in ["joint_states", "foot", "foot_desired", "metrics"]}
        watcher = Watcher(url, topics, seconds=20.0)
        watcher.start()
        stats = tmp_path / "stats.json"
        # A patient runner: on a busy test machine the plant may stall for a while.
        args = ["--set", "controller=TJ", "--duration", "3", "--plant-timeout", "2", "--stats", str(stats)]
        run = subprocess.run([str(RUN), "--leg", leg, "--fmu", str(FMU), *args], capture_output=True, text=True, timeout=60)
        assert run.returncode == 0, run.stderr
        watcher.join(30)
        assert watcher.error is None, watcher.error
    finally:
        plant.stop()
    result = json.loads(stats.read_text())
    metrics, _ = watcher.decoded(f"/quadleg/{leg}/metrics")
    feet, _ = watcher.decoded(f"/quadleg/{leg}/foot")
    desired, _ = watcher.decoded(f"/quadleg/{leg}/foot_desired")
    # Every sample from the subscription on (seq counts published samples; a
    # period the runner overslept has no tick of its own, so ticks may skip).
    seqs, ticks = [m.seq for _, _, m in metrics], [m.tick for _, _, m in metrics]
    assert seqs[0] <= 200 and seqs == list(range(seqs[0], seqs[0] + len(seqs))), f"{len(seqs)} samples from seq {seqs[0]}"
    assert ticks[-1] >= 3000 and ticks == sorted(ticks), "to the run's end"
    print(f"\nquadleg-run: {result['legs'][0]['misses']} misses; ticks skipped {sum(b - a - 1 for a, b in zip(ticks, ticks[1:]))}")
    rate, received, gaps = stream_report("live view of quadleg-run at 1 kHz", metrics)
    # The plant's clock: a sample a millisecond, logged as it came (fewer only for
    # the periods the runner overslept on a busy machine), and received as fast.
    produced = (len(seqs) - 1) / ((metrics[-1][0] - metrics[0][0]) / 1e9)
    assert abs(pct(gaps, 50) - 1e6) < 0.05e6, (pct(gaps, 50), produced)
    assert abs(received / produced - 1) < 0.05, (received, produced)
    feet, desired = ({lt: msg.point for lt, _, msg in t} for t in (feet, desired))
    for lt, _, m in metrics[5:]:
        assert abs(m.t - m.tick * T) < 1e-12 and m.controller == CODES["TJ"]
        p, pd = feet[lt], desired[lt]
        # e = p_d - p, as the FMU computes it.
        assert list(m.e) == [pd.x - p.x, pd.y - p.y, pd.z - p.z]
    (leg_result,) = result["legs"]
    last = metrics[-1][2]
    assert (last.rmse_norm, last.energy, list(last.rmse)) == (leg_result["rmse_norm"], leg_result["energy"], leg_result["rmse"]), "the run's own numbers"
