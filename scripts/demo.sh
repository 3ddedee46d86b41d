#!/usr/bin/env bash
# The whole system at once: the plant, the bridge, a zenoh subscriber, and the FMU
# driven from fmpy at 1 kHz. Every process this script starts is stopped by its PID.
set -euo pipefail
cd "$(dirname "$0")/.."
python=${PYTHON:-.venv/bin/python}
source scripts/lib.sh
logs=$(mktemp -d)
target/release/quadleg-plant --leg leg0 2>"$logs/plant" & pids+=($!)
ready "$logs/plant" serving
target/release/quadleg-bridge 2>"$logs/bridge" & pids+=($!)
ready "$logs/bridge" "zenoh on"
"$python" docs/examples/subscriber.py 3000 > "$logs/subscriber" & pids+=($!)
sleep 1
"$python" docs/examples/run_leg.py
sleep 0.5
echo "demo: the subscriber saw $(wc -l < "$logs/subscriber") samples; the last:"
tail -n 1 "$logs/subscriber"
