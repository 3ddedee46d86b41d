"""Benchmark: the robustness map's throughput, beside the study's as the anchor,
all in one run: `quadleg study`, `quadleg map` (runs per second and peak memory),
and `quadleg.map` in-process and on a two-worker LocalCluster (runs per second and
the per-run overhead over the local map).

Run by `cargo xtask bench`; not a test. Usage: bench_map.py QUADLEG FMU"""

import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import quadleg

ROOT = Path(__file__).resolve().parents[2]
DASK_MAP = """
controllers = ["SMC", "TJ", "ATJ"]
mass_uncertainty = { from = 0.0, to = 0.5, count = 11 }
deviation_mm = { from = 0.0, to = 30.0, count = 11 }
directions = [[5.0, 1.0, -3.0]]
"""


def timed(cmd):
    """Wall seconds and peak resident memory (MiB) of a command, from GNU time."""
    start = time.perf_counter()
    out = subprocess.run(["/usr/bin/time", "-v", *cmd], capture_output=True, text=True, check=True)
    wall = time.perf_counter() - start
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", out.stderr).group(1))
    return wall, rss / 1024


def main(quadleg_bin, fmu):
    cores = os.cpu_count()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        wall, rss = timed([quadleg_bin, "study", "--quiet", "--out", str(tmp / "study")])
        print(f"anchor: quadleg study, 78 runs: {wall:.2f} s, {78 / wall:.0f} runs/s, peak {rss:.0f} MiB")
        wall, rss = timed([quadleg_bin, "map", "--quiet", "--out", str(tmp / "map")])
        grid = sum(1 for _ in open(tmp / "map" / "map.csv")) - 1
        extra = sum(int(l.rsplit(",", 1)[1]) for l in list(open(tmp / "map" / "boundary.csv"))[1:])
        local = wall / (grid + extra)
        print(
            f"quadleg map, default scenario: {grid} grid runs + {extra} bisection runs (+ nominal runs) in {wall:.1f} s, "
            f"{(grid + extra) / wall:.0f} runs/s, peak {rss:.0f} MiB"
        )
        scenario = tmp / "dask.toml"
        scenario.write_text(DASK_MAP)
        subprocess.run([quadleg_bin, "map", "--quiet", "--scenario", str(scenario), "--out", str(tmp / "small")], check=True)
        start = time.perf_counter()
        df = quadleg.map(scenario, fmu=fmu)
        wall = time.perf_counter() - start
        n = len(df)
        print(f"quadleg.map in one process (fmpy), {n} runs: {wall:.1f} s, {n / wall:.1f} runs/s")
        from distributed import Client, LocalCluster

        with LocalCluster(n_workers=cores, threads_per_worker=1, processes=True, host="127.0.0.1",
                          dashboard_address=None) as cluster, Client(cluster) as client:
            start = time.perf_counter()
            df = quadleg.map(scenario, client=client, fmu=fmu)
            wall = time.perf_counter() - start
        per_run = wall * cores / n
        print(
            f"quadleg.map on a LocalCluster of {cores} workers, {n} runs: {wall:.1f} s, {n / wall:.1f} runs/s; "
            f"{per_run * 1e3:.1f} ms of a core per run against {local * cores * 1e3:.1f} ms for quadleg map "
            f"(overhead {(per_run - local * cores) * 1e3:.1f} ms per run)"
        )


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
