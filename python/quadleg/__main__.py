"""`python -m quadleg map SCENARIO [--scheduler ADDR] [--fmu F] [--out DIR]`: runs
the map through the FMU, here or on a Dask scheduler, and writes DIR/map.csv (and
DIR/map.parquet when pyarrow is installed) as `quadleg map` writes them."""

import argparse
import sys

import quadleg


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m quadleg")
    commands = parser.add_subparsers(dest="command", required=True)
    m = commands.add_parser("map", help="run a robustness map (docs/map.md) and write its table")
    m.add_argument("scenario", help="map scenario TOML file, e.g. scenarios/map.toml")
    m.add_argument("--scheduler", metavar="ADDR", help="a Dask scheduler, e.g. tcp://host:8786; by default the map runs in this process")
    m.add_argument("--fmu", help="QuadLegController.fmu; by default $QUADLEG_FMU or the repository's target/fmu/")
    m.add_argument("--out", default="results/map", help="output directory [default: results/map]")
    args = parser.parse_args(argv)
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
    quadleg.write_table(df, args.out)
    bad = int((df["status"] != "ok").sum())
    print(f"{len(df)} runs, {bad} not ok: {args.out}/map.csv", file=sys.stderr)


if __name__ == "__main__":
    main()
