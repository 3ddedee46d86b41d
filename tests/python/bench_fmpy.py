"""Benchmark: fmpy's full 3-s embedded run at 1-ms steps, with percentiles.

Run by `cargo xtask bench`; not a test. Prints one line per measurement."""

import statistics
import sys
import time

from fmpy import simulate_fmu


def percentile(xs, p):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(p / 100 * (len(xs) - 1))))]


def main(fmu, runs=20):
    for controller, code in [("SMC", 1), ("TJ", 2), ("ATJ", 3)]:
        times = []
        for _ in range(runs):
            start = time.perf_counter()
            simulate_fmu(fmu, stop_time=3, output_interval=0.001, start_values={"controller": code})
            times.append(time.perf_counter() - start)
        print(
            f"fmpy simulate_fmu 3 s @ 1 ms, {controller}: p50 {percentile(times, 50) * 1e3:.1f} ms, "
            f"p90 {percentile(times, 90) * 1e3:.1f} ms, min {min(times) * 1e3:.1f} ms, "
            f"mean {statistics.mean(times) * 1e3:.1f} ms over {runs} runs "
            f"({percentile(times, 50) / 3000 * 1e6:.1f} µs per step)"
        )


if __name__ == "__main__":
    main(sys.argv[1])
