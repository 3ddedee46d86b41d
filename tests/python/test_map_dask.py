"""The Python package's robustness map (quadleg.map, docs/map.md) against
`quadleg map`: the same grid, refused for the same reasons, and the same table bit
for bit, in this process and on a Dask cluster, also one that loses a worker
mid-map."""

import json
import math
import os
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import FMU, QUADLEG, ROOT

import quadleg

# An integer axis, and a vector, a vector given one number and an element held fixed.
SMALL = {
    "controllers": ["SMC", "TJ", "ATJ"],
    "mass_uncertainty": {"from": 0.0, "to": 0.3, "count": 4},
    "deviation_mm": {"from": 0.0, "to": 20.0, "count": 3},
    "directions": [[5.0, 1.0, -3.0]],
    "params": {"io_delay": [0, 1]},
    "fixed": {"atj.Kp_init": [700.0, 650.0, 600.0], "smc.eta": 12.0, "tj.Kd[2]": 8.0},
}
# 500 mm along -x puts the foot out of the leg's reach before the run starts; a
# gain of 1e12 blows the dynamics up in the first ticks; SMC ignores that gain.
FAILING = {
    "controllers": ["SMC", "TJ"],
    "mass_uncertainty": [0.0, 0.2],
    "deviation_mm": [0.0, 500.0],
    "directions": [[-1.0, 0.0, 0.0]],
    "params": {"tj.Kp": [700.0, 1e12]},
}
# Every way to name an axis and a parameter, with sums that do not come out even.
GRID = {
    "controllers": ["ATJ", "smc"],
    "mass_uncertainty": {"from": -0.3, "to": 0.7, "count": 7},
    "deviation_mm": {"values": [0.1, 3, 29.6]},
    "directions": [[5.0, 1.0, -3.0], [0.1, 0.2, 0.3], [0.0, 0.0, -1.0]],
    "params": {"atj.omega_n": [50.0, 100.0], "tj.Kp": {"from": 600.0, "to": 900.0, "count": 3}, "io_delay": [0, 1], "tj.Kd[2]": [7.0]},
    "fixed": {"control_period": 0.002, "atj.Kp_init": [700.0, 650.0, 600.0], "smc.eta": 12.0, "smc.lambda[3]": 9.0},
    "boundary": {"factor": 3.0, "resolution": 0.01, "nominal_deviation_mm": [10.0, 2.0, -6.0]},
}


def toml(value):
    """`value` as a TOML value: tables inline, floats as their shortest digits."""
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{json.dumps(k)} = {toml(v)}" for k, v in value.items()) + " }"
    if isinstance(value, list):
        return "[" + ", ".join(map(toml, value)) + "]"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float) and not math.isfinite(value):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    return json.dumps(value) if isinstance(value, str) else repr(value)


def scenario_file(tmp_path, spec, name="map.toml"):
    path = tmp_path / name
    path.write_text("".join(f"{json.dumps(k)} = {toml(v)}\n" for k, v in spec.items()))
    return path


def rust(*args):
    assert QUADLEG.is_file(), f"{QUADLEG} is missing: run `cargo build --release -p quadleg-study`"
    return subprocess.run([str(QUADLEG), "map", *map(str, args)], capture_output=True, text=True, timeout=600)


def rust_map(tmp_path, spec):
    """`quadleg map`'s table of `spec`, from its map.parquet and from its map.csv."""
    out = tmp_path / "rust"
    done = rust("--scenario", scenario_file(tmp_path, spec), "--out", out, "--quiet")
    assert done.returncode == 0, done.stderr
    return out, pd.read_parquet(out / "map.parquet"), quadleg.read_csv(out / "map.csv")


def assert_same_table(a, b, columns=None):
    """Equal column names, dtypes, strings, and every double's bits."""
    assert list(a.columns) == list(b.columns)
    assert list(a.dtypes) == list(b.dtypes)
    for c in columns or a.columns:
        x, y = a[c].to_numpy(), b[c].to_numpy()
        same = x.view(np.uint64) == y.view(np.uint64) if x.dtype == np.float64 else x == y
        rows = np.flatnonzero(~same)
        assert not rows.size, f"`{c}` differs in rows {rows[:5]}: {x[rows[:5]]} vs {y[rows[:5]]}"


def with_(spec, **changes):
    """`spec` with some top-level keys replaced or added."""
    return {**spec, **changes}


BAD = [
    (with_(SMALL, mass_uncertainty=[]), "mass_uncertainty"),
    (with_(SMALL, deviation_mm={"values": []}), "deviation_mm"),
    (with_(SMALL, mass_uncertainty={"from": 0.0, "to": 0.5, "count": 0}), "mass_uncertainty"),
    (with_(SMALL, deviation_mm=[0.0, math.nan]), "deviation_mm"),
    (with_(SMALL, deviation_mm={"from": 0.0, "to": math.inf, "count": 3}), "deviation_mm"),
    (with_(SMALL, directions=[[math.nan, 1.0, 0.0]]), "directions"),
    (with_(SMALL, mass_uncertainty=[0.0, -1.0]), "mass_uncertainty"),
    (with_(SMALL, directions=[[5.0, 1.0, -3.0], [0.0, 0.0, 0.0]]), "directions"),
    (with_(SMALL, directions=[[5.0, 1.0]]), "directions"),
    (with_(SMALL, controllers=[]), "controllers"),
    (with_(SMALL, controllers=["SMC", "PID"]), "controllers"),
    (with_(SMALL, deviations=[1.0]), "deviations"),
    (with_(SMALL, mass_uncertainty={"from": 0.0, "to": 0.5, "count": 3, "step": 0.25}), "mass_uncertainty.step"),
    (with_(SMALL, deviation_mm={"values": [1.0], "count": 3}), "deviation_mm.count"),
    (with_(SMALL, boundary={"factor": 2.0, "tolerance": 0.1}), "boundary.tolerance"),
    (with_(SMALL, boundary={"factor": 1.0}), "boundary.factor"),
    (with_(SMALL, boundary={"nominal_deviation_mm": [20.0, math.nan, -12.0]}), "boundary.nominal_deviation_mm"),
    (with_(SMALL, params={"atj.omega": [1.0]}), "params.atj.omega"),
    (with_(SMALL, params={"rmse_norm": [1.0]}), "params.rmse_norm"),
    (with_(SMALL, params={"tj.Kp[4]": [1.0]}), "params.tj.Kp[4]"),
    (with_(SMALL, fixed={"tj.Kq": 1.0}), "fixed.tj.Kq"),
    (with_(SMALL, fixed={"control_period": math.nan}), "fixed.control_period"),
    (with_(SMALL, fixed={"tj.Kp": [1.0, 2.0]}), "fixed.tj.Kp"),
    (with_(SMALL, params={"atj.omega_n": [100.0, math.inf]}), "params.atj.omega_n"),
    (with_(SMALL, params={"io_delay": [0.5]}), "params.io_delay"),
    (with_(SMALL, params={"plant_substeps": [10, 0]}), "params.plant_substeps"),
    *((with_(SMALL, params={name: [1.0]}), f"params.{name}") for name in ["controller", "mass_uncertainty", "deviation[2]", "leg", "shm_spin"]),
    *((with_(SMALL, fixed={name: 1.0}), f"fixed.{name}") for name in ["plant", "deviation", "telemetry", "shm_timeout", "max_step_ticks"]),
    (with_(SMALL, mass_uncertainty={"from": 0.0, "to": 1.0, "count": 1001}, deviation_mm={"from": 0.0, "to": 30.0, "count": 1000}), "controllers"),
    (with_(SMALL, mass_uncertainty=[0.1, 0.0]), "mass_uncertainty"),
    (with_(SMALL, deviation_mm=[5.0, 5.0]), "deviation_mm"),
    (with_(SMALL, directions=[[1e200, 1e200, 0.0]]), "directions"),
    (with_(SMALL, directions=[[1e-200, 0.0, 0.0]]), "directions"),
    (with_(SMALL, boundary={"resolution": 1e-20}), "boundary.resolution"),
    (with_(SMALL, boundary={"nominal_deviation_mm": [0.0, 0.0, 0.0]}), "boundary.nominal_deviation_mm"),
    (with_(SMALL, fixed={"tj.Kp": 1.0, "tj.Kp[1]": 2.0}), "fixed.tj.Kp[1]"),
    (with_(SMALL, params={"smc.eta[2]": [1.0]}), "params.smc.eta[2]"),  # SMALL fixes smc.eta
]


@pytest.mark.parametrize("spec, key", BAD, ids=[f"{i}-{key}" for i, (_, key) in enumerate(BAD)])
def test_a_bad_grid_is_refused_by_both_sides_naming_its_key(tmp_path, spec, key):
    with pytest.raises(quadleg.ScenarioError, match=re.escape(f"`{key}`")):
        quadleg.map(spec)
    path = scenario_file(tmp_path, spec)
    with pytest.raises(quadleg.ScenarioError, match=re.escape(str(path))):
        quadleg.load_scenario(path)
    done = rust("--scenario", path, "--plan")
    # serde's own errors quote the TOML line rather than backtick a dotted key
    assert done.returncode != 0, "`quadleg map` accepted it"
    assert key.split(".")[-1] in done.stderr, done.stderr


def bits(value):
    """Every float of a JSON-like value as its 8 bytes, so -0.0 != 0.0."""
    if isinstance(value, dict):
        return {k: bits(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [bits(v) for v in value]
    return struct.pack("<d", value) if isinstance(value, float) else value


@pytest.mark.parametrize("spec", [GRID, ROOT / "scenarios/map.toml"], ids=["grid", "map.toml"])
def test_the_grid_is_the_rust_grid_double_for_double(tmp_path, spec):
    path = spec if not isinstance(spec, dict) else scenario_file(tmp_path, spec)
    done = rust("--scenario", path, "--plan")
    assert done.returncode == 0, done.stderr
    plan = [json.loads(line) for line in done.stdout.splitlines()]
    scenario = quadleg.load_scenario(path)
    assert len(plan) == len(scenario)
    for line, p in zip(plan, scenario.points()):
        mine = {
            "index": p.index,
            "controller": p.controller,
            "params": dict(p.params),
            "direction": p.direction,
            "deviation_mm": p.deviation_mm,
            "deviation_m": p.deviation_m,
            "mass_uncertainty": p.mass_uncertainty,
        }
        assert bits(line) == bits(mine), (line, mine)


@pytest.fixture(scope="module")
def client():
    """Two worker processes on loopback, stopped with the module."""
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, protocol="tcp", host="127.0.0.1", dashboard_address=None) as cluster:
        with Client(cluster) as c:
            yield c


@pytest.fixture(scope="module")
def small(client, tmp_path_factory):
    """(the cluster's table of SMALL, `quadleg map`'s output directory, its tables)."""
    return quadleg.map(SMALL, client=client, fmu=FMU), *rust_map(tmp_path_factory.mktemp("small"), SMALL)


def test_the_map_on_a_cluster_is_the_rust_table_bit_for_bit(small, tmp_path):
    df, out, parquet, csv = small
    assert len(df) == 72 and set(df["status"]) == {"ok"}
    assert_same_table(df, parquet)
    assert_same_table(df, csv)
    quadleg.write_table(df, tmp_path)
    assert (tmp_path / "map.csv").read_bytes() == (out / "map.csv").read_bytes()


def test_the_command_line_writes_the_rust_files(client, small, tmp_path):
    """On the scheduler's address, then the report from that table: the same
    files as `quadleg map` writes alone."""
    _, out, parquet, _ = small
    path = scenario_file(tmp_path, SMALL)
    env = {**os.environ, "QUADLEG_FMU": str(FMU), "QUADLEG_BIN": str(QUADLEG), "PYTHONPATH": str(ROOT / "python")}
    args = ["-m", "quadleg", "map", path, "--scheduler", client.scheduler.address, "--out", tmp_path / "py", "--report"]
    subprocess.run([sys.executable, *map(str, args)], env=env, check=True, timeout=600)
    for name in ["map.csv", "boundary.csv", "report.md"]:
        assert (tmp_path / "py" / name).read_bytes() == (out / name).read_bytes(), name
    assert (tmp_path / "py/figures/map_rmse_0.png").stat().st_size > 0
    assert_same_table(pd.read_parquet(tmp_path / "py/map.parquet"), parquet)


def test_the_table_alone_refuses_a_quadleg_map_output_before_any_run(small, tmp_path):
    """Without --report the command writes map.csv and map.parquet only; over a
    `quadleg map` output that would leave its report and figures describing
    another table, so it refuses before it runs, and the output is untouched."""
    _, out, _, _ = small
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    path = scenario_file(tmp_path, SMALL)
    env = {**os.environ, "QUADLEG_FMU": str(FMU), "QUADLEG_BIN": str(QUADLEG), "PYTHONPATH": str(ROOT / "python")}
    args = ["-m", "quadleg", "map", path, "--out", out]
    r = subprocess.run([sys.executable, *map(str, args)], env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    assert "holds a `quadleg map` output" in r.stderr and "nothing was run" in r.stderr, r.stderr
    after = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert after == before
    # A user's file as --out is refused the same way, and kept.
    mine = tmp_path / "notes.txt"
    mine.write_text("mine")
    r = subprocess.run([sys.executable, *map(str, ["-m", "quadleg", "map", path, "--out", mine])], env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "is a file" in r.stderr, r.stderr
    assert mine.read_text() == "mine"


def test_a_worker_killed_mid_map_costs_no_row(client, small):
    """The first chunk back kills a worker that is running another one; the
    scheduler runs that chunk again and the table is whole, each row once."""
    pids = client.run(os.getpid)
    killed = []

    def kill_a_busy_worker(number, frame):
        if not killed:
            busy = [w for w, keys in client.processing().items() if keys and w in pids]
            assert busy, "every chunk already ran"
            os.kill(pids[busy[0]], signal.SIGKILL)
            killed.append(pids[busy[0]])

    df = quadleg.map(SMALL, client=client, fmu=FMU, chunk_size=2, on_chunk=kill_a_busy_worker)
    assert killed and killed[0] not in client.run(os.getpid).values()
    for left in Path(tempfile.gettempdir()).glob(f"quadleg-map-{killed[0]}-*"):
        shutil.rmtree(left)
    assert_same_table(df, small[0])


@pytest.fixture(scope="module")
def failing(tmp_path_factory):
    """(the table of FAILING, run in this process, and `quadleg map`'s)."""
    return quadleg.map(FAILING, fmu=FMU), rust_map(tmp_path_factory.mktemp("failing"), FAILING)[1]


def test_failed_and_diverged_runs_are_rows_as_in_the_rust_table(failing):
    df, rust_table = failing
    assert df["index"].tolist() == list(range(16))
    assert set(df["status"]) == {"ok", "failed", "diverged"}
    bad = df["status"] != "ok"
    metrics = [c for c, _ in quadleg.table.METRICS]
    assert df.loc[bad, metrics].isna().all().all() and df.loc[~bad, metrics].notna().all().all()
    assert (df.loc[bad, "message"] != "").all() and (df.loc[~bad, "message"] == "").all()
    assert df.loc[df["status"] == "failed", "message"].str.contains("out of the leg's reach").all()
    assert df.loc[df["status"] == "diverged", "message"].str.contains("diverged").all()
    assert_same_table(df, rust_table, columns=[c for c in df.columns if c != "message"])


def test_a_failed_runs_message_is_the_rust_tables(failing):
    df, rust_table = failing
    assert df["message"].tolist() == rust_table["message"].tolist()
