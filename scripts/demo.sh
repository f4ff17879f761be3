#!/usr/bin/env bash
# `make demo`: the whole system (bringup/demo.yaml, one process per component under the
# lifecycle manager) on a few seeded boxes, each too wide to grasp as it lies:
# reposer_mpc, the best reposer there is, pushes and tilts each into a graspable pose
# and grasps it, every episode recorded (MCAP); then the same boxes with no re-posing,
# the baseline, for contrast. Ends with the two reports and how to watch a recording.
#   DEMO_EPISODES (default 3), DEMO_SEED (default 0), DEMO_REPOSER (default mpc),
#   EXG_DOMAIN (default 0)
set -euo pipefail
BUILD=${BUILD:-build}
EXG="$BUILD/bin/exg"
OUT=out/demo
EPISODES=${DEMO_EPISODES:-3}
SEED=${DEMO_SEED:-0}
REPOSER=${DEMO_REPOSER:-mpc}
DOMAIN=${EXG_DOMAIN:-0}
mkdir -p "$OUT"
rm -rf "$OUT/results.jsonl" "$OUT/baseline.jsonl" "$OUT/recordings"

echo "== reposer_$REPOSER on $EPISODES boxes (seeds $SEED..$((SEED + EPISODES - 1))), recorded"
"$EXG" eval --episodes "$EPISODES" --seed "$SEED" --reposer "$REPOSER" --domain-base "$DOMAIN" \
  --record "$OUT/recordings" --out "$OUT/results.jsonl"
echo
echo "== the baseline on the same boxes: grasp detection alone, no re-posing"
"$EXG" eval --episodes "$EPISODES" --seed "$SEED" --reposer none --domain-base "$DOMAIN" \
  --out "$OUT/baseline.jsonl"
echo
"$EXG" report "$OUT/results.jsonl" --out "$OUT/report"
"$EXG" report "$OUT/baseline.jsonl" --out "$OUT/baseline_report" --frames 0
first=$(ls "$OUT"/recordings/*.mcap | head -1)
cat <<EOT

results:    $OUT/results.jsonl (baseline: $OUT/baseline.jsonl)
recordings: $OUT/recordings/ (one MCAP per episode)
  $EXG bag info $first
  open it in Foxglove (File > Open local file), or replay it onto DDS:
  $EXG bag play $first
report:     $OUT/report/index.html (each episode's start, pushes and lift as pictures)
live:       $EXG launch bringup/demo.yaml, and beside it $EXG view; then in Foxglove
            Open connection > Foxglove WebSocket > ws://localhost:8765
EOT
