"""Benchmark of the real-time path, run by `cargo xtask bench`; not a test.

First, real time as deployed, measured as a user would (`python3
tests/python/bench_realtime.py deployed` runs only this): QUADLEG_RT_ROUNDS
rounds (5) of cyclictest for 3 s on both cores (one thread per core, the
runner's period and priority), then docs/deploy.md's 3-s run, then cyclictest
again; never at the same time. Where tracefs is writable, each round is traced
and every late wake-up and late period is given its cause (rt_trace.py).

Then, in one run, on this machine, idle and then with `stress-ng --cpu 2` beside it:

1. the floor: cyclictest at the runner's period, priority, CPU and duration;
2. quadleg-run with 1 leg and with 4 legs against quadleg-plant --real-time:
   wake-up latency, compute time, command latency and misses.

Before them, a short comparison of the runner's two ways to wait (absolute
deadline, arrival event), idle, 1 leg. Prints a table, writes every figure to
target/bench-realtime.json and the latency histograms to
docs/figures/realtime_latency.png.

QUADLEG_RT_SECONDS sets the duration of each measured run (60 by default)."""

import contextlib
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import rt_trace  # noqa: E402
from conftest import PLANT, ROOT, RUN, unique_leg  # noqa: E402

SECONDS = int(os.environ.get("QUADLEG_RT_SECONDS", "60"))
ROUNDS = int(os.environ.get("QUADLEG_RT_ROUNDS", "5"))
PRIORITY, RUNNER_CPU, PLANT_CPU = 80, 0, 1
DEADLINE_US = 500  # the plant's default, T/2 at 1 kHz
# The runner's real-time configuration besides priority and CPU: wake 100 µs early
# and spin for the state (the comparison below measures why).
RECOMMENDED = ["--spin-us", "100"]
OUT = ROOT / "target/bench-realtime.json"
FIGURE = ROOT / "docs/figures/realtime_latency.png"


def cyclictest(seconds, cpus=(RUNNER_CPU,)):
    """cyclictest at 1 kHz, SCHED_FIFO PRIORITY, one thread on each of `cpus`:
    per CPU, percentiles from its 1-µs histogram and the wake-ups later than the
    plant's deadline. One CPU gives its dict, several a list."""
    r = subprocess.run(
        ["cyclictest", "-m", "-q", "-p", str(PRIORITY), "-i", "1000", "-t", str(len(cpus)),
         "-a", ",".join(map(str, cpus)), "-D", f"{seconds}s", "-h", "20000"],
        capture_output=True, text=True, check=True,
    )
    hists = [{} for _ in cpus]
    for line in r.stdout.splitlines():
        cols = line.split()
        if len(cols) == len(cpus) + 1 and all(c.isdigit() for c in cols):
            for h, c in zip(hists, cols[1:]):
                h[int(cols[0])] = int(c)
    overflow = [int(x) for x in re.search(r"# Histogram Overflows:\s+(.*)", r.stdout).group(1).split()]
    mx = [int(x) for x in re.search(r"# Max Latencies:\s+(.*)", r.stdout).group(1).split()]
    out = []
    for hist, over, top in zip(hists, overflow, mx):
        n = sum(hist.values()) + over

        def pct(q, hist=hist, n=n, top=top):
            need, seen = q * n, 0
            for us in sorted(hist):
                seen += hist[us]
                if seen >= need:
                    return float(us)
            return float(top)

        late = sum(c for us, c in hist.items() if us > DEADLINE_US) + over
        out.append({"count": n, "p50": pct(0.5), "p99": pct(0.99), "p999": pct(0.999), "max": float(top),
                    "later_than_deadline": late, "histogram": sorted(hist.items())})
    return out[0] if len(cpus) == 1 else out


def runner(legs, seconds, *extra):
    names = [unique_leg(f"bench{i}") for i in range(legs)]
    plant_args = [str(PLANT), "--real-time", "--rt-priority", str(PRIORITY), "--cpu", str(PLANT_CPU)]
    for n in names:
        plant_args += ["--leg", n]
    plant = subprocess.Popen(plant_args, stderr=subprocess.PIPE, text=True)
    assert "serving" in plant.stderr.readline()
    stats = ROOT / f"target/bench-realtime-{os.getpid()}.json"
    cmd = [str(RUN), "--rt-priority", str(PRIORITY), "--cpu", str(RUNNER_CPU), "--duration", str(seconds),
           "--stats", str(stats), *extra]
    for n in names:
        cmd += ["--leg", n]
    r = subprocess.run(cmd, capture_output=True, text=True)
    plant.send_signal(signal.SIGTERM)
    plant_log = plant.communicate(timeout=10)[1]
    assert r.returncode == 0, r.stderr
    s = json.loads(stats.read_text())
    stats.unlink()
    s["plant_log"] = plant_log.strip().splitlines()
    return s


def deployed_round():
    """cyclictest on both cores, the run, cyclictest again; traced when allowed."""
    traced = rt_trace.available()
    with rt_trace.recording() if traced else contextlib.nullcontext() as trace:
        before = cyclictest(3, (RUNNER_CPU, PLANT_CPU))
        run = runner(1, 3, *RECOMMENDED)
        after = cyclictest(3, (RUNNER_CPU, PLANT_CPU))
    out = {"before": before, "run": run, "after": after}
    if traced:
        out["causes"] = rt_trace.explain(rt_trace.parse(trace.text),
                                         ["quadleg-run", "quadleg-plant", "cyclictest"])
    floor = (before[0]["p99"] + after[0]["p99"]) / 2
    late = sum(c["later_than_deadline"] for c in before + after) / 2
    out["ratio"] = run["wake_latency_us"]["p99"] / max(floor, 1.0)
    out["late_wakeups_per_run"] = late
    out["met"] = out["ratio"] <= 1.5 and run["misses"] <= late
    return out


def deployed():
    """The protocol of the module's first paragraph, ROUNDS times."""
    print(f"## Real time as deployed: {ROUNDS} rounds of cyclictest 3 s (CPUs {RUNNER_CPU},{PLANT_CPU}), "
          f"the run 3 s (1 leg, {' '.join(RECOMMENDED)}), cyclictest 3 s\n")
    print("| round | cyclictest before: p99 CPU 0 / 1, > 500 µs | the run: wake-up p99, max | misses | "
          "cyclictest after: p99 CPU 0 / 1, > 500 µs | p99 / cyclictest's | goals |")
    print("|---|---|---|---|---|---|---|")
    rounds = []
    for i in range(ROUNDS):
        r = deployed_round()
        rounds.append(r)
        b, a, w = r["before"], r["after"], r["run"]["wake_latency_us"]

        def cyc(c):
            return f"{c[0]['p99']:.0f} / {c[1]['p99']:.0f}, {c[0]['later_than_deadline'] + c[1]['later_than_deadline']}"
        print(f"| {i + 1} | {cyc(b)} | {w['p99']:.1f}, {w['max']:.0f} | {r['run']['misses']} | {cyc(a)} | "
              f"{r['ratio']:.2f} | {'met' if r['met'] else 'NOT met'} |")
    causes = {}
    for r in rounds:
        for thread, c in r.get("causes", {}).get("late", {}).items():
            for why, n in c.items():
                causes.setdefault(thread, {}).setdefault(why, 0)
                causes[thread][why] += n
    if causes:
        print("\nWake-ups later than 200 µs, by cause (every round):\n")
        for thread, c in causes.items():
            for why, n in sorted(c.items(), key=lambda x: -x[1]):
                print(f"- {thread}: {n}, {why}")
        print("\nPeriods whose command the runner finished after the deadline:\n")
        for i, r in enumerate(rounds):
            for p in r["causes"]["late_periods"]:
                print(f"- round {i + 1}, done {p['done_after_us']:.0f} µs after the period's start: {p['why']}")
        faults = [r["causes"]["user_page_faults"] for r in rounds]
        print(f"\nUser page faults inside the loops: {faults}")
    met = sum(r["met"] for r in rounds)
    misses = sum(r["run"]["misses"] for r in rounds)
    late = sum(r["late_wakeups_per_run"] for r in rounds)
    print(f"\nGoals met in {met} of {len(rounds)} rounds; {misses} misses in all, against {late:g} "
          "cyclictest wake-ups later than 500 µs in all (per round, the mean of before and after, both cores)")
    return rounds


def row(name, t):
    return f"| {name} | {t['p50']:.1f} | {t['p99']:.1f} | {t['p999']:.1f} | {t['max']:.1f} |"


def condition(label):
    print(f"\n## {label}: {SECONDS} s at 1 kHz, SCHED_FIFO {PRIORITY}, runner on CPU {RUNNER_CPU} ({' '.join(RECOMMENDED)}), plant on CPU {PLANT_CPU}\n")
    floor = cyclictest(SECONDS)
    one = runner(1, SECONDS, *RECOMMENDED)
    four = runner(4, SECONDS, *RECOMMENDED)
    print("| | p50 (µs) | p99 | p99.9 | max |\n|---|---|---|---|---|")
    print(row("cyclictest wake-up latency (the floor)", floor))
    for name, s in [("1 leg", one), ("4 legs", four)]:
        print(row(f"{name}: wake-up latency", s["wake_latency_us"]))
        print(row(f"{name}: compute (all legs' doSteps)", s["compute_us"]))
        print(row(f"{name}: command latency", s["command_latency_us"]))
    for name, s in [("1 leg", one), ("4 legs", four)]:
        ratio = s["wake_latency_us"]["p99"] / max(floor["p99"], 1.0)
        print(f"\n{name}: {s['ticks']} ticks, misses {s['misses']} (per leg {[l['misses'] for l in s['legs']]}), "
              f"late sends {s['late_sends']}; wake-up p99 / cyclictest p99 = {ratio:.2f} (target ≤ 1.5); "
              f"command latency p99 {s['command_latency_us']['p99']:.1f} µs (target ≤ 50)")
        print(f"  plant: {'; '.join(s['plant_log'])}")
    print(f"\ncyclictest: {floor['count']} wake-ups, {floor['later_than_deadline']} later than the {DEADLINE_US} µs deadline")
    return {"cyclictest": floor, "one_leg": one, "four_legs": four}


def plot(results):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
    for ax, (label, r) in zip(axes, results["conditions"].items()):
        cyc = r["cyclictest"]["histogram"]
        ax.step([us for us, _ in cyc], [c for _, c in cyc], where="post", label="cyclictest (floor)")
        for key, name in [("one_leg", "quadleg-run, 1 leg"), ("four_legs", "quadleg-run, 4 legs")]:
            h = r[key]["wake_latency_histogram_us"]
            # 5-µs buckets, scaled to counts per µs like cyclictest's 1-µs buckets.
            ax.step([us for us, _ in h], [c / 5 for _, c in h], where="post", label=name)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(1, 20000)
        ax.axvline(DEADLINE_US, color="grey", linestyle="--", linewidth=1, label="the plant's deadline")
        ax.set_title(f"wake-up latency, {label}")
        ax.set_xlabel("µs after the deadline")
        ax.grid(True, which="major", alpha=0.3)
    axes[0].set_ylabel("wake-ups per µs")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    FIGURE.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(FIGURE, dpi=100)


def main():
    for tool in ["cyclictest", "stress-ng"]:
        assert subprocess.run(["which", tool], capture_output=True).returncode == 0, f"{tool} is missing (apt-get install rt-tests stress-ng)"
    rounds = deployed()
    if sys.argv[1:] == ["deployed"]:
        OUT.write_text(json.dumps({"deployed": rounds}, indent=1))
        return
    print("## Waiting for the state: absolute deadline or arrival event (idle, 1 leg, 10 s each)\n")
    print("| wake | wake-up p50 | p99 | command latency p50 | p99 | misses |\n|---|---|---|---|---|---|")
    waits = {}
    for wake, extra in [("deadline", []), ("event", []), ("deadline, --spin-us 100", ["--spin-us", "100"])]:
        s = runner(1, 10, "--wake", wake.split(",")[0], *extra)
        waits[wake] = s
        w, c = s["wake_latency_us"], s["command_latency_us"]
        print(f"| {wake} | {w['p50']:.1f} | {w['p99']:.1f} | {c['p50']:.1f} | {c['p99']:.1f} | {s['misses']} |")
    results = {"seconds": SECONDS, "deployed": rounds, "waits": waits, "conditions": {}}
    results["conditions"]["idle"] = condition("idle")
    load = subprocess.Popen(["stress-ng", "--cpu", "2", "--quiet", "--timeout", f"{SECONDS * 4}s"])
    try:
        time.sleep(1)
        results["conditions"]["stress-ng --cpu 2"] = condition("with stress-ng --cpu 2")
    finally:
        load.send_signal(signal.SIGTERM)
        load.wait(timeout=10)
    OUT.write_text(json.dumps(results, indent=1))
    plot(results)
    print(f"\nwrote {OUT} and {FIGURE}")


if __name__ == "__main__":
    main()
