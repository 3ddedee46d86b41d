"""The ROS 2 view's latency, run by `cargo xtask bench`; not a test.

From the leg's publication on iceoryx2 (bridge/examples/telemetry_source at 1
kHz, each record's `t` CLOCK_MONOTONIC) through quadleg-bridge --ros2-wire
ros2dds, quadleg-dds-router (zenoh-plugin-ros2dds) and Fast DDS, to an rclpy
callback in the ROS 2 machine's network namespace; beside its anchor, a bare
rclpy → rclpy publish of the same message at the same rate on the same machine,
in the same run. Set up as test_ros2.py sets up its DDS test."""

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from conftest import BridgeProcess, unique_leg  # noqa: E402
from test_ros2 import build_interfaces, dds_machine, gateway_subscribed, ros_node  # noqa: E402
from bench_bridge import SOURCE, pct  # noqa: E402

SECONDS = float(os.environ.get("QUADLEG_ROS2_BENCH_SECONDS", "10"))


def summary(xs):
    us = [x * 1e6 for x in xs]
    return f"p50 {pct(us, 50):.0f} µs, p99 {pct(us, 99):.0f} µs, max {max(us):.0f} µs ({len(us)} samples)"


def run(work):
    """One run; the node's JSON: both streams' latencies, in seconds."""
    interfaces = build_interfaces(Path(work) / "interfaces")
    with dds_machine(work) as lab:
        leg = unique_leg("rosbench")
        out = Path(work) / "bench.json"
        bridge = BridgeProcess("--ros2", "--ros2-wire", "ros2dds", "--ros2-router", lab.endpoint)
        # The first samples may come before the bridge's publishers have matched.
        count = int(SECONDS * 1000) - 100
        node = ros_node(lab, interfaces, "bench", "--leg", leg, "--count", str(count), "--timeout", str(SECONDS + 30), "--out", out)
        try:
            node.expect("ready", 30)
            gateway_subscribed(lab, [f"quadleg/{leg}/metrics"])
            subprocess.run([str(SOURCE), "source", leg, "1000", str(SECONDS)], check=True, capture_output=True)
            node.expect("done", 60)
        finally:
            node.stop()
            bridge.stop()
        return json.loads(out.read_text())


def main():
    started = time.strftime("%Y-%m-%d %H:%M")
    with tempfile.TemporaryDirectory(prefix="quadleg-bench-ros2-") as work:
        got = run(work)
    print(f"ROS 2 view over Fast DDS, {started}, {SECONDS:.0f} s at 1 kHz (the gateway is a debug build):")
    print(f"  leg → iceoryx2 → bridge → zenoh → gateway → Fast DDS → rclpy: {summary(got['gateway'])}")
    print(f"  anchor, bare rclpy → rclpy (Fast DDS, one process):         {summary(got['bare'])}")


if __name__ == "__main__":
    main()
