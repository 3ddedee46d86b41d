"""Benchmarks of the telemetry bridge, run by `cargo xtask bench`; not a test.

1. Sustained rate to a Python eclipse-zenoh subscriber, and end-to-end latency from
   the publisher's iceoryx2 send to the Python callback.
2. The control loop's round-trip p99 at 1 kHz, without and with the bridge (and a
   Python subscriber) running, in one run."""

import os
import re
import signal
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from conftest import BridgeProcess, PlantProcess, ROOT, unique_leg, zenoh_client  # noqa: E402

SOURCE = Path(os.environ.get("QUADLEG_SOURCE", ROOT / "target/release/examples/telemetry_source"))
from quadleg_ipc import TELEMETRY_FORMAT as RECORD  # generated from the Rust struct


def pct(xs, p):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(p / 100 * (len(xs) - 1)))]


def rate_run(rate, seconds, *bridge_args):
    leg = unique_leg("bench")
    bridge = BridgeProcess(*bridge_args)
    seqs, latency, lock = [], [], threading.Lock()

    def on(sample):
        now = time.monotonic()
        with lock:
            for r in RECORD.iter_unpack(sample.payload.to_bytes()):
                seqs.append(r[2])
                latency.append(now - r[4])

    with zenoh_client(bridge.port) as session:
        sub = session.declare_subscriber(f"quadleg/{leg}/telemetry", on)
        out = subprocess.run([str(SOURCE), "source", leg, str(rate), str(seconds)], capture_output=True, text=True, check=True).stdout
        time.sleep(0.5)
        sub.undeclare()
    bridge.stop()
    n = int(rate * seconds)
    gaps = sum(1 for a, b in zip(seqs, seqs[1:]) if b != a + 1)
    lost = n - len(set(seqs))
    args = " ".join(bridge_args) or "(defaults)"
    print(
        f"bridge {args}: {rate:.0f} Hz for {seconds:.0f} s → received {len(seqs)}/{n} (lost {lost}, gaps {gaps}); "
        f"latency p50 {pct(latency, 50) * 1e6:.0f} µs, p99 {pct(latency, 99) * 1e6:.0f} µs, max {max(latency) * 1e6:.0f} µs  [{out.strip()}]"
    )


def loop_run(leg, ticks):
    out = subprocess.run([str(SOURCE), "loop", leg, str(ticks)], capture_output=True, text=True, check=True).stdout
    p50, p99 = map(float, re.search(r"p50 ([\d.]+) us p99 ([\d.]+) us", out).groups())
    return p50, p99, out.strip()


def main():
    rate_run(1000, 10)
    rate_run(10000, 10)
    rate_run(25000, 4)
    rate_run(10000, 10, "--batch", "10")
    leg = unique_leg("loop")
    plant = PlantProcess(leg)
    without = loop_run(leg, 10000)
    bridge = BridgeProcess()
    seen = []
    with zenoh_client(bridge.port) as session:
        sub = session.declare_subscriber(f"quadleg/{leg}/telemetry", lambda s: seen.append(1))
        with_bridge = loop_run(leg, 10000)
        sub.undeclare()
    bridge.stop()
    plant.stop()
    print(f"control loop without bridge: {without[2]}")
    print(f"control loop with bridge and a Python subscriber ({len(seen)} messages seen): {with_bridge[2]}")
    print(f"p99 ratio with/without bridge: {with_bridge[1] / without[1]:.2f} (target ≤ 1.2); p50 ratio {with_bridge[0] / without[0]:.2f}")


if __name__ == "__main__":
    main()
