"""`python -m quadleg map SCENARIO [--scheduler ADDR] [--fmu F] [--out DIR] [--report]`:
runs the map through the FMU, here or on a Dask scheduler, and writes DIR/map.csv
(and DIR/map.parquet when pyarrow is installed) as `quadleg map` writes them. With
`--report`, `quadleg map --table` then makes the whole map output in DIR (the
table, the boundaries, heatmaps and report), replacing an earlier map there and
nothing else."""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile

import quadleg


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m quadleg")
    commands = parser.add_subparsers(dest="command", required=True)
    m = commands.add_parser("map", help="run a robustness map (docs/map.md) and write its table")
    m.add_argument("scenario", help="map scenario TOML file, e.g. scenarios/map.toml")
    m.add_argument("--scheduler", metavar="ADDR", help="a Dask scheduler, e.g. tcp://host:8786; by default the map runs in this process")
    m.add_argument("--fmu", help="QuadLegController.fmu; by default $QUADLEG_FMU, the one the release's wheel carries, else the repository's target/fmu/")
    m.add_argument("--out", default="results/map", help="output directory [default: results/map]")
    m.add_argument(
        "--report",
        action="store_true",
        help="then write boundary.csv, the heatmaps and report.md with `quadleg map --table` "
        "(the quadleg binary: $QUADLEG_BIN, else on PATH); the bisection's few runs are made there",
    )
    args = parser.parse_args(argv)
    quadleg_bin = os.environ.get("QUADLEG_BIN") or shutil.which("quadleg")
    if args.report and not quadleg_bin:
        parser.exit(2, "python -m quadleg: error: --report needs the quadleg binary: set QUADLEG_BIN or put it on PATH\n")
    if args.report:
        # quadleg map refuses some grids that only the model can judge (open
        # ranges, whole periods, the path's joins): ask it before the cluster runs.
        done = subprocess.run([quadleg_bin, "map", "--scenario", args.scenario, "--plan"], stdout=subprocess.DEVNULL)
        if done.returncode:
            parser.exit(2, "python -m quadleg: error: `quadleg map` refuses this scenario (above)\n")
    in_the_way = quadleg.table.in_the_way(args.out, report=args.report)
    if in_the_way:
        parser.exit(2, f"python -m quadleg: error: {in_the_way}; nothing was run\n")
    client = None
    if args.scheduler:
        from distributed import Client

        client = Client(args.scheduler)
    try:
        df = quadleg.map(args.scenario, client=client, fmu=args.fmu)
    except (quadleg.ScenarioError, FileNotFoundError) as e:
        parser.exit(2, f"python -m quadleg: error: {e}\n")
    finally:
        if client is not None:
            client.close()
    bad = int((df["status"] != "ok").sum())
    if not args.report:
        quadleg.write_table(df, args.out)
        print(f"{len(df)} runs, {bad} not ok: {args.out}/map.csv", file=sys.stderr)
        return
    # The table goes to `quadleg map --table`, which takes it into the map's
    # output with the rest, so the directory changes once, whole.
    parent = os.path.dirname(os.path.abspath(args.out))
    os.makedirs(parent, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=".quadleg-table-", dir=parent) as staging:
        quadleg.write_table(df, staging)
        table = os.path.join(staging, "map.csv")
        done = subprocess.run([quadleg_bin, "map", "--scenario", args.scenario, "--table", table, "--out", args.out, "--quiet"])
    if done.returncode:
        parser.exit(done.returncode, "python -m quadleg: error: `quadleg map --table` failed\n")
    print(f"{len(df)} runs, {bad} not ok: {args.out}/map.csv", file=sys.stderr)
    print(f"report: {args.out}/report.md", file=sys.stderr)


if __name__ == "__main__":
    main()
