# Shared by the scripts: every process a script starts goes into `pids` and is
# stopped by its PID when the script exits, however it exits.
pids=()
cleanup() { for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

ready() { # wait until file $1 contains $2
  for _ in $(seq 100); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done
  echo "$(basename "$0"): $1 never said '$2'" >&2; cat "$1" >&2; return 1
}
