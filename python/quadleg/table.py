"""The map's table: its columns, in the order `quadleg map` writes them
(docs/map.md), and its files, written byte for byte as the Rust side writes them."""

import csv
import os
import importlib.util
import math
from decimal import Decimal
from pathlib import Path

import pandas as pd

# Each metric column and the FMU output it holds.
METRICS = (
    *((f"rmse_{a}", f"rmse[{i}]") for i, a in enumerate("xyz", 1)),
    ("rmse_norm", "rmse_norm"),
    ("energy", "energy"),
    *((f"overshoot_{a}", f"overshoot[{i}]") for i, a in enumerate("xyz", 1)),
    *((f"peak_torque_{i}", f"peak_torque[{i}]") for i in (1, 2, 3)),
)
TEXT = ("controller", "status", "message")
DTYPES = {int: "int64", float: "float64", str: str}


def columns(scenario):
    """The columns' names, in order."""
    return [
        "index",
        "controller",
        *(p.name for p in scenario.params),
        *(f"direction_{a}" for a in "xyz"),
        "deviation_mm",
        *(f"deviation_{a}_mm" for a in "xyz"),
        "mass_uncertainty",
        "status",
        *(c for c, _ in METRICS),
        "message",
    ]


def kind(column):
    return int if column == "index" else str if column in TEXT else float


def frame(names, rows):
    """A DataFrame of `rows` (tuples in the order of `names`) with the table's dtypes."""
    cols = list(zip(*rows)) or [()] * len(names)
    return pd.DataFrame({n: pd.Series(c, dtype=DTYPES[kind(n)]) for n, c in zip(names, cols)})


def row(point, status, metrics, message):
    """A point's row, in the order of `columns`."""
    return (
        point.index,
        point.controller,
        *(v for _, v in point.params),
        *point.direction,
        point.deviation_mm,
        *point.deviation_components_mm,
        point.mass_uncertainty,
        status,
        *metrics,
        message,
    )


def ryu(x):
    """`x` as Rust's `ryu::Buffer::format` writes it: the shortest digits that
    read back as the same double (Python's repr finds the same digits), laid out
    by ryu's rules (`1.0`, `0.00001`, `1e-6`, `1e16`, `NaN`, `inf`)."""
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    sign, digits, k = Decimal(repr(x)).as_tuple()
    while len(digits) > 1 and digits[-1] == 0:
        digits, k = digits[:-1], k + 1
    d = "".join(map(str, digits))
    n = len(d) + k  # 10^(n-1) <= |x| < 10^n
    if x == 0:
        text = "0.0"
    elif 0 <= k and n <= 16:
        text = d + "0" * k + ".0"
    elif 0 < n <= 16:
        text = d[:n] + "." + d[n:]
    elif -5 < n <= 0:
        text = "0." + "0" * -n + d
    else:
        text = (d if len(d) == 1 else d[0] + "." + d[1:]) + f"e{n - 1}"
    return "-" * sign + text


TABLE_FILES = ("map.csv", "map.parquet")


def in_the_way(out, report=False):
    """Why `out` cannot take this table, or None. A `quadleg map` output there
    (its entries are links, docs/study.md "Output") is replaced only by `quadleg
    map --table` (`report`); the table alone would overwrite part of it."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        return f"{out}: is a file, not a directory"
    if report:
        return None
    for name in TABLE_FILES:
        if (out / name).is_symlink():
            return f"{out}: holds a `quadleg map` output, which the table alone would break; use --report or another --out"
    return None


def write(df, out):
    """`out/map.csv`, and `out/map.parquet` when pyarrow is installed. Each file
    is written beside its name and renamed over it, so a reader (or a kill) sees
    the old file or the new one, whole."""
    out = Path(out)
    why = in_the_way(out)
    if why:
        raise FileExistsError(why)
    out.mkdir(parents=True, exist_ok=True)
    part = out / f".map.csv.{os.getpid()}.partial"
    with open(part, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(df.columns)
        text = [ryu if kind(c) is float else str for c in df.columns]
        w.writerows((t(x) for t, x in zip(text, r)) for r in zip(*(df[c].tolist() for c in df.columns)))
    os.replace(part, out / "map.csv")
    if importlib.util.find_spec("pyarrow"):
        part = out / f".map.parquet.{os.getpid()}.partial"
        df.to_parquet(part, index=False)
        os.replace(part, out / "map.parquet")
    else:  # an earlier table's Parquet would no longer be this table
        (out / "map.parquet").unlink(missing_ok=True)


def read_csv(path):
    """A map.csv as the DataFrame it was written from, every double exact."""
    with open(path, newline="", encoding="utf-8") as f:
        names, *rows = csv.reader(f)
    parse = [kind(n) for n in names]
    return frame(names, [tuple(p(x) for p, x in zip(parse, r)) for r in rows])
