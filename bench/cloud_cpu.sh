#!/usr/bin/env bash
# CPU per received cloud in perception's process, the sim publishing fused clouds at
# 10 Hz from another process (`make bench`'s `cloud` group). Perception runs with
# estimate_on_topic false (what a cloud costs to receive and keep: the DDS path) and
# true (received and estimated). The CPU is the sum of the process's threads' on-CPU
# time (/proc/PID/task/*/schedstat, in ns) over WINDOW seconds after WARMUP, divided by
# the clouds a counter with perception's QoS received in that time (the sim renders
# three cameras per cloud and may fall short of 10 Hz on a loaded machine); median of
# ROUNDS rounds.
#   bash bench/cloud_cpu.sh [ROWS.jsonl]
# BASE_BUILD=DIR runs the same with another build's perception (a build of an earlier
# commit, e.g. `git worktree add /tmp/base COMMIT` built there), the two taking turns
# in the same command, and gives the ratio; without it the rows have no baseline.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
ROWS=${1:-/dev/null}
ROUNDS=${ROUNDS:-3}
WARMUP=${WARMUP:-4}
WINDOW=${WINDOW:-10}
RATE=10
export EXG_DOMAIN=${EXG_DOMAIN:-78}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/bringup/cyclonedds.xml}
GROUP=cloud
exg=$BUILD/bin/exg_bench_dds  # dds_common.sh's row helpers want it set
# shellcheck source=bench/dds_common.sh
source bench/dds_common.sh

on_cpu_ns() {  # PID: on-CPU time of all its threads, ns
  cat /proc/"$1"/task/*/schedstat 2>/dev/null | awk '{ s += $1 } END { printf "%.0f\n", s }'
}

# BUILD_DIR ESTIMATE: one round, perception's CPU per cloud in ms
per_cloud_ms() {
  local build=$1 estimate=$2
  "$BUILD/bin/exg_container" -n bench_sim \
    --spec "[{type: sim::Sim, name: sim, state: active, params: {publish_rate_hz: $RATE}}]" >/dev/null 2>&1 &
  local sim=$!
  LD_LIBRARY_PATH=$build/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH} EXG_PLUGIN_PATH=$build/lib/exg_plugins \
    "$build/bin/exg_container" -n bench_perception \
    --spec "[{type: perception::Perception, name: perception, state: active, params: {estimate_on_topic: $estimate}}]" \
    >/dev/null 2>&1 &
  local perception=$!
  sleep "$WARMUP"
  local a b n
  a=$(on_cpu_ns $perception)
  n=$("$exg" count-clouds --duration "$WINDOW" | grep -o 'clouds [0-9]*' | grep -o '[0-9]*' || echo 0)
  b=$(on_cpu_ns $perception)
  stop $perception
  stop $sim
  awk -v a="$a" -v b="$b" -v n="$n" 'BEGIN { if (b > a && n > 0) printf "%.3f\n", (b - a) / 1e6 / n; else print "NaN" }'
}
receive_base() { per_cloud_ms "$BASE_BUILD" false; }
receive_ours() { per_cloud_ms "$BUILD" false; }
estimate_base() { per_cloud_ms "$BASE_BUILD" true; }
estimate_ours() { per_cloud_ms "$BUILD" true; }

echo "cloud: perception's CPU per cloud at $RATE Hz ($ROUNDS rounds of ${WINDOW} s)" >&2
for mode in receive estimate; do
  what="received"
  [ $mode = estimate ] && what="received and estimated"
  if [ -n "${BASE_BUILD:-}" ]; then
    take_turns "$ROUNDS" ${mode}_base ${mode}_ours ""
    row "perception CPU per cloud, $what" "$ours" ms "$BASE_BUILD" "$base" ratio_max 0.5
    echo "  $what: $ours ms per cloud, baseline ($BASE_BUILD) $base ms" >&2
  else
    vals=()
    for _ in $(seq "$ROUNDS"); do vals+=("$(${mode}_ours)"); done
    ours=$(printf '%s\n' "${vals[@]}" | { grep -v NaN || true; } | median)
    row "perception CPU per cloud, $what" "$ours" ms "" NaN "" "" "no baseline: BASE_BUILD names one"
    echo "  $what: $ours ms per cloud" >&2
  fi
done
