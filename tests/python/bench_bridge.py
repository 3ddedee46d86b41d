"""Benchmarks of the telemetry bridge, run by `cargo xtask bench`; not a test.

1. Sustained rate to a Python eclipse-zenoh subscriber, and end-to-end latency from
   the publisher's iceoryx2 send to the Python callback, beside its anchor: a bare
   zenoh publisher (no iceoryx2, no bridge) to the same kind of subscriber.
2. Ten unpaced fmpy runs of the FMU in shm mode under `stress-ng --cpu 2`, each
   watched by a Python subscriber: samples lost, and each run's wall time.
3. The control loop's round-trip p99 at 1 kHz, without and with the bridge (and a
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
from conftest import FMU, PLANT_MODES, BridgeProcess, PlantProcess, ROOT, Slave, free_port, unique_leg, zenoh_client  # noqa: E402

SOURCE = Path(os.environ.get("QUADLEG_SOURCE", ROOT / "target/release/examples/telemetry_source"))
from quadleg_ipc import TELEMETRY_FORMAT as RECORD  # generated from the Rust struct


def pct(xs, p):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(p / 100 * (len(xs) - 1)))]


class Watch:
    """A Python subscriber that keeps each record's seq and its latency."""

    def __init__(self, session, leg):
        self.seqs, self.latency, self.lock = [], [], threading.Lock()
        self.sub = session.declare_subscriber(f"quadleg/{leg}/telemetry", self.on)

    def on(self, sample):
        now = time.monotonic()
        with self.lock:
            for r in RECORD.iter_unpack(sample.payload.to_bytes()):
                self.seqs.append(r[2])
                self.latency.append(now - r[4])

    def report(self, what, n, out):
        seqs, latency = self.seqs, self.latency
        gaps = sum(1 for a, b in zip(seqs, seqs[1:]) if b != a + 1)
        lost = n - len(set(seqs))
        print(
            f"{what} → received {len(seqs)}/{n} (lost {lost}, gaps {gaps}); "
            f"latency p50 {pct(latency, 50) * 1e6:.0f} µs, p99 {pct(latency, 99) * 1e6:.0f} µs, max {max(latency) * 1e6:.0f} µs  [{out.strip()}]"
        )


def rate_run(rate, seconds, *bridge_args):
    leg = unique_leg("bench")
    bridge = BridgeProcess(*bridge_args)
    with zenoh_client(bridge.port) as session:
        watch = Watch(session, leg)
        out = subprocess.run([str(SOURCE), "source", leg, str(rate), str(seconds)], capture_output=True, text=True, check=True).stdout
        time.sleep(0.5)
        watch.sub.undeclare()
    bridge.stop()
    args = " ".join(bridge_args) or "(defaults)"
    watch.report(f"bridge {args}: {rate:.0f} Hz for {seconds:.0f} s", int(rate * seconds), out)


def anchor_run(rate, seconds):
    """Bare zenoh, same rate and subscriber: the latency floor the bridge sits on."""
    leg, port = unique_leg("anchor"), free_port()
    source = subprocess.Popen([str(SOURCE), "zenoh", leg, str(port), str(rate), str(seconds)], stdout=subprocess.PIPE, text=True)
    assert source.stdout.readline().strip() == "ready"
    with zenoh_client(port) as session:
        watch = Watch(session, leg)
        out = source.stdout.read()
        source.wait()
        watch.sub.undeclare()
    watch.report(f"anchor, bare zenoh: {rate:.0f} Hz for {seconds:.0f} s", int(rate * seconds), out)


def unpaced_runs(runs=10):
    """The test's ten unpaced shm runs (test_bridge.py), with figures: the FMU at
    full speed, a Python subscriber per run, and stress-ng on both cores."""
    from fmpy import extract, read_model_description

    md, unzipped = read_model_description(str(FMU)), extract(str(FMU))
    legs = [unique_leg("fast") for _ in range(runs)]
    plant = PlantProcess(*legs)
    bridge = BridgeProcess()
    load = subprocess.Popen(["stress-ng", "--cpu", "2", "--quiet", "--timeout", "600s"])
    vr = {v.name: v.valueReference for v in md.modelVariables}
    total_lost, walls = 0, []
    with zenoh_client(bridge.port) as session:
        for i, leg in enumerate(legs):
            watch = Watch(session, leg)
            s = Slave(md, unzipped, name=f"fast{i}").instantiate()
            s.fmu.setupExperiment(startTime=0.0, stopTime=3.0)
            s.fmu.enterInitializationMode()
            s.fmu.setInteger([vr["plant"]], [PLANT_MODES["shm"]])
            s.fmu.setString([vr["leg"]], [leg])
            s.fmu.exitInitializationMode()
            started = time.perf_counter()
            for k in range(3000):
                s.fmu.doStep(k * 1e-3, 1e-3)
            walls.append(time.perf_counter() - started)
            s.close()
            deadline = time.monotonic() + 10
            while len(watch.seqs) < 3000 and time.monotonic() < deadline:
                time.sleep(0.01)
            watch.sub.undeclare()
            total_lost += 3000 - len(set(watch.seqs))
    load.send_signal(signal.SIGTERM)
    load.wait(timeout=10)
    bridge.stop()
    plant.stop()
    print(
        f"{runs} unpaced shm runs under stress-ng --cpu 2: lost {total_lost} of {runs * 3000} samples; "
        f"wall time per 3-s run {min(walls):.2f}–{max(walls):.2f} s (mean rate {3000 * runs / sum(walls):.0f} Hz)"
    )


def loop_run(leg, ticks):
    out = subprocess.run([str(SOURCE), "loop", leg, str(ticks)], capture_output=True, text=True, check=True).stdout
    p50, p99 = map(float, re.search(r"p50 ([\d.]+) us p99 ([\d.]+) us", out).groups())
    return p50, p99, out.strip()


def main():
    anchor_run(1000, 10)
    rate_run(1000, 10)
    rate_run(10000, 10)
    rate_run(25000, 4)
    rate_run(10000, 10, "--batch", "10")
    unpaced_runs()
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
