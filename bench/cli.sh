#!/usr/bin/env bash
# CLI figures for `make bench`: `exg topic list` on the running talker demo
# (bringup/talker_demo.yaml), ROUNDS times, its median wall time against `exg
# --version` (the process start alone) in the same run. Discovery commands answer
# when discovery goes quiet, without a daemon; the target is under 0.5 s.
#   bash bench/cli.sh [ROWS.jsonl]     (ROUNDS=15, EXG_DOMAIN=219)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
ROUNDS=${ROUNDS:-15}
ROWS=${1:-/dev/null}
export EXG_DOMAIN=${EXG_DOMAIN:-219}
exg="$BUILD/bin/exg"
work=$(mktemp -d)
"$exg" launch bringup/talker_demo.yaml >"$work/launch.log" 2>&1 &
launcher=$!
trap 'kill -INT $launcher 2>/dev/null; wait $launcher 2>/dev/null; rm -rf "$work"' EXIT
for _ in $(seq 300); do  # up: every component active
  [ "$("$exg" lifecycle get listener --timeout 1 2>/dev/null)" = active ] && break
  sleep 0.1
done
timed() {  # CMD...: wall seconds of one run
  local a b
  a=$(date +%s.%N)
  "$@" >"$work/out" 2>&1
  b=$(date +%s.%N)
  grep -q . "$work/out" || { echo "bench cli: '$*' printed nothing" >&2; exit 1; }
  awk -v a="$a" -v b="$b" 'BEGIN { print b - a }'
}
for _ in $(seq "$ROUNDS"); do
  echo "$(timed "$exg" topic list) $(timed "$exg" --version)"
done >"$work/times"
python3 - "$work/times" "$ROWS" "$ROUNDS" <<'PY'
import json, statistics, sys
times = [tuple(map(float, l.split())) for l in open(sys.argv[1])]
lst, ver = statistics.median(t[0] for t in times), statistics.median(t[1] for t in times)
row = {"group": "cli", "figure": "exg topic list on the talker demo", "value": lst, "unit": "s",
       "baseline": "exg --version (process start)", "baseline_value": ver, "max": 0.5,
       "note": f"median of {sys.argv[3]} runs, no daemon"}
with open(sys.argv[2], "a") as f:
    f.write(json.dumps(row) + "\n")
print(f"exg topic list: {lst:.3f} s median, exg --version {ver:.3f} s", file=sys.stderr)
PY
