#!/usr/bin/env bash
# Round-trip latency of runtime/dds against ddsperf, same sizes, same run, same
# machine, alternating the two so both see the same background load. Each figure
# is the median over ROUNDS rounds of the per-round median round trip.
# ddsperf runs ping/pong in waitset mode, as runtime/dds delivers through a
# waitset on the component's executor thread (MODE=listener for ddsperf's
# fastest mode, which calls back on Cyclone's receive thread).
#   bash bench/dds_latency.sh [SIZES...]     (default: 12 65536 409600 4194304)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
ROUNDS=${ROUNDS:-3}
MODE=${MODE:-waitset}
SECS=${SECS:-3}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/bringup/cyclonedds.xml}
export EXG_DOMAIN=${EXG_DOMAIN:-77}
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(12 65536 409600 4194304)

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }

run_ddsperf() {  # prints the median of ddsperf's per-second 50% round trips, in us
  local size=$1
  ddsperf -i "$EXG_DOMAIN" -D $((SECS + 3)) pong "$MODE" >/dev/null 2>&1 &
  local pong=$!
  sleep 0.3
  ddsperf -i "$EXG_DOMAIN" -D $((SECS + 1)) ping size "$size" "$MODE" 2>/dev/null |
    grep -o ' 50% [0-9.]*us' | tail -n +2 | grep -o '[0-9.]*' | median
  kill $pong 2>/dev/null || true
  wait $pong 2>/dev/null || true
}

run_exg() {
  local size=$1
  "$BUILD/bin/exg_bench_dds" pong --duration $((SECS + 4)) &
  local pong=$!
  "$BUILD/bin/exg_bench_dds" ping --size "$size" --duration "$SECS" | grep -o 'median [0-9.]*' | grep -o '[0-9.]*'
  kill $pong 2>/dev/null || true
  wait $pong 2>/dev/null || true
}

printf '%-10s %16s %16s %8s\n' "size (B)" "ddsperf RTT us" "exgrasp RTT us" "ratio"
echo "(median round trip; ddsperf in $MODE mode; $ROUNDS rounds of ${SECS} s each)"
for size in "${sizes[@]}"; do
  base=() ours=()
  for _ in $(seq "$ROUNDS"); do
    base+=("$(run_ddsperf "$size")")
    ours+=("$(run_exg "$size")")
  done
  b=$(printf '%s\n' "${base[@]}" | median)
  o=$(printf '%s\n' "${ours[@]}" | median)
  awk -v s="$size" -v b="$b" -v o="$o" 'BEGIN { printf "%-10s %16.1f %16.1f %8.2f\n", s, b, o, o / b }'
done
