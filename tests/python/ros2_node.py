"""A real ROS 2 node for tests/python/test_ros2.py: rclpy on Fast DDS (ROS 2
Kilted's PyPI wheels), run inside the test's network namespace so that its DDS
traffic stays there. It needs RMW_IMPLEMENTATION=rmw_fastrtps_cpp and, for
tf2_msgs and quadleg_msgs, which no wheel ships, the packages that
ros2/build_interfaces.py built (PYTHONPATH and LD_LIBRARY_PATH).

`listen --leg LEG --count N --out FILE`:
- subscribes to the leg's four topics and /tf with ROS 2's default QoS (a
  deeper queue of its own, so a slow callback loses nothing), and to the joint
  states once more with TRANSIENT_LOCAL durability, which a volatile publisher
  cannot serve: ROS 2 documents that such a pair does not connect and that
  both sides get an incompatible-QoS event;
- says `ready` on stdout once every topic has its publisher;
- publishes LegMetrics and TFMessage itself, to read the type hashes its own
  type supports announce;
- after N joint states (or --timeout), subscribes to /robot_description as a
  node that joins late would (transient local, depth 1), waits for the URDF,
  then again as a second late node, and writes what it got to FILE as JSON.

`bench --leg LEG --count N --out FILE`: the latency of the leg's metrics from
their publication on iceoryx2 (their `t`, CLOCK_MONOTONIC) to this node's
callback, beside a bare rclpy publisher of this node's at the same 1 kHz, in
the same run."""

import argparse
import json
import threading
import time

import rclpy
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.event_handler import SubscriptionEventCallbacks

from geometry_msgs.msg import PointStamped
from quadleg_msgs.msg import LegMetrics
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage


def say(word):
    print(word, flush=True)


# ROS 2's default (reliable, volatile), with a deeper queue of the node's own.
DEFAULT = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
# What a subscriber that wants every sample asks for: keep all. With keep last,
# a Python callback that falls 1000 messages behind (a busy machine, 5 topics
# at 1 kHz) loses the oldest in its own queue.
EVERY = QoSProfile(
    history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE
)
# As a late-joining node asks for the robot description.
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


def topics(leg):
    root = f"/quadleg/{leg}"
    return {
        f"{root}/joint_states": JointState,
        f"{root}/foot": PointStamped,
        f"{root}/foot_desired": PointStamped,
        f"{root}/metrics": LegMetrics,
        "/tf": TFMessage,
    }


def plain(value):
    """A field as JSON takes it: fixed-size arrays come as numpy arrays."""
    return value.tolist() if hasattr(value, "tolist") else value


def stamp_ns(header):
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


def transform(t):
    tr, r = t.transform.translation, t.transform.rotation
    return [t.child_frame_id, t.header.frame_id, tr.x, tr.y, tr.z, r.x, r.y, r.z, r.w]


def as_json(m):
    if isinstance(m, JointState):
        return [stamp_ns(m.header), list(m.name), list(m.position), list(m.velocity), list(m.effort)]
    if isinstance(m, PointStamped):
        return [stamp_ns(m.header), m.header.frame_id, m.point.x, m.point.y, m.point.z]
    if isinstance(m, TFMessage):
        return [transform(t) for t in m.transforms]
    return {f: plain(getattr(m, f)) for f in m.get_fields_and_field_types() if f != "header"}


def spin_until(node, done, timeout):
    deadline = time.monotonic() + timeout
    while not done() and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
    return done()


def listen(a):
    node = Node("quadleg_test_listener")
    got = {name: [] for name in topics(a.leg)}
    leg_topics = topics(a.leg)
    joint_states = f"/quadleg/{a.leg}/joint_states"

    # The callbacks only keep the messages; they are read after the run.
    subs = [node.create_subscription(ty, name, got[name].append, EVERY) for name, ty in leg_topics.items()]
    incompatible, mismatched = [], []
    events = SubscriptionEventCallbacks(incompatible_qos=lambda e: incompatible.append(e.last_policy_kind.name))
    node.create_subscription(
        JointState, joint_states, lambda m: mismatched.append(1), LATCHED, event_callbacks=events
    )
    # A reader that asks only for best effort: had the gateway made its writer
    # from this reader's QoS rather than from the bridge's announcement, the
    # graph would show a best-effort publisher.
    best_effort = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT, durability=DurabilityPolicy.VOLATILE)
    node.create_subscription(PointStamped, f"/quadleg/{a.leg}/foot", lambda m: None, best_effort)
    if not spin_until(node, lambda: all(s.get_publisher_count() > 0 for s in subs), a.timeout):
        names = [s.topic_name for s in subs if s.get_publisher_count() == 0]
        raise SystemExit(f"no publisher of {names} within {a.timeout} s")
    say("ready")
    spin_until(node, lambda: len(got[joint_states]) >= a.count, a.timeout)
    # Whatever is still on its way.
    spin_until(node, lambda: False, 0.5)
    # The types and hashes the DDS graph gives each topic's publishers.
    graph = {}
    for name in leg_topics:
        graph[name] = [
            {"type": i.topic_type, "hash": str(i.topic_type_hash), "durability": i.qos_profile.durability.name,
             "reliability": i.qos_profile.reliability.name}
            for i in node.get_publishers_info_by_topic(name)
        ]
    listed = dict(node.get_topic_names_and_types())
    # The hashes rclpy's own type supports give, built from the same .msg files.
    own = {}
    for ty in (LegMetrics, TFMessage):
        topic = f"/quadleg_test/own/{ty.__name__}"
        node.create_publisher(ty, topic, 1)
        [info] = node.get_publishers_info_by_topic(topic)
        own[info.topic_type] = str(info.topic_type_hash)
    # A node that joins late gets the URDF.
    late = Node("quadleg_test_late")
    urdf = []
    late.create_subscription(String, "/robot_description", lambda m: urdf.append(m.data), LATCHED)
    spin_until(late, lambda: bool(urdf), 10.0)
    # And a second one: the gateway's transient-local writer kept it.
    later = Node("quadleg_test_later")
    later.create_subscription(String, "/robot_description", lambda m: urdf.append(m.data), LATCHED)
    spin_until(later, lambda: len(urdf) > 1, 10.0)
    result = {
        "topics": {name: [as_json(m) for m in ms] for name, ms in got.items()},
        "graph": graph,
        "listed": listed,
        "own": own,
        "incompatible": incompatible,
        "mismatched": len(mismatched),
        "urdf": urdf,
    }
    with open(a.out, "w") as f:
        json.dump(result, f)
    say("done")


def bench(a):
    """Two streams at once, each a LegMetrics whose `t` is CLOCK_MONOTONIC at
    its publication: the leg's, from bridge/examples/telemetry_source through
    iceoryx2, the bridge and the gateway; and a bare rclpy publisher of this
    process's, the anchor. Each callback keeps now − t."""
    node = Node("quadleg_bench_listener")
    talker = Node("quadleg_bench_talker")
    gateway, bare = [], []
    # CLOCK_MONOTONIC is the machine's: the network namespace does not change it.
    node.create_subscription(LegMetrics, f"/quadleg/{a.leg}/metrics", lambda m: gateway.append(time.monotonic() - m.t), DEFAULT)
    node.create_subscription(LegMetrics, "/quadleg_bench/bare", lambda m: bare.append(time.monotonic() - m.t), DEFAULT)
    pub = talker.create_publisher(LegMetrics, "/quadleg_bench/bare", DEFAULT)
    executor = rclpy.executors.SingleThreadedExecutor()
    executor.add_node(node)
    executor.add_node(talker)
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            executor.spin_once(timeout_sec=0.05)

    spinner = threading.Thread(target=spin)
    spinner.start()
    deadline = time.monotonic() + 10.0
    while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
        time.sleep(0.05)
    say("ready")
    deadline = time.monotonic() + a.timeout
    msg = LegMetrics()
    due = time.monotonic()
    while time.monotonic() < deadline and len(gateway) < a.count:
        # 1 kHz, as the leg publishes.
        due += 0.001
        time.sleep(max(0.0, due - time.monotonic()))
        msg.t = time.monotonic()
        pub.publish(msg)
    stop.set()
    spinner.join()
    with open(a.out, "w") as f:
        json.dump({"gateway": gateway, "bare": bare}, f)
    say("done")


def main():
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="cmd", required=True)
    for name in ("listen", "bench"):
        s = sub.add_parser(name)
        s.add_argument("--leg", required=True)
        s.add_argument("--count", type=int, default=3000)
        s.add_argument("--timeout", type=float, default=30.0)
        s.add_argument("--out", required=True)
    a = p.parse_args()
    rclpy.init()
    try:
        {"listen": listen, "bench": bench}[a.cmd](a)
    finally:
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
