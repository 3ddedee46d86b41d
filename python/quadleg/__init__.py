"""Robustness maps of the quadleg controllers through the QuadLegController FMU
(docs/map.md). `quadleg.map(scenario)` runs the grid in this process; with
`client=distributed.Client("tcp://host:8786")` it runs on a Dask cluster. Either
way it returns the table that `quadleg map` writes, bit for bit."""

import math
import os
from pathlib import Path

import numpy as np
import pandas as pd

from . import fmu_runner
from .model import Model
from .scenario import Point, Scenario, ScenarioError
from .scenario import load as _load
from .table import read_csv, write as write_table

__all__ = ["map", "load_scenario", "find_fmu", "Scenario", "Point", "ScenarioError", "read_csv", "write_table"]


def find_fmu(fmu=None):
    """The controller FMU: `fmu`, else $QUADLEG_FMU, else the repository's
    `target/fmu/QuadLegController.fmu` (written by `cargo xtask fmu`), looked for
    under the working directory, then beside an editable install's source."""
    found = (Path(d) / "target/fmu/QuadLegController.fmu" for d in (Path.cwd(), Path(__file__).resolve().parents[2]))
    path = Path(fmu or os.environ.get("QUADLEG_FMU") or next((p for p in found if p.is_file()), "target/fmu/QuadLegController.fmu"))
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such FMU; pass fmu=PATH, set QUADLEG_FMU, or run `cargo xtask fmu` in the repository")
    return path


def load_scenario(scenario, fmu=None):
    """The Scenario of a TOML file's path or a parsed dict, checked against the FMU."""
    return _load(scenario, Model.read(find_fmu(fmu)))


def map(scenario, client=None, fmu=None, chunk_size=None, on_chunk=None):
    """The map's table, one row per grid point in index order.

    `scenario`: a TOML path, a parsed dict or a Scenario. `client`: a
    distributed.Client, or None to run here. `chunk_size`: points per task, by
    default about four tasks per worker thread. `on_chunk(number, frame)` is
    called on the caller's side as each chunk's rows arrive."""
    path = find_fmu(fmu)
    if not isinstance(scenario, Scenario):
        scenario = _load(scenario, Model.read(path))
    n = len(scenario)
    if chunk_size is None:
        threads = sum(client.nthreads().values()) if client else 1
        chunk_size = math.ceil(n / (4 * max(1, threads)))
    if not isinstance(chunk_size, int) or chunk_size < 1:
        raise ValueError(f"chunk_size = {chunk_size!r}: must be a whole number of at least 1")
    ranges = [(a, min(a + chunk_size, n)) for a in range(0, n, chunk_size)]
    data = path.read_bytes()
    if client is None:
        sha, frames = fmu_runner.sha256(data), {}
        for i, (a, b) in enumerate(ranges):
            frames[i] = fmu_runner.run_chunk(sha, path, scenario, a, b)
            if on_chunk:
                on_chunk(i, frames[i])
    else:
        from . import dask_map

        frames = dask_map.run(client, scenario, data, ranges, on_chunk)
    df = pd.concat([frames[i] for i in range(len(ranges))], ignore_index=True)
    # A chunk rerun after its worker died must not show up twice, nor one go missing.
    if not np.array_equal(df["index"].to_numpy(), np.arange(n)):
        raise RuntimeError(f"the map's rows are not the grid's {n} points, each once")
    return df
