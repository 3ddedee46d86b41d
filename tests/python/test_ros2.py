"""quadleg-bridge --ros2: the leg in the ROS 2 graph as rmw_zenoh's nodes see it,
checked with the project's zenohd as the router, zenoh-ros2-sdk (which lists
and decodes rmw_zenoh topics) and plain zenoh subscribers for the bytes. The
type hashes are checked against the `.json` type descriptions that ROS 2's own
wheels ship, and, for the types no wheel ships (tf2_msgs, quadleg_msgs),
against `rosidl hash` run on the vendored `.msg` files."""

import json
import os
import subprocess
import threading
import time
from pathlib import Path

import pytest
import xxhash
import zenoh

from conftest import ROOT, free_port, shm_fmu, unique_leg, zenoh_client_config
from test_bridge import Collector, paced, wait_alive
from test_mcap import foot_from_tf
from test_two_machines import ZENOHD

VENV = Path(os.environ.get("VIRTUAL_ENV", Path(__import__("sys").prefix)))
MSG = ROOT / "ros2/msg"
# quadleg's own message: the ROS 2 package, beside the vendored upstream ones.
OWN = {"quadleg_msgs": ROOT / "ros2/quadleg_msgs"}
TYPES = {
    "joint_states": "sensor_msgs/msg/JointState",
    "foot": "geometry_msgs/msg/PointStamped",
    "foot_desired": "geometry_msgs/msg/PointStamped",
    "metrics": "quadleg_msgs/msg/LegMetrics",
}


def dds(ros_type):
    pkg, _, name = ros_type.split("/")
    return f"{pkg}::msg::dds_::{name}_"


def shipped_hash(ros_type):
    """The RIHS01 hash of `ros_type` in the ROS 2 wheel's own description, or, for
    a type no wheel ships, `rosidl hash` of the vendored .msg file."""
    shipped = VENV / "share" / f"{ros_type}.json"
    if shipped.is_file():
        return json.loads(shipped.read_text())["type_hashes"][0]["hash_string"]
    pkg, _, name = ros_type.split("/")
    out = Path(os.environ.get("TMPDIR", "/tmp")) / f"rosidl-hash-{os.getpid()}-{pkg}"
    subprocess.run(
        [str(VENV / "bin/rosidl"), "hash", "-o", str(out), "-I", str(VENV / "share"), "-I", str(MSG), pkg, f"msg/{name}.msg"],
        cwd=OWN.get(pkg, MSG / pkg), check=True, capture_output=True, env={**os.environ, "AMENT_PREFIX_PATH": str(VENV)},
    )
    return json.loads((out / f"msg/{name}.json").read_text())["type_hashes"][0]["hash_string"]


@pytest.fixture
def router():
    """The project's zenohd as the router ROS 2's nodes connect to, on loopback."""
    assert ZENOHD.is_file(), f"{ZENOHD} is missing: `cargo xtask test` installs it"
    port = free_port()
    p = subprocess.Popen(
        [str(ZENOHD), "-l", f"tcp/127.0.0.1:{port}", "--no-multicast-scouting", "--cfg", "plugins_loading/enabled:false"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    deadline = time.time() + 10
    import socket

    while time.time() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                break
        time.sleep(0.05)
    yield port
    p.terminate()
    p.wait(timeout=10)


def test_a_run_reaches_rmw_zenoh_subscribers_with_its_keys_tokens_and_attachments(slave, plant, bridge, router):
    from zenoh_ros2_sdk import ROS2Subscriber, get_registry, get_topic_info

    get_registry(messages_dir=str(MSG))
    leg = unique_leg("ros")
    topic = f"/quadleg/{leg}/joint_states"
    key = f"0/quadleg/{leg}/joint_states/{dds(TYPES['joint_states'])}/{shipped_hash(TYPES['joint_states'])}"
    plant(leg)
    b = bridge("--ros2", "--ros2-router", f"tcp/127.0.0.1:{router}")
    decoded, raw, lock = [], [], threading.Lock()
    tfs, feet = [], []
    with zenoh.open(zenoh_client_config(f"tcp/127.0.0.1:{router}")) as ros, zenoh.open(
        zenoh_client_config(f"tcp/127.0.0.1:{b.port}")
    ) as own:
        telemetry = Collector(own, f"quadleg/{leg}/telemetry")

        def on_raw(sample):
            with lock:
                raw.append((sample.payload.to_bytes(), sample.attachment.to_bytes() if sample.attachment else None))

        sub = ros.declare_subscriber(key, on_raw)
        sdk = ROS2Subscriber(topic, TYPES["joint_states"], lambda m: decoded.append(m), router_port=router)
        tf_sub = ROS2Subscriber("/tf", "tf2_msgs/msg/TFMessage", lambda m: tfs.append(m), router_port=router)
        foot_sub = ROS2Subscriber(f"/quadleg/{leg}/foot", TYPES["foot"], lambda m: feet.append(m), router_port=router)
        s = shm_fmu(slave, leg)
        wait_alive(own, leg)
        paced(s, 0.0, 3.0)
        time.sleep(0.5)
        # Listed as ROS 2 lists it: the type and the hash of every leg topic.
        listed = {f"/quadleg/{leg}/{name}": ros_type for name, ros_type in TYPES.items()}
        listed["/tf"] = "tf2_msgs/msg/TFMessage"
        for name, ros_type in listed.items():
            info = get_topic_info(name, router_port=router, verbose=True)
            assert info is not None, name
            assert info.topic_types == [ros_type], info
            [pub] = info.publishers
            assert (pub.node_name, pub.node_namespace) == ("quadleg_bridge", "/quadleg"), pub
            assert pub.type_hash == shipped_hash(ros_type), name
        tokens = [str(r.ok.key_expr) for r in ros.liveliness().get("@ros2_lv/0/**", timeout=2.0) if r.ok]
        sub.undeclare()
        for x in (sdk, tf_sub, foot_sub):
            x.close()
    records = telemetry.records
    assert len(records) == 3000
    # Every sample of the run, each with rmw_zenoh's 33-byte attachment: the
    # sequence from 1, a source time, and the GID hashed from the publisher's token.
    assert len(raw) == len(records), (len(raw), len(records))
    [token] = [t for t in tokens if f"/MP/%/%quadleg/quadleg_bridge/%quadleg%{leg}%joint_states/" in t]
    assert token.endswith(f"/{dds(TYPES['joint_states'])}/{shipped_hash(TYPES['joint_states'])}/::,10:,:,:,,")
    gid = xxhash.xxh3_128_intdigest(token.encode()).to_bytes(16, "little")
    assert any(t.endswith("/NN/%/%quadleg/quadleg_bridge") for t in tokens), tokens
    for i, (_, a) in enumerate(raw):
        assert a is not None and len(a) == 33, i
        assert int.from_bytes(a[:8], "little", signed=True) == i + 1
        assert a[16] == 16 and a[17:] == gid
    # The tf chain of every sample: base_link to foot, which puts the foot where
    # the foot topic says it is.
    assert len(tfs) == len(feet) == len(records)
    for tf, foot in list(zip(tfs, feet))[::50]:
        p = foot_from_tf(tf)
        assert abs(p - [foot.point.x, foot.point.y, foot.point.z]).max() < 1e-12
    # Bit for bit: each joint state carries the telemetry's q, q̇ and τ.
    assert len(decoded) == len(records)
    for m, r in zip(decoded, records):
        assert list(m.position) == list(r[5:8]) and list(m.velocity) == list(r[8:11]) and list(m.effort) == list(r[20:23])


def test_a_node_that_joins_later_gets_the_urdf(bridge, router):
    b = bridge("--ros2", "--ros2-router", f"tcp/127.0.0.1:{router}")
    time.sleep(1.0)
    key = f"0/robot_description/{dds('std_msgs/msg/String')}/{shipped_hash('std_msgs/msg/String')}"
    got = []
    with zenoh.open(zenoh_client_config(f"tcp/127.0.0.1:{router}")) as late:
        # As rmw_zenoh subscribes to a transient-local topic: an advanced
        # subscriber that asks the publishers' caches for their history.
        sub = zenoh.ext.declare_advanced_subscriber(
            late, key, lambda s: got.append(s.payload.to_bytes()),
            history=zenoh.ext.HistoryConfig(detect_late_publishers=True, max_samples=1),
        )
        deadline = time.time() + 5
        while not got and time.time() < deadline:
            time.sleep(0.05)
        sub.undeclare()
    assert b.proc.poll() is None
    [cdr] = got
    urdf = (ROOT / "urdf/quadleg_leg.urdf").read_text()
    # CDR, little-endian: the string's length with its NUL, then its bytes.
    assert cdr[:4] == b"\x00\x01\x00\x00"
    n = int.from_bytes(cdr[4:8], "little")
    assert cdr[8:8 + n] == urdf.encode() + b"\x00"


def test_without_a_router_the_bridge_says_where_it_looked(bridge):
    port = free_port()
    with pytest.raises(AssertionError) as e:
        bridge("--ros2", "--ros2-router", f"tcp/127.0.0.1:{port}")
    assert f"tcp/127.0.0.1:{port}" in str(e.value)
