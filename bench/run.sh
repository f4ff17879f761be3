#!/usr/bin/env bash
# `make bench`: every benchmark, one table. Each writes its figures as JSON lines
# under out/bench/ (bench/rows.hpp); exg_bench_table prints them together and merges
# them into out/bench/bench.json. Medians throughout; a figure with a natural baseline
# has it run in the same command, and the table gives the ratio.
#   bash bench/run.sh [GROUP...]    groups: dds security cloud sim perception sensor planners rollout decision episode record bridge hosts cli (default: all)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
OUT=${OUT:-out/bench}
groups=("$@")
[ ${#groups[@]} -gt 0 ] || groups=(dds security cloud sim perception sensor planners rollout decision episode record bridge hosts cli)
mkdir -p "$OUT"
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/bringup/cyclonedds.xml}
start=$(date +%s)
files=()
for g in "${groups[@]}"; do
  rows=$OUT/$g.jsonl
  rm -f "$rows"
  files+=("$rows")
  t0=$(date +%s)
  echo "== $g" >&2
  case $g in
    dds) BUILD=$BUILD bash bench/dds.sh "$rows" ;;
    security) BUILD=$BUILD bash bench/security.sh "$rows" ;;
    cloud) BUILD=$BUILD bash bench/cloud_cpu.sh "$rows" ;;
    sim) "$BUILD/bin/exg_bench_sim" --json "$rows" >"$OUT/sim.log" 2>&1 ;;
    perception) "$BUILD/bin/exg_bench_perception" --json "$rows" >"$OUT/perception.log" 2>&1 ;;
    sensor) "$BUILD/bin/exg_bench_box_fit" --seeds 0:200 --json "$rows" >"$OUT/sensor.log" 2>&1 ;;
    planners) "$BUILD/bin/exg_bench_planners" --json "$rows" >"$OUT/planners.log" 2>&1 ;;
    rollout) "$BUILD/bin/exg_bench_rollout" --json "$rows" >"$OUT/rollout.log" 2>&1 ;;
    decision) "$BUILD/bin/exg_bench_decision" --seeds 10 --json "$rows" >"$OUT/decision.log" 2>&1 ;;
    episode) BUILD=$BUILD bash bench/episodes.sh "$rows" ;;
    record) BUILD=$BUILD bash bench/record.sh "$rows" ;;
    bridge) BUILD=$BUILD bash bench/bridge.sh "$rows" ;;
    hosts) BUILD=$BUILD bash bench/hosts.sh "$rows" ;;
    cli) BUILD=$BUILD bash bench/cli.sh "$rows" ;;
    *) echo "bench: unknown group '$g' (dds security cloud sim perception sensor planners rollout decision episode record bridge hosts cli)" >&2; exit 2 ;;
  esac || echo "bench: $g failed (its output is above, or in $OUT/$g.log)" >&2
  echo "   $g: $(($(date +%s) - t0)) s" >&2
done
echo >&2
"$BUILD/bin/exg_bench_table" --out "$OUT/bench.json" "${files[@]}" | tee "$OUT/table.txt"
echo "bench: $(($(date +%s) - start)) s; the table is in $OUT/table.txt, every figure in $OUT/bench.json" >&2
