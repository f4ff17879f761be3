#!/usr/bin/env bash
# Episode figures for `make bench`: EPISODES seeded episodes of the demo system
# (bringup/demo.yaml, one process per component) with reposer_mpc, first one job at
# a time, then two; wall time per episode by stage (medians over the one-job run),
# episodes per minute with 1 and 2 jobs (the ratio is the scaling), and the peak
# RSS of every process of the running system (VmHWM, read from /proc while it runs).
#   bash bench/episodes.sh [ROWS.jsonl]     (EPISODES=10, SEED=5000)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
EPISODES=${EPISODES:-10}
SEED=${SEED:-5000}
ROWS=${1:-/dev/null}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

descendants() {  # PID: it and every process below it
  local p=$1
  echo "$p"
  for c in $(cat /proc/"$p"/task/*/children 2>/dev/null); do descendants "$c"; done
}

# Samples the peak RSS of every process under PID until it exits; prints
# "NAME KIB" per process (a container by its --name, anything else by its program).
watch_rss() {
  local pid=$1
  declare -A peak=()
  while kill -0 "$pid" 2>/dev/null; do
    for p in $(descendants "$pid"); do
      local hwm name
      hwm=$(awk '/^VmHWM:/ {print $2}' /proc/"$p"/status 2>/dev/null) || continue
      [ -n "$hwm" ] || continue
      name=$(tr '\0' ' ' </proc/"$p"/cmdline 2>/dev/null | awk '{
        for (i = 1; i <= NF; ++i) if ($i == "--name") { print $(i + 1); exit }
        n = split($1, a, "/"); print a[n] " " $2 }') || continue
      [ -n "$name" ] || continue
      if [ -z "${peak[$name]:-}" ] || [ "$hwm" -gt "${peak[$name]}" ]; then peak[$name]=$hwm; fi
    done
    sleep 0.5
  done
  for n in "${!peak[@]}"; do echo "$n ${peak[$n]}"; done
}

run_eval() {  # JOBS OUT: runs the episodes, prints the wall time in seconds
  local start end
  start=$(date +%s.%N)
  "$BUILD/bin/exg" eval --episodes "$EPISODES" --seed "$SEED" --reposer mpc --jobs "$1" --out "$2" >"$2.summary" 2>/dev/null &
  local pid=$!
  [ "$1" = 1 ] && watch_rss $pid >"$work/rss.txt" &
  local watcher=$!
  wait $pid
  wait $watcher 2>/dev/null || true
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { print b - a }'
}

echo "episodes: $EPISODES with 1 job, then with 2 (reposer_mpc, bringup/demo.yaml)" >&2
t1=$(run_eval 1 "$work/j1.jsonl")
t2=$(run_eval 2 "$work/j2.jsonl")
python3 - "$work" "$t1" "$t2" "$EPISODES" "$ROWS" <<'EOF'
import json, statistics, sys
work, t1, t2, n, rows_path = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
eps = [e for e in map(json.loads, open(f"{work}/j1.jsonl")) if "provenance" not in e]  # results, not what ran
rows = []
def row(figure, value, unit, **extra):
    rows.append({"group": "episode", "figure": figure, "value": value, "unit": unit, **extra})
stages = sorted({s for e in eps for s in e["stage_seconds"]})
# An episode's stage time is the sum over its repeats (each push step proposes, plans, ...).
med = {s: statistics.median(e["stage_seconds"].get(s, 0.0) for e in eps) for s in stages}
total = statistics.median(sum(e["stage_seconds"].values()) for e in eps)
successes = sum(e["success"] for e in eps)
row("episode wall time (sum of stages)", total, "s", note=f"{successes}/{len(eps)} grasped")
slowest = max(med, key=med.get)
for s in sorted(stages, key=lambda s: -med[s]):
    row(f"  stage {s}", med[s], "s", **({"note": "slowest stage"} if s == slowest else {}))
per_min_1, per_min_2 = 60 * n / t1, 60 * n / t2
row("episodes per minute, 1 job", per_min_1, "ep/min", note=f"{n} episodes in {t1:.0f} s, process start included")
row("episodes per minute, 2 jobs", per_min_2, "ep/min", baseline="1 job", baseline_value=per_min_1,
    note=f"{n} episodes in {t2:.0f} s")
for line in sorted(open(f"{work}/rss.txt")):
    name, kib = line.rsplit(" ", 1)
    rows.append({"group": "memory", "figure": f"peak RSS {name.strip()}", "value": int(kib) / 1024, "unit": "MiB"})
with open(rows_path, "a") as f:
    for r in rows:
        f.write(json.dumps(r) + "\n")
EOF
