"""Two builds of quadleg-run against one real-time plant, interleaved, beside
cyclictest in the same run: how a change to the runner moved its timing.
Not a test, and not part of `cargo xtask bench`; run it by hand:

    python tests/python/bench_runner_builds.py BEFORE_BINARY [AFTER_BINARY]

AFTER_BINARY defaults to target/release/quadleg-run. Each build runs 1 leg and 4
legs for QUADLEG_RT_SECONDS (10 by default), twice, in the order before, after,
after, before, so that a drift of the machine hits both alike. The runner is on
CPU 0 with --spin-us 100, the plant on CPU 1, both SCHED_FIFO 80, as in
bench_realtime.py."""

import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import bench_realtime as rt  # noqa: E402
from conftest import RUN  # noqa: E402

SECONDS = int(os.environ.get("QUADLEG_RT_SECONDS", "10"))


def main():
    before = Path(sys.argv[1])
    after = Path(sys.argv[2]) if len(sys.argv) > 2 else RUN
    floor = rt.cyclictest(SECONDS)
    results = {("before", 1): [], ("before", 4): [], ("after", 1): [], ("after", 4): []}
    for name in ["before", "after", "after", "before"]:
        rt.RUN = before if name == "before" else after
        for legs in (1, 4):
            results[(name, legs)].append(rt.runner(legs, SECONDS, *rt.RECOMMENDED))
    print(f"\n{SECONDS} s per run at 1 kHz; cyclictest p50 {floor['p50']:.1f} µs, p99 {floor['p99']:.1f} µs\n")
    print("| build | legs | compute p50 (µs) | p99 | command latency p50 | p99 | wake-up p99 | misses |")
    print("|---|---|---|---|---|---|---|---|")
    for (name, legs), runs in results.items():
        for s in runs:
            c, l, w = s["compute_us"], s["command_latency_us"], s["wake_latency_us"]
            print(f"| {name} | {legs} | {c['p50']:.1f} | {c['p99']:.1f} | {l['p50']:.1f} | {l['p99']:.1f} "
                  f"| {w['p99']:.1f} | {s['misses']} |")


if __name__ == "__main__":
    main()
