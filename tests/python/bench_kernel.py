"""Benchmark: the batched kernel beside its anchor, commit 4bc3941 (before the
portable math and the batch), built in a worktree of its own, all in one run
and interleaved so that the VM's drift hits both alike:

- `quadleg map` on the default scenario: the anchor, batched, and `--kernel scalar`;
- the whole `quadleg study` command;
- the FMU's 3-s embedded run as one doStep(0, 3), per controller, through fmpy.

Run by `cargo xtask bench` (which builds the anchor); not a test.
Usage: bench_kernel.py QUADLEG FMU ANCHOR_QUADLEG ANCHOR_FMU"""

import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def wall(cmd):
    start = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    return time.perf_counter() - start


def map_runs(out):
    grid = sum(1 for _ in open(out / "map.csv")) - 1
    extra = sum(int(line.rsplit(",", 1)[1]) for line in list(open(out / "boundary.csv"))[1:])
    return grid + extra


def one_do_step(fmu, code, repeats):
    """Median seconds of instantiate … doStep(0, 3) … terminate, after a warm-up."""
    md = read_model_description(fmu)
    unzipped = extract(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    times = []
    try:
        for k in range(repeats + 1):
            slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                              modelIdentifier=md.coSimulation.modelIdentifier, instanceName=f"b{k}")
            slave.instantiate()
            slave.setupExperiment(startTime=0.0, stopTime=3.0)
            slave.enterInitializationMode()
            slave.setInteger([vr["controller"]], [code])
            slave.exitInitializationMode()
            start = time.perf_counter()
            slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=3.0)
            if k:
                times.append(time.perf_counter() - start)
            slave.terminate()
            slave.freeInstance()
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)
    return statistics.median(times)


def main(quadleg, fmu, anchor, anchor_fmu, repeats=3):
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        maps = {"anchor 4bc3941": [], "batched": [], "scalar": []}
        runs = {}
        for r in range(repeats):
            for name, cmd in [
                ("anchor 4bc3941", [anchor, "map", "--quiet"]),
                ("batched", [quadleg, "map", "--quiet", "--study", tmp / "none"]),
                ("scalar", [quadleg, "map", "--quiet", "--kernel", "scalar", "--study", tmp / "none"]),
            ]:
                out = tmp / f"{name.split()[0]}{r}"
                maps[name].append(wall([*map(str, cmd), "--out", str(out)]))
                runs[name] = map_runs(out)
        base = statistics.median(maps["anchor 4bc3941"])
        print("| `quadleg map`, default scenario | runs | each of the runs (s) | median | runs/s | × the anchor |")
        print("|---|---|---|---|---|---|")
        for name, walls in maps.items():
            m = statistics.median(walls)
            print(f"| {name} | {runs[name]} | {' / '.join(f'{w:.1f}' for w in walls)} | {m:.2f} s "
                  f"| {runs[name] / m:.0f} | {base / m:.2f} |")
        study = {"anchor 4bc3941": [], "now": []}
        for r in range(5):
            for name, binary in [("anchor 4bc3941", anchor), ("now", quadleg)]:
                out = tmp / f"study-{name.split()[0]}{r}"
                study[name].append(wall([str(binary), "study", "--quiet", "--out", str(out)]))
        print("\n| the whole `quadleg study` command | median of 5 | each |")
        print("|---|---|---|")
        for name, walls in study.items():
            print(f"| {name} | {statistics.median(walls):.3f} s | {' / '.join(f'{w:.2f}' for w in walls)} |")
        print("\n| the FMU's 3-s run, one doStep | anchor 4bc3941 | now | × |")
        print("|---|---|---|---|")
        for controller, code in [("SMC", 1), ("TJ", 2), ("ATJ", 3)]:
            old = one_do_step(anchor_fmu, code, 15)
            new = one_do_step(fmu, code, 15)
            print(f"| {controller} | {old * 1e3:.2f} ms | {new * 1e3:.2f} ms | {old / new:.2f} |")


if __name__ == "__main__":
    main(*sys.argv[1:5])
