#!/usr/bin/env bash
# CPU per received cloud in perception's process at 10 Hz (`make bench`'s `cloud`
# group). The sim renders one fused scene (three cameras, about 57 000 points with
# normals), `exg_bench_dds cloud-source` writes it again at 10 Hz on exg/bench/points
# (the sim's software rendering alone does not keep 10 Hz on two cores), and
# perception, remapped to it, runs with estimate_on_topic false (what a cloud costs to
# receive and keep: the DDS path) and true (received and estimated). The CPU is the
# sum of perception's threads' on-CPU time (/proc/PID/task/*/schedstat, ns) over the
# last WINDOW seconds of the stream (from when the source says "window" to its end),
# divided by the clouds written in them (best effort: one lost would count as
# received); median of ROUNDS rounds.
#   bash bench/cloud_cpu.sh [ROWS.jsonl]
# BASE_BUILD=DIR runs the same with another build's perception (a build of an earlier
# commit: `git worktree add /tmp/base COMMIT`, built there), the two taking turns in
# the same command, and gives the ratio; without it the rows have no baseline. Ours
# runs as bringup/sim.yaml runs perception (EXG_MALLOC_MMAP_THRESHOLD=adaptive: freed
# large blocks reused), and again with the container's default threshold, whose page
# faults are most of what receiving a cloud costs.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
ROWS=${1:-/dev/null}
ROUNDS=${ROUNDS:-3}
WARMUP=${WARMUP:-3}
WINDOW=${WINDOW:-8}
RATE=10
export EXG_DOMAIN=${EXG_DOMAIN:-78}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/bringup/cyclonedds.xml}
GROUP=cloud
exg=$BUILD/bin/exg_bench_dds
# shellcheck source=bench/dds_common.sh
source bench/dds_common.sh

on_cpu_ns() {  # PID: on-CPU time of all its threads, ns
  cat /proc/"$1"/task/*/schedstat 2>/dev/null | awk '{ s += $1 } END { printf "%.0f\n", s }'
}

# BUILD_DIR ESTIMATE: one round, perception's CPU per cloud in ms
per_cloud_ms() {
  local build=$1 estimate=$2 threshold=${3:-} log
  log=$(mktemp)
  EXG_MALLOC_MMAP_THRESHOLD=$threshold LD_LIBRARY_PATH=$build/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH} EXG_PLUGIN_PATH=$build/lib/exg_plugins \
    "$build/bin/exg_container" -n bench_perception \
    --spec "[{type: perception::Perception, name: perception, state: active,
              params: {estimate_on_topic: $estimate}, remaps: {points: exg/bench/points}}]" >/dev/null 2>&1 &
  local perception=$!
  "$BUILD/bin/exg_container" -n bench_sim \
    --spec "[{type: sim::Sim, name: sim, state: active, params: {publish_rate_hz: 1}}]" >/dev/null 2>&1 &
  local sim=$!
  "$exg" cloud-source --rate $RATE --duration $((WARMUP + WINDOW)) --window "$WINDOW" >"$log" &
  local source=$!
  # once the source has its cloud (it says "streaming"), the sim stops: its rendering
  # would share the two cores with what is measured
  until grep -q streaming "$log"; do
    kill -0 $source 2>/dev/null || break
    sleep 0.1
  done
  stop $sim
  until grep -q window "$log"; do  # the source's last WINDOW s begin
    kill -0 $source 2>/dev/null || break
    sleep 0.02
  done
  local a b n
  a=$(on_cpu_ns $perception)
  wait $source || true
  b=$(on_cpu_ns $perception)
  stop $perception
  n=$(grep -o 'clouds-in-window [0-9]*' "$log" | grep -o '[0-9]*' || echo 0)
  rm -f "$log"
  awk -v a="$a" -v b="$b" -v n="$n" 'BEGIN { if (b > a && n > 0) printf "%.3f\n", (b - a) / 1e6 / n; else print "NaN" }'
}
echo "cloud: perception's CPU per cloud at $RATE Hz ($ROUNDS rounds of ${WINDOW} s)" >&2
for estimate in false true; do
  what="received"
  [ $estimate = true ] && what="received and estimated"
  base=() adaptive=() fixed=()
  for _ in $(seq "$ROUNDS"); do  # taking turns, so that all see the same background load
    [ -n "${BASE_BUILD:-}" ] && base+=("$(per_cloud_ms "$BASE_BUILD" $estimate)")
    adaptive+=("$(per_cloud_ms "$BUILD" $estimate adaptive)")
    fixed+=("$(per_cloud_ms "$BUILD" $estimate)")
  done
  m() { printf '%s\n' "$@" | { grep -v NaN || true; } | median; }
  b=NaN
  [ -n "${BASE_BUILD:-}" ] && b=$(m "${base[@]}")
  a=$(m "${adaptive[@]}") f=$(m "${fixed[@]}")
  note="no baseline: BASE_BUILD names one" goal=""
  [ -n "${BASE_BUILD:-}" ] && note="" goal=ratio_max  # the goal is against a baseline: none, none to meet
  row "perception CPU per cloud at $RATE Hz, $what (as bringup/sim.yaml)" "$a" ms "${BASE_BUILD:-}" "$b" "$goal" 0.5 "$note"
  row "perception CPU per cloud at $RATE Hz, $what (default mmap threshold)" "$f" ms "${BASE_BUILD:-}" "$b" "" "" "$note"
  echo "  $what: $a ms per cloud as bringup/sim.yaml, $f ms at the default threshold; baseline ${BASE_BUILD:-none} $b ms" >&2
done

# Received only, over Cyclone's shared memory (EXG_SHM=1, iox-roudi with
# bringup/roudi.toml) against loopback, taking turns: the source serialises each cloud
# into a chunk and perception reads it there.
if ! command -v iox-roudi >/dev/null; then
  row "perception CPU per cloud at $RATE Hz, received over shared memory" NaN ms "" NaN "" "" "not run: iox-roudi missing (Debian package iceoryx)"
  exit 0
fi
roudi_log=$(mktemp)
iox-roudi -c bringup/roudi.toml >"$roudi_log" 2>&1 &
roudi=$!
trap 'stop $roudi; rm -f "$roudi_log"' EXIT
until grep -q "ready for clients" "$roudi_log"; do
  if ! kill -0 $roudi 2>/dev/null; then
    row "perception CPU per cloud at $RATE Hz, received over shared memory" NaN ms "" NaN "" "" "not run: iox-roudi did not start"
    exit 0
  fi
  sleep 0.1
done
loopback=() shm=()
for _ in $(seq "$ROUNDS"); do
  loopback+=("$(per_cloud_ms "$BUILD" false adaptive)")
  shm+=("$(EXG_SHM=1 per_cloud_ms "$BUILD" false adaptive)")
done
l=$(printf '%s\n' "${loopback[@]}" | { grep -v NaN || true; } | median)
s=$(printf '%s\n' "${shm[@]}" | { grep -v NaN || true; } | median)
row "perception CPU per cloud at $RATE Hz, received over shared memory (EXG_SHM=1)" "$s" ms "same over loopback" "$l" "" ""
echo "  received over shared memory: $s ms per cloud, over loopback $l ms" >&2
