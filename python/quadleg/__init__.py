"""Robustness maps of the quadleg controllers through the QuadLegController FMU
(docs/map.md). `quadleg.map(scenario)` runs the grid in this process; with
`client=distributed.Client("tcp://host:8786")` it runs on a Dask cluster. Either
way it returns the table that `quadleg map` writes, bit for bit."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, Callable

import numpy as np
import pandas as pd

from . import fmu_runner
from .model import Model
from .scenario import Point, Scenario, ScenarioError
from .scenario import load as _load
from .table import read_csv, write as write_table

if TYPE_CHECKING:
    import distributed

__all__ = ["map", "load_scenario", "find_fmu", "fmu_path", "Scenario", "Point", "ScenarioError", "read_csv", "write_table"]


def fmu_path(fmi: int = 2) -> Path:
    """The controller FMU this wheel carries: FMI 2.0 (`fmi=2`) or 3.0 (`fmi=3`),
    each with its x86_64-linux, aarch64-linux and x86_64-windows binaries.
    FileNotFoundError when the package was installed from a source tree, which
    carries none (`cargo xtask dist` builds the wheel that does)."""
    if fmi not in (2, 3):
        raise ValueError(f"fmi = {fmi!r}: the FMU is packaged for FMI 2 and 3")
    path = Path(__file__).resolve().parent / "fmu" / f"fmi{fmi}" / "QuadLegController.fmu"
    if not path.is_file():
        raise FileNotFoundError(f"{path}: this installation carries no FMU (installed from a source tree, not the release's wheel)")
    return path


def find_fmu(fmu: "str | os.PathLike[str] | None" = None) -> Path:
    """The controller FMU, FMI 2.0: `fmu`, else $QUADLEG_FMU, else the one this
    wheel carries (`fmu_path()`), else the repository's
    `target/fmu/QuadLegController.fmu` (written by `cargo xtask fmu`), looked for
    under the working directory, then beside an editable install's source."""
    if fmu or os.environ.get("QUADLEG_FMU"):
        path = Path(fmu or os.environ["QUADLEG_FMU"])
        if not path.is_file():
            raise FileNotFoundError(f"{path}: no such FMU")
        return path
    looked = [Path(__file__).resolve().parent / "fmu/fmi2/QuadLegController.fmu"]
    looked += [Path(d) / "target/fmu/QuadLegController.fmu" for d in (Path.cwd(), Path(__file__).resolve().parents[2])]
    for path in looked:
        if path.is_file():
            return path
    raise FileNotFoundError(
        "no controller FMU: pass fmu=PATH, set QUADLEG_FMU, install the release's wheel (which carries it) "
        f"or run `cargo xtask fmu` in the repository; looked in {', '.join(str(p) for p in looked)}"
    )


def load_scenario(scenario: "str | os.PathLike[str] | dict | Scenario", fmu: "str | os.PathLike[str] | None" = None) -> Scenario:
    """The Scenario of a TOML file's path or a parsed dict, checked against the FMU."""
    return _load(scenario, Model.read(find_fmu(fmu)))


def map(
    scenario: "str | os.PathLike[str] | dict | Scenario",
    client: "distributed.Client | None" = None,
    fmu: "str | os.PathLike[str] | None" = None,
    chunk_size: "int | None" = None,
    on_chunk: "Callable[[int, pd.DataFrame], None] | None" = None,
) -> pd.DataFrame:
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
