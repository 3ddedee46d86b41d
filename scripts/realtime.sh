#!/usr/bin/env bash
# The controller in real time: quadleg-plant --real-time (the joint driver's
# place), the bridge, a zenoh subscriber, and quadleg-run stepping the FMU for
# every leg at 1 kHz of wall-clock time. Every process this script starts is
# stopped by its PID.
#
#   scripts/realtime.sh          one leg (leg0)
#   scripts/realtime.sh 4        four legs (leg0 … leg3), one loop, one clock
#
# Extra quadleg-run options go after the leg count, e.g.
#   scripts/realtime.sh 4 --rt-priority 80 --cpu 0 --set controller=TJ
set -euo pipefail
cd "$(dirname "$0")/.."
python=${PYTHON:-.venv/bin/python}
n=${1:-1}
shift || true
source scripts/lib.sh
legs=()
for i in $(seq 0 $((n - 1))); do legs+=(--leg "leg$i"); done
logs=$(mktemp -d)
target/release/quadleg-plant --real-time "${legs[@]}" 2>"$logs/plant" & pids+=($!)
ready "$logs/plant" serving
target/release/quadleg-bridge 2>"$logs/bridge" & pids+=($!)
ready "$logs/bridge" "zenoh on"
"$python" docs/examples/subscriber.py > "$logs/subscriber" & pids+=($!)
sleep 1
target/release/quadleg-run "${legs[@]}" --stats "$logs/stats.json" "$@"
sleep 0.5
echo "realtime: the subscriber saw $(wc -l < "$logs/subscriber") samples; the last:"
tail -n 1 "$logs/subscriber"
echo "realtime: timing and per-leg results in $logs/stats.json"
