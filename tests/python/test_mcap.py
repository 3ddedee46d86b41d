"""Recordings as ROS 2 bags in MCAP: the study's (`quadleg study --mcap`) and the
bridge's (`quadleg-bridge --record`), read back with the `mcap` package and its
ROS 2 decoder, and with rosbags, and checked against the study's CSV, its
summary and the FMU's outputs at the same tick."""

import json
import os
import re
import shutil
import signal
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from conftest import BRIDGE, CODES, NOMINAL_MM, QUADLEG, ROOT, free_port, shm_fmu, study_run, unique_leg, zenoh_client

T = 1e-3
URDF = ROOT / "urdf/quadleg_leg.urdf"
# The FMU's outputs a telemetry sample holds, in the record's order.
OUTPUTS = [f"{n}[{i}]" for n in ["q", "qd", "p", "p_d", "e", "tau", "Kp", "Kd", "rmse"] for i in (1, 2, 3)] + ["rmse_norm", "energy"]
TYPES = {
    "joint_states": "sensor_msgs/msg/JointState",
    "foot": "geometry_msgs/msg/PointStamped",
    "foot_desired": "geometry_msgs/msg/PointStamped",
    "metrics": "quadleg_msgs/msg/LegMetrics",
}
JOINTS = ["joint1", "joint2", "joint3"]
LINKS = ["base_link", "link1", "link2", "link3", "foot"]


def leg_topics(leg):
    return {f"/quadleg/{leg}/{name}": ty for name, ty in TYPES.items()}


def read_bag(path):
    """{topic: [(log_time, sequence, decoded message)]} in the file's order, and
    the reader's header, summary and schemas by topic."""
    by_topic = {}
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header, summary = reader.get_header(), reader.get_summary()
        schemas = {}
        for schema, channel, message, ros in reader.iter_decoded_messages(log_time_order=False):
            by_topic.setdefault(channel.topic, []).append((message.log_time, message.sequence, ros))
            schemas[channel.topic] = (schema.name, schema.encoding, channel.message_encoding)
    return by_topic, header, summary, schemas


def rows(by_topic, leg, frame="base_link"):
    """Each sample of `leg` as (tick, t, seq, controller, the 29 outputs, log_time)."""
    t = {name: by_topic[f"/quadleg/{leg}/{name}"] for name in TYPES}
    n = len(t["metrics"])
    assert all(len(v) == n for v in t.values()), {k: len(v) for k, v in t.items()}
    out = []
    for (lt, sq, js), (_, _, foot), (_, _, foot_d), (_, _, m) in zip(t["joint_states"], t["foot"], t["foot_desired"], t["metrics"]):
        assert js.name == JOINTS
        assert foot.header.frame_id == foot_d.header.frame_id == m.header.frame_id == frame
        stamp = js.header.stamp.sec * 10**9 + js.header.stamp.nanosec
        assert stamp == lt and sq == m.seq % 2**32
        values = [*js.position, *js.velocity, *(foot.point.x, foot.point.y, foot.point.z)]
        values += [foot_d.point.x, foot_d.point.y, foot_d.point.z, *m.e, *js.effort, *m.kp, *m.kd, *m.rmse, m.rmse_norm, m.energy]
        out.append((m.tick, m.t, m.seq, m.controller, values, lt))
    return out


def check_ros2_file(header, summary, schemas, legs, others=False):
    """A ROS 2 bag: profile ros2, ros2msg schemas, CDR messages on the documented
    topics. With `others`, legs of other tests on this machine may be there too
    (the bridge records every leg it finds)."""
    assert header.profile == "ros2"
    expected = {"/tf": "tf2_msgs/msg/TFMessage", "/robot_description": "std_msgs/msg/String"}
    for leg in legs:
        expected.update(leg_topics(leg))
    topics = {c.topic for c in summary.channels.values()}
    if others:
        assert set(expected) <= topics
        for topic in topics - set(expected):
            leg = topic.split("/")[2]
            expected.update(leg_topics(leg))
    assert topics == set(expected)
    for topic, (name, encoding, message_encoding) in schemas.items():
        assert (name, encoding, message_encoding) == (expected[topic], "ros2msg", "cdr"), topic
    assert {c.compression for c in summary.chunk_indexes} == {""}, "chunks are not compressed"


def quat_rotate(q, v):
    x, y, z, w = q
    u = np.array([x, y, z])
    return v + 2.0 * np.cross(u, np.cross(u, v) + w * v)


def foot_from_tf(tf):
    """The foot's origin in base_link, by composing the TF chain."""
    frames = {t.child_frame_id: t for t in tf.transforms}
    chain, frame = [], "foot"
    while frame in frames:
        t = frames[frame]
        chain.append(t.transform)
        frame = t.header.frame_id
    assert frame == "base_link" and len(chain) == 4
    p = np.zeros(3)
    for tr in chain:  # foot's parent first: p_parent = R p_child + t
        r = tr.rotation
        p = quat_rotate((r.x, r.y, r.z, r.w), p) + np.array([tr.translation.x, tr.translation.y, tr.translation.z])
    return p


# ---------------------------------------------------------------------------
# The study's bags


@pytest.fixture(scope="module")
def study_out():
    out = Path(tempfile.mkdtemp(prefix="quadleg-pytest-mcap-")) / "results"
    subprocess.run([str(QUADLEG), "study", "--quiet", "--mcap", "--out", str(out)], check=True)
    yield out
    shutil.rmtree(out.parent, ignore_errors=True)


@pytest.fixture(scope="module")
def summary(study_out):
    return json.loads((study_out / "summary.json").read_text())


def csv_of(study_out, run):
    data = np.genfromtxt(study_out / run["csv"], delimiter=",", names=True)
    return data


def test_every_run_has_its_bag_beside_its_csv(study_out, summary):
    assert len(summary["runs"]) == 39
    for run in summary["runs"]:
        bag = study_out / Path(run["csv"]).with_suffix(".mcap")
        assert bag.is_file(), bag
        with open(bag, "rb") as f:
            reader = make_reader(f)
            assert reader.get_header().profile == "ros2"
            stats = reader.get_summary().statistics
        # 3001 samples of five messages each, and the URDF once.
        assert stats.message_count == 5 * 3001 + 1, run["csv"]


@pytest.mark.parametrize(
    "controller,deviation,mass",
    [("SMC", NOMINAL_MM, 0.0), ("TJ", NOMINAL_MM, 0.0), ("ATJ", NOMINAL_MM, 0.0), ("ATJ", [0.0, 0.0, 0.0], 0.0), ("SMC", NOMINAL_MM, 1.0)],
)
def test_the_study_bag_holds_the_csv_and_the_summary(study_out, summary, controller, deviation, mass):
    run = study_run(summary, controller, deviation, mass)
    by_topic, header, s, schemas = read_bag(study_out / Path(run["csv"]).with_suffix(".mcap"))
    check_ros2_file(header, s, schemas, ["leg0"])
    (_, _, rd), = by_topic["/robot_description"]
    assert rd.data == URDF.read_text()
    got = rows(by_topic, "leg0")
    csv = csv_of(study_out, run)
    assert len(got) == len(csv) == 3001
    cols = lambda row, names: [float(row[n]) for n in names]
    state = ["q1", "q2", "q3", "qd1", "qd2", "qd3", "px", "py", "pz", "pdx", "pdy", "pdz", "ex", "ey", "ez"]
    held = ["tau1", "tau2", "tau3", "kp_x", "kp_y", "kp_z", "kd_x", "kd_y", "kd_z"]
    for k, (tick, t, seq, code, values, log_time) in enumerate(got):
        assert (tick, seq, code) == (k, k, CODES[controller])
        assert t == float(csv[k]["t"]) and log_time == round(t * 1e9) and abs(t - k * T) < 1e-12
        assert values[:15] == cols(csv[k], state), f"tick {k}"
        # The torque and gains held over the period before t_k: the CSV's row k - 1.
        assert values[15:24] == (cols(csv[k - 1], held) if k else [0.0] * 9), f"tick {k}"
    # The running metrics end at the study's numbers, bit for bit.
    last = got[-1][4]
    assert last[24:27] == run["rmse"] and last[27] == run["rmse_norm"] and last[28] == run["energy"]


@pytest.mark.parametrize("controller", ["SMC", "TJ", "ATJ"])
def test_the_study_bag_equals_the_fmus_outputs_at_every_tick(fmu_path, study_out, summary, controller):
    run = study_run(summary, controller)
    by_topic, *_ = read_bag(study_out / Path(run["csv"]).with_suffix(".mcap"))
    got = rows(by_topic, "leg0")
    r = simulate_fmu(fmu_path, stop_time=3, output_interval=T, start_values={"controller": CODES[controller]}, output=OUTPUTS)
    assert len(r) == len(got) == 3001
    for k, (row, (_, _, _, _, values, _)) in enumerate(zip(r, got)):
        assert [float(row[n]) for n in OUTPUTS] == values, f"tick {k}"


def test_rosbags_reads_the_study_bag(study_out, summary):
    run = study_run(summary, "ATJ")
    path = study_out / Path(run["csv"]).with_suffix(".mcap")
    by_topic, *_ = read_bag(path)
    stock = get_typestore(Stores.ROS2_HUMBLE)
    with AnyReader([path]) as reader:
        found = {c.topic: (c.msgtype, c.msgcount) for c in reader.connections}
        assert found == {
            **{t: (ty, 3001) for t, ty in leg_topics("leg0").items()},
            "/tf": ("tf2_msgs/msg/TFMessage", 3001),
            "/robot_description": ("std_msgs/msg/String", 1),
        }
        seen = {}
        for conn, t, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            i = seen.get(conn.topic, 0)
            seen[conn.topic] = i + 1
            log_time, _, ref = by_topic[conn.topic][i]
            assert t == log_time
            if conn.topic == "/robot_description":
                assert msg.data == URDF.read_text()
            elif conn.topic.endswith("/metrics"):
                assert (msg.tick, msg.controller, msg.rmse_norm, msg.energy) == (ref.tick, ref.controller, ref.rmse_norm, ref.energy)
                assert list(msg.kp) == ref.kp and list(msg.e) == ref.e
            elif conn.topic.endswith("/joint_states"):
                assert list(msg.position) == ref.position and list(msg.effort) == ref.effort
            if not conn.msgtype.startswith("quadleg_msgs") and i < 50:
                # The stock ROS 2 Humble types write exactly the bytes in the file.
                again = stock.serialize_cdr(stock.deserialize_cdr(raw, conn.msgtype), conn.msgtype)
                assert bytes(again) == bytes(raw), conn.topic
    assert seen["/quadleg/leg0/metrics"] == 3001


def test_the_tf_frames_put_the_foot_at_p(study_out, summary):
    run = study_run(summary, "TJ")
    by_topic, *_ = read_bag(study_out / Path(run["csv"]).with_suffix(".mcap"))
    tfs, feet = by_topic["/tf"], by_topic["/quadleg/leg0/foot"]
    assert len(tfs) == 3001
    for (lt, _, tf), (lt2, _, foot) in list(zip(tfs, feet))[::50]:
        assert lt == lt2
        assert [t.child_frame_id for t in tf.transforms] == LINKS[1:]
        assert [t.header.frame_id for t in tf.transforms] == LINKS[:-1]
        p = foot_from_tf(tf)
        assert np.allclose(p, [foot.point.x, foot.point.y, foot.point.z], atol=1e-12, rtol=0), (p, foot.point)


# ---------------------------------------------------------------------------
# The bridge's recording


def paced_outputs(fmus, seconds):
    """Steps every FMU once per 1 ms of wall time; each FMU's outputs after each step."""
    outs = [[] for _ in fmus]
    start = time.perf_counter()
    for k in range(round(seconds / T)):
        delay = start + k * T - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        for s, out in zip(fmus, outs):
            s.fmu.doStep(k * T, T)
            out.append(s.get(*OUTPUTS))
    return outs


def wait_alive(session, leg, timeout=5.0):
    import threading

    import zenoh

    appeared = threading.Event()
    sub = session.liveliness().declare_subscriber(f"quadleg/{leg}/alive", lambda s: s.kind == zenoh.SampleKind.PUT and appeared.set(), history=True)
    assert appeared.wait(timeout), f"leg {leg} never appeared"
    sub.undeclare()


@pytest.mark.parametrize("sig,tf_prefix", [(signal.SIGINT, False), (signal.SIGTERM, True)], ids=["SIGINT", "SIGTERM, --tf-prefix"])
def test_the_bridge_records_every_sample_of_every_leg(slave, plant, bridge, tmp_path, sig, tf_prefix):
    legs = [unique_leg("rec"), unique_leg("rec")]
    plant(*legs)
    path = tmp_path / "run.mcap"
    started = time.time_ns()
    b = bridge("--record", str(path), *(["--tf-prefix"] if tf_prefix else []))
    assert f"recording to {path}" in b.proc.stderr.readline()
    with zenoh_client(b.port) as session:
        fmus = [shm_fmu(slave, leg, name=f"fmu{i}", controller=CODES[c]) for i, (leg, c) in enumerate(zip(legs, ["ATJ", "SMC"]))]
        for leg in legs:
            wait_alive(session, leg)
        outputs = paced_outputs(fmus, 1.5)
    time.sleep(0.3)
    ended = time.time_ns()
    assert b.kill(sig) == 0
    err = b.proc.stderr.read()
    # Other tests' legs on this machine may be recorded too.
    assert re.search(rf"recorded \d+ samples \(\d+ messages\) to {path}", err), err
    assert "lost" not in err, err
    by_topic, header, summary, schemas = read_bag(path)
    check_ros2_file(header, summary, schemas, legs, others=True)
    counts = {c.topic: summary.statistics.channel_message_counts[i] for i, c in summary.channels.items()}
    assert all(counts[t] == 1500 for leg in legs for t in leg_topics(leg)), "the summary and footer were written"
    (rd_time, _, rd), = by_topic["/robot_description"]
    assert rd.data == URDF.read_text() and started <= rd_time
    # Each leg's link frames: the URDF's names, or with --tf-prefix <leg>/<link>.
    frames = {t.child_frame_id for _, _, tf in by_topic["/tf"] for t in tf.transforms}
    for leg in legs:
        prefix = f"{leg}/" if tf_prefix else ""
        assert {prefix + link for link in LINKS[1:]} <= frames
    for leg, controller, expected in zip(legs, [CODES["ATJ"], CODES["SMC"]], outputs):
        got = rows(by_topic, leg, f"{leg}/base_link" if tf_prefix else "base_link")
        assert [r[2] for r in got] == list(range(1500)), "every sample, in order"
        times = [r[5] for r in got]
        assert started <= times[0] and times[-1] <= ended and times == sorted(times), "logged at their receipt time"
        for k, ((tick, t, _, code, values, _), want) in enumerate(zip(got, expected)):
            # The sample published after step k is the state at t_{k+1}.
            assert (tick, code) == (k + 1, controller) and abs(t - (k + 1) * T) < 1e-12
            assert values == want, f"{leg} tick {tick}"
    with AnyReader([path]) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        assert counts[f"/quadleg/{legs[1]}/metrics"] == 1500 and counts["/tf"] >= 3000
        last = None
        for conn, t, raw in reader.messages(connections=[c for c in reader.connections if c.topic == f"/quadleg/{legs[0]}/metrics"]):
            last = reader.deserialize(raw, conn.msgtype)
        assert (last.tick, last.rmse_norm, last.energy) == (1500, outputs[0][-1][27], outputs[0][-1][28])


@pytest.fixture
def small_disk(tmp_path):
    """A 256-KiB tmpfs: a disk that fills a quarter of a second into a run."""
    if os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    disk = tmp_path / "disk"
    disk.mkdir()
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "quadleg-test-disk", str(disk)], check=True)
    yield disk
    subprocess.run(["umount", str(disk)], check=True)


def test_a_disk_full_from_the_start_is_a_clear_error():
    """/dev/full fails every write with ENOSPC: the bridge refuses to start."""
    r = subprocess.run([str(BRIDGE), "--port", str(free_port()), "--record", "/dev/full"], capture_output=True, text=True, timeout=20)
    assert r.returncode == 1
    assert "cannot record to /dev/full: I/O error" in r.stderr and "No space left on device" in r.stderr, r.stderr


def test_a_disk_that_fills_stops_the_recording_not_the_bridge(slave, plant, bridge, small_disk):
    """The disk fills a quarter of a second into the run: the bridge says so, goes
    on forwarding every sample over zenoh, and exits non-zero at the end."""
    import threading

    from quadleg_ipc import TELEMETRY_FORMAT as RECORD

    path = small_disk / "run.mcap"
    leg = unique_leg("full")
    plant(leg)
    b = bridge("--record", str(path))
    records, lock = [], threading.Lock()

    def on(sample):
        with lock:
            records.extend(RECORD.iter_unpack(sample.payload.to_bytes()))

    with zenoh_client(b.port) as session:
        sub = session.declare_subscriber(f"quadleg/{leg}/telemetry", on)
        s = shm_fmu(slave, leg, controller=CODES["TJ"])
        wait_alive(session, leg)
        paced_outputs([s], 2.0)
        time.sleep(0.3)
        sub.undeclare()
    assert [r[2] for r in records] == list(range(2000)), "nothing lost over zenoh"
    assert b.kill(signal.SIGTERM) == 1
    err = b.proc.stderr.read()
    assert f"recording to {path}: I/O error" in err and "No space left on device" in err, err
    assert "the recording stops, the bridge goes on" in err and "samples; the file is incomplete" in err, err
    assert err.strip().splitlines()[-1] == "quadleg-bridge: error: the recording failed", err
