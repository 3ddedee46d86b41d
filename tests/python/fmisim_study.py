"""The controller FMU under rust-fmi's fmi-sim, a third independent master,
against the study: each controller's final RMSE and energy, bit for bit.

Run by `cargo xtask fmi-sim FMU` (not by `cargo xtask test`: see
xtask/src/fmi_sim.rs for why). Exits 1 on any difference."""

import csv
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from conftest import CODES, study_run


def fmi_sim(binary, fmu, out, code):
    env = {**os.environ, "RUST_LOG": "warn", "RUST_BACKTRACE": "0"}
    # fmi-sim prints a line per row to stdout; the results go to the CSV.
    subprocess.run(
        [binary, "--model", fmu, "-o", out, "co-simulation", "--init-values", f"controller={code}"],
        check=True, env=env, stdout=subprocess.DEVNULL,
    )
    with open(out) as f:
        rows = list(csv.DictReader(f))
    return len(rows), {k: float(rows[-1][k]) for k in ("time", "rmse_norm", "energy")}


def main(binary, fmu, quadleg):
    work = Path(tempfile.mkdtemp(prefix="quadleg-fmisim-"))
    subprocess.run([quadleg, "study", "--quiet", "--out", str(work / "study")], check=True)
    summary = json.loads((work / "study" / "summary.json").read_text())
    failed = False
    for name, code in CODES.items():
        rows, last = fmi_sim(binary, fmu, str(work / f"{name}.csv"), code)
        ref = study_run(summary, name)
        same = last["rmse_norm"] == ref["rmse_norm"] and last["energy"] == ref["energy"]
        failed |= not same or rows != 3001 or last["time"] != 3.0
        print(f"fmi-sim {name}: {rows} rows to t = {last['time']!r}; rmse_norm {last['rmse_norm']!r} "
              f"(study {ref['rmse_norm']!r}), energy {last['energy']!r} (study {ref['energy']!r}): "
              f"{'bit for bit' if same else 'DIFFERENT'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
