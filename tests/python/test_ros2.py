"""quadleg-bridge --ros2: the leg in the ROS 2 graph.

- As rmw_zenoh's nodes see it: checked with the project's zenohd as the router,
  zenoh-ros2-sdk (which lists and decodes rmw_zenoh topics) and plain zenoh
  subscribers for the bytes.
- Over Fast DDS, through zenoh-plugin-ros2dds (quadleg-dds-router): checked by a
  real rclpy node (ros2_node.py) in a network namespace of the test's own.

The type hashes are checked against the `.json` type descriptions that ROS 2's
own wheels ship, and, for the types no wheel ships (tf2_msgs, quadleg_msgs),
against `rosidl hash` run on the vendored `.msg` files."""

import contextlib
import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import xxhash
import zenoh

from conftest import ROOT, documented, free_port, shm_fmu, unique_leg, zenoh_client_config
from test_bridge import Collector, paced, unpaced_run, wait_alive
from test_mcap import foot_from_tf
from test_two_machines import ZENOHD, Lab, remove_stale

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
def router_process():
    """The project's zenohd as the router ROS 2's nodes connect to, on loopback."""
    import socket

    assert ZENOHD.is_file(), f"{ZENOHD} is missing: `cargo xtask test` installs it"
    port = free_port()
    p = subprocess.Popen(
        [str(ZENOHD), "-l", f"tcp/127.0.0.1:{port}", "--no-multicast-scouting", "--cfg", "plugins_loading/enabled:false"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    p.port = port
    deadline = time.time() + 10
    while time.time() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                break
        time.sleep(0.05)
    yield p
    if p.poll() is None:
        p.send_signal(signal.SIGCONT)
        p.terminate()
    p.wait(timeout=10)


@pytest.fixture
def router(router_process):
    return router_process.port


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
    assert token.endswith(f"/{dds(TYPES['joint_states'])}/{shipped_hash(TYPES['joint_states'])}/::,1000:,:,:,,")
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


@pytest.mark.parametrize("fate", ["stopped", "killed"])
def test_a_hung_or_dead_ros_side_costs_the_leg_nothing_under_load(slave, plant, bridge, router_process, cpu_load, fate):
    """The router ROS 2's nodes use hangs (SIGSTOP) or dies before a run at full
    speed, with both cores busy: the iceoryx2 side loses no record, and the
    bridge's own subscribers get every one. The bridge then stops cleanly while
    the router is still hung or gone, with the ROS 2 view's account. (The
    rmw_zenoh wire; the DDS wire's ROS 2 session is the same code.)"""
    leg = unique_leg("rosload")
    plant(leg)
    b = bridge("--ros2", "--ros2-router", f"tcp/127.0.0.1:{router_process.port}")
    with zenoh.open(zenoh_client_config(f"tcp/127.0.0.1:{b.port}")) as own:
        got = Collector(own, f"quadleg/{leg}/telemetry")
        if fate == "stopped":
            router_process.send_signal(signal.SIGSTOP)
        else:
            router_process.kill()
            router_process.wait(timeout=10)
        assert unpaced_run(slave, leg, "rosload") == 0, "the FMU's iceoryx2 publisher lost records"
        deadline = time.monotonic() + 10
        while len(got.records) < 3000 and time.monotonic() < deadline:
            time.sleep(0.01)
        assert [r[2] for r in got.records] == list(range(3000))
    assert cpu_load.poll() is None, "the load ran throughout"
    # The bridge stops while the router is still hung or gone, cleanly and
    # within the ROS 2 view's patience (2 s), with the view's account.
    started = time.monotonic()
    assert b.kill(signal.SIGTERM) == 0
    assert time.monotonic() - started < 5
    last = [line for line in b.proc.stderr.read().splitlines() if "ROS 2 view" in line][-1]
    published = re.fullmatch(r"quadleg-bridge: ROS 2 view \(rmw_zenoh, domain 0\): \d+ samples of 1 legs published", last)
    if fate == "stopped":
        # Its thread may be in a socket write to the hung router (once the
        # kernel's send buffer is full): then it is left behind.
        left = "quadleg-bridge: ROS 2 view: left behind, still sending after 2 s (its peer takes nothing)"
        assert published or last == left, last
    else:
        assert published, last


def test_without_a_router_the_bridge_says_where_it_looked(bridge):
    port = free_port()
    with pytest.raises(AssertionError) as e:
        bridge("--ros2", "--ros2-router", f"tcp/127.0.0.1:{port}")
    assert f"tcp/127.0.0.1:{port}" in str(e.value)


# ---------------------------------------------------------------------------
# Over Fast DDS, through zenoh-plugin-ros2dds

DDS_ROUTER = Path(os.environ.get("QUADLEG_DDS_ROUTER", ROOT / "target/dds-router/debug/quadleg-dds-router"))
NODE = Path(__file__).with_name("ros2_node.py")
DOMAIN = 42  # the lab namespace's DDS domain: nothing else runs there


def build_interfaces(prefix):
    """tf2_msgs and quadleg_msgs for rclpy, built by ros2/build_interfaces.py."""
    subprocess.run(
        [sys.executable, str(ROOT / "ros2/build_interfaces.py"), str(prefix), str(OWN["quadleg_msgs"]), str(MSG / "tf2_msgs")],
        check=True, capture_output=True, timeout=300,
    )
    return prefix


@contextlib.contextmanager
def dds_machine(workdir):
    """The ROS 2 machine: a network namespace with the DDS gateway as its zenoh
    router, configured as docs/ros2.md says, on the end of a veth pair."""
    assert os.geteuid() == 0, "network namespaces need root"
    assert DDS_ROUTER.is_file(), f"{DDS_ROUTER} is missing: `cargo xtask test` builds it"
    remove_stale()
    lab = Lab()
    try:
        lab.create()
        port = free_port()
        config = documented("ros2.md", "dds-router")
        for documented_value, ours in [("tcp/127.0.0.1:7447", f"tcp/{lab.lab_ip}:{port}"), ("domain: 0,", f"domain: {DOMAIN},")]:
            assert documented_value in config, f"docs/ros2.md's router config has no `{documented_value}`"
            config = config.replace(documented_value, ours)
        path = Path(workdir) / "router.json5"
        path.write_text(config)
        # DDS on the namespace's loopback only, as docs/ros2.md keeps it on one machine.
        [uri] = re.findall(r"CYCLONEDDS_URI='(.*)'", documented("ros2.md", "dds-loopback"))
        env = {**os.environ, "ROS_DISTRO": "kilted", "CYCLONEDDS_URI": uri}
        lab.router = lab.start([DDS_ROUTER, path], ready="running", env=env)
        lab.endpoint = f"tcp/{lab.lab_ip}:{port}"
        yield lab
    finally:
        lab.remove()


@pytest.fixture(scope="module")
def interfaces(tmp_path_factory):
    return build_interfaces(tmp_path_factory.mktemp("ros2-interfaces") / "prefix")


@pytest.fixture(scope="module")
def dds_lab(tmp_path_factory):
    with dds_machine(tmp_path_factory.mktemp("dds-router")) as lab:
        yield lab


def ros_node(lab, interfaces, *args):
    """ros2_node.py in the lab namespace, on Fast DDS; its stdout is expect()ed."""
    env = {
        **os.environ,
        "RMW_IMPLEMENTATION": "rmw_fastrtps_cpp",
        "ROS_DOMAIN_ID": str(DOMAIN),
        "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
        "PYTHONPATH": str(interfaces / "python"),
        # The wheels' libraries too: this process's bootstrap set them, and
        # the node's own would not run again.
        "LD_LIBRARY_PATH": os.pathsep.join(
            p for p in [str(interfaces / "lib"), str(VENV / "lib"), os.environ.get("LD_LIBRARY_PATH", "")] if p
        ),
    }
    p = lab.start([sys.executable, NODE, *args], stdout=subprocess.PIPE, text=True, env=env)
    threading.Thread(target=p._read, args=(p.proc.stdout,), daemon=True).start()
    return p


def test_an_rclpy_node_on_fast_dds_receives_every_sample_and_the_urdf(dds_lab, interfaces, slave, plant, bridge, tmp_path):
    leg = unique_leg("dds")
    out = tmp_path / "node.json"
    plant(leg)
    b = bridge("--ros2", "--ros2-wire", "ros2dds", "--ros2-router", dds_lab.endpoint)
    with zenoh.open(zenoh_client_config(f"tcp/127.0.0.1:{b.port}")) as own:
        telemetry = Collector(own, f"quadleg/{leg}/telemetry")
        s = shm_fmu(slave, leg)
        wait_alive(own, leg)
        # The leg has appeared, so the bridge has announced its publishers: the
        # gateway's DDS writers have the bridge's QoS, not a reader's.
        node = ros_node(dds_lab, interfaces, "listen", "--leg", leg, "--count", "3000", "--out", out)
        try:
            node.expect("ready", 30)
            gateway_subscribed(dds_lab, [*(f"quadleg/{leg}/{n}" for n in TYPES), "tf"])
            with zenoh.open(zenoh_client_config(dds_lab.endpoint)) as z:
                announced = [str(r.ok.key_expr) for r in z.liveliness().get("@/*/@ros2_lv/MP/**", timeout=2.0) if r.ok]
            paced(s, 0.0, 3.0)
            node.expect("done", 60)
        finally:
            node.stop()
    got = json.loads(out.read_text())
    records = telemetry.records
    assert len(records) == 3000
    root = f"/quadleg/{leg}"
    # Listed by the DDS graph with the type and the hash the bridge computed.
    for name, ros_type in [*((f"{root}/{n}", t) for n, t in TYPES.items()), ("/tf", "tf2_msgs/msg/TFMessage")]:
        assert got["listed"].get(name) == [ros_type], (name, got["listed"])
        [pub] = got["graph"][name]
        assert (pub["type"], pub["hash"]) == (ros_type, shipped_hash(ros_type)), name
        assert (pub["reliability"], pub["durability"]) == ("RELIABLE", "VOLATILE"), name
    # The bridge's announcement, as the gateway got it: its QoS and type hash
    # are what the gateway's writers took (the best-effort and the
    # transient-local readers did not set them).
    token = f"/@ros2_lv/MP/quadleg§{leg}§joint_states/sensor_msgs§msg§JointState/:1:0:0,1000:typehash={shipped_hash(TYPES['joint_states'])};"
    assert [t for t in announced if t.startswith("@/") and t.endswith(token)], announced
    # rclpy's own type supports for the two packages build_interfaces.py built
    # announce the hashes the bridge computed.
    for ros_type in ("quadleg_msgs/msg/LegMetrics", "tf2_msgs/msg/TFMessage"):
        assert got["own"][ros_type] == shipped_hash(ros_type), ros_type
    # Every joint state of the run, bit for bit (JSON keeps a double's repr).
    states = got["topics"][f"{root}/joint_states"]
    assert len(states) == len(records)
    joints = re.findall(r'<joint name="(\w+)" type="revolute"', (ROOT / "urdf/quadleg_leg.urdf").read_text())
    for (_, names, q, qd, tau), r in zip(states, records):
        assert names == joints
        assert q == list(r[5:8]) and qd == list(r[8:11]) and tau == list(r[20:23])
    # The metrics, decoded with the package built from ros2/quadleg_msgs, bit
    # for bit: every field the message shares with the telemetry record.
    metrics = got["topics"][f"{root}/metrics"]
    assert len(metrics) == len(records)
    for m, r in zip(metrics, records):
        t = as_record(r)
        for field, value in m.items():
            want = getattr(t, field)
            assert value == (list(want) if isinstance(want, tuple) else want), (field, t.tick)
    # The tf chain of every sample puts the foot where the foot topic says.
    tfs, feet = got["topics"]["/tf"], got["topics"][f"{root}/foot"]
    assert len(tfs) == len(feet) == len(records)
    for tf, foot in list(zip(tfs, feet))[::50]:
        p = foot_from_tf(as_tf(tf))
        assert abs(p - foot[2:5]).max() < 1e-12
    # A subscriber asking for transient local of a volatile publisher: no
    # connection and an incompatible-QoS event naming durability (ROS 2's docs,
    # "QoS compatibilities").
    assert got["mismatched"] == 0
    assert any("DURABILITY" in policy for policy in got["incompatible"]), got["incompatible"]
    # Two nodes that joined after the run, one after the other, got the URDF.
    assert got["urdf"] == [(ROOT / "urdf/quadleg_leg.urdf").read_text()] * 2
    assert b.proc.poll() is None


def gateway_subscribed(lab, keys, timeout=20.0):
    """Waits until the gateway has subscribed to each of `keys` on zenoh, which
    it does once it has discovered a DDS reader of the topic and its node, and
    says with a liveliness token (`@/<zid>/@ros2_lv/MS/<key with / as §>/…`).
    The reader seeing the gateway's writer is not enough: until then the
    gateway drops what comes."""
    wanted = {k.replace("/", "§") for k in keys}
    seen = set()
    with zenoh.open(zenoh_client_config(lab.endpoint)) as z:
        deadline = time.time() + timeout
        while time.time() < deadline:
            replies = z.liveliness().get("@/*/@ros2_lv/MS/**", timeout=1.0)
            seen = {str(r.ok.key_expr).split("/")[4] for r in replies if r.ok}
            if wanted <= seen:
                return
            time.sleep(0.1)
    raise AssertionError(f"the gateway subscribed to {sorted(seen)}, not all of {sorted(wanted)}")


def as_record(flat):
    """A flat telemetry record (test_bridge.Collector's) with its named fields,
    the 3-vectors as tuples (quadleg_ipc's TelemetryRecord)."""
    from quadleg_ipc import TelemetryRecord

    vectors = [tuple(flat[i:i + 3]) for i in range(5, 32, 3)]
    return TelemetryRecord(*flat[:5], *vectors, *flat[32:])


def as_tf(transforms):
    """ros2_node.py's [child, parent, t, q] lists as test_mcap.foot_from_tf reads a TFMessage."""
    from types import SimpleNamespace as N

    return N(transforms=[
        N(child_frame_id=c, header=N(frame_id=f), transform=N(translation=N(x=x, y=y, z=z), rotation=N(x=qx, y=qy, z=qz, w=qw)))
        for c, f, x, y, z, qx, qy, qz, qw in transforms
    ])


def test_the_dds_wire_takes_its_domain_from_the_gateway(bridge):
    with pytest.raises(AssertionError) as e:
        bridge("--ros2", "--ros2-wire", "ros2dds", "--domain", "3")
    assert "plugins.ros2dds.domain" in str(e.value)
