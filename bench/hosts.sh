#!/usr/bin/env bash
# Two-host figures for `make bench`: the system split across two network namespaces
# joined by a veth pair (the cell's share under exg eval in one, the compute share in
# the other) against the same episodes on one host, episodes per minute, rounds
# alternated; and how long the lifecycle manager takes to report the compute host
# silent once the link goes down. Needs root (network namespaces); skipped otherwise.
#   bash bench/hosts.sh [ROWS.jsonl]     (EPISODES=6, SEED=6000, ROUNDS=2, DOMAIN=170)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
EXG=$PWD/$BUILD/bin/exg
EPISODES=${EPISODES:-6}
SEED=${SEED:-6000}
ROUNDS=${ROUNDS:-2}
DOMAIN=${DOMAIN:-170}
ROWS=${1:-/dev/null}
if [ "$(id -u)" != 0 ] || ! ip netns add exgbench_probe 2>/dev/null; then
  echo "hosts: skipped (network namespaces need root)" >&2
  exit 0
fi
ip netns del exgbench_probe
work=$(mktemp -d)
cell=exgbench_c compute=exgbench_p
cleanup() {
  for p in ${cellsys:-} ${share:-}; do { kill -INT "$p" && wait "$p"; } 2>/dev/null || true; done
  ip netns del $cell 2>/dev/null || true
  ip netns del $compute 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
ip netns add $cell
ip netns add $compute
ip link add ${cell}v netns $cell type veth peer name ${compute}v netns $compute
ip -n $cell addr add 10.214.0.1/24 dev ${cell}v
ip -n $compute addr add 10.214.0.2/24 dev ${compute}v
for ns in $cell $compute; do
  ip -n $ns link set ${ns}v up
  ip -n $ns link set lo up
done
on() {  # HOST NAME COMMAND...: COMMAND in HOST's namespace as a process there runs it
  local ns=$1 name=$2
  shift 2
  # exec: in the background (`on ... &`), $! is then COMMAND itself, which SIGINT stops.
  exec ip netns exec "$ns" env -u CYCLONEDDS_URI EXG_HOST="$name" EXG_PEERS=10.214.0.1,10.214.0.2 \
    EXG_INTERFACE="${ns}v" "$@"
}

EXG_DOMAIN=$DOMAIN on $compute compute "$EXG" launch bringup/demo.yaml cell_host:=false >"$work/share.log" 2>&1 &
share=$!
timed() {  # NAME COMMAND...: prints the wall time of COMMAND in seconds
  local name=$1 start end
  shift
  start=$(date +%s.%N)
  if ! ("$@" --episodes "$EPISODES" --seed "$SEED" --reposer mpc --out "$work/$name.jsonl" >"$work/$name.log" 2>&1); then
    echo "hosts: the $name run failed:" >&2
    tail -20 "$work/$name.log" >&2
    return 1
  fi
  end=$(date +%s.%N)
  rm -f "$work/$name.jsonl"*
  awk -v a="$start" -v b="$end" 'BEGIN { print b - a }'
}
split=() one=()
for r in $(seq "$ROUNDS"); do
  echo "hosts: round $r of $ROUNDS: $EPISODES episodes split across two hosts, then on one" >&2
  t=$(timed split on $cell cell "$EXG" eval --launch-arg compute_host:=false --domain-base "$DOMAIN") || exit 1
  split+=("$t")
  t=$(timed one "$EXG" eval --domain-base $((DOMAIN + 1))) || exit 1
  one+=("$t")
done

echo "hosts: the link down; how long until the manager reports the compute host silent" >&2
EXG_DOMAIN=$DOMAIN on $cell cell "$EXG" launch bringup/demo.yaml compute_host:=false >"$work/cell.log" 2>&1 &
cellsys=$!
wait_for_line() {  # TEXT: until the cell's log says TEXT (120 s at most)
  for _ in $(seq 6000); do grep -q "$1" "$work/cell.log" && return 0; sleep 0.02; done
  echo "hosts: the cell's log never said '$1'; its end:" >&2
  tail -30 "$work/cell.log" >&2
  exit 1
}
wait_for_line "all 7 components active"
down=$(date +%s.%N)
ip -n $cell link set ${cell}v down
wait_for_line "host 'compute' went silent"
reported=$(date +%s.%N)
ip -n $cell link set ${cell}v up
kill -INT $cellsys
wait $cellsys || true

python3 - "$ROWS" "$EPISODES" "$(awk -v a="$down" -v b="$reported" 'BEGIN { print b - a }')" "${split[*]}" "${one[*]}" <<'PY'
import json, statistics, sys
rows_path, n, silent_s = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
split = [60 * n / float(t) for t in sys.argv[4].split()]
one = [60 * n / float(t) for t in sys.argv[5].split()]
rows = [
    {"group": "hosts", "figure": "episodes per minute, split across two hosts", "value": statistics.median(split),
     "unit": "ep/min", "baseline": "one host", "baseline_value": statistics.median(one), "ratio_min": 0.9,
     "note": f"{n} reposer_mpc episodes per round, {len(split)} rounds, veth between network namespaces"},
    {"group": "hosts", "figure": "manager reports a silent host", "value": silent_s, "unit": "s",
     "note": "link down to its 'went silent' line; heartbeat_timeout 2 s"},
]
with open(rows_path, "a") as f:
    for r in rows:
        f.write(json.dumps(r) + "\n")
for r in rows:
    print(r, file=sys.stderr)
PY
