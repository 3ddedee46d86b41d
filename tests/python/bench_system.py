"""Benchmark: one 3-s run of QuadLegSystem.ssp in libcosimpy beside its anchor,
the single controller FMU with its embedded plant under fmpy, in the same run.
fmpy's SSP master cannot run the nominal system (it diverges in its third step;
see docs/fmu.md), so it is timed for its TJ run, which completes.

Run by `cargo xtask bench`; not a test. Prints one line per measurement."""

import sys
import time
from pathlib import Path

from fmpy import simulate_fmu
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

sys.path.insert(0, str(Path(__file__).parent))
from bench_fmpy import percentile  # noqa: E402
from test_fmu_system import fmpy_ssp  # noqa: E402

MS = 1_000_000


def libcosim(ssp):
    ex = CosimExecution.from_ssp_file(ssp)
    assert ex.simulate_until(target_time=3000 * MS)


def line(name, times):
    p50 = percentile(times, 50)
    print(
        f"{name}: p50 {p50 * 1e3:.1f} ms, p90 {percentile(times, 90) * 1e3:.1f} ms, "
        f"min {min(times) * 1e3:.1f} ms over {len(times)} runs ({p50 / 3000 * 1e6:.1f} µs per step)"
    )


def main(fmu, runs=20):
    log_output_level(CosimLogLevel.ERROR)
    ssp = str(Path(fmu).parent / "QuadLegSystem.ssp")
    cases = [
        ("anchor: fmpy simulate_fmu, controller FMU, embedded plant, ATJ", lambda: simulate_fmu(fmu, stop_time=3, output_interval=0.001)),
        ("libcosimpy QuadLegSystem.ssp (controller + plant FMU), ATJ", lambda: libcosim(ssp)),
        ("fmpy simulate_ssp QuadLegSystem.ssp, TJ", lambda: fmpy_ssp(ssp, 3000, controller="TJ")),
    ]
    times = {name: [] for name, _ in cases}
    # Interleaved, so that a noisy moment of the VM falls on every case alike.
    for _ in range(runs):
        for name, run in cases:
            start = time.perf_counter()
            run()
            times[name].append(time.perf_counter() - start)
    for name, _ in cases:
        line(name, times[name])


if __name__ == "__main__":
    main(sys.argv[1])
