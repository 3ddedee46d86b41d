"""How long each platform's binary takes to run the nominal run here: the FMI
host (`quadleg-fmi-host run DIR ATJ`, 3000 steps, every output read) natively,
under qemu-aarch64 and under Wine, interleaved so that a noisy moment of the VM
falls on all alike. The anchor is the native run in the same loop.

    python tests/python/bench_platforms.py   # with QUADLEG_PLATFORMS from cargo xtask bench
"""

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
RUNS = 10


def main():
    platforms = json.loads(os.environ["QUADLEG_PLATFORMS"])["hosts"]
    fmu = Path(os.environ.get("QUADLEG_FMU", ROOT / "target/fmu/QuadLegController.fmu"))
    with tempfile.TemporaryDirectory() as d:
        zipfile.ZipFile(fmu).extractall(d)
        times = {name: [] for name in platforms}
        for _ in range(RUNS):
            for name, h in platforms.items():
                path = f"Z:{d}" if name == "x86_64-windows" else d
                argv = h["runner"] + [h["host"], "run", path, "ATJ"]
                start = time.perf_counter()
                subprocess.run(argv, check=True, capture_output=True, env={**os.environ, **h["env"]})
                times[name].append(time.perf_counter() - start)
    anchor = statistics.median(times["x86_64-linux"])
    print(f"{'platform':<16} {'p50 ms':>8} {'min ms':>8} {'x native':>9}")
    for name, t in times.items():
        p50 = statistics.median(t)
        print(f"{name:<16} {p50 * 1e3:8.1f} {min(t) * 1e3:8.1f} {p50 / anchor:9.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
