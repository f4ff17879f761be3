#!/usr/bin/env bash
# `make demo`: runs a few seeded episodes of the whole system (bringup/demo.yaml, one
# process per component under the lifecycle manager) with the best reposer there is,
# prints the summary and writes the report.
#   DEMO_EPISODES (default 5), DEMO_REPOSER (default none), EXG_DOMAIN (default 0)
set -euo pipefail
BUILD=${BUILD:-build}
EXG="$BUILD/bin/exg"
OUT=out/demo
mkdir -p "$OUT"
rm -f "$OUT/results.jsonl"
"$EXG" eval --episodes "${DEMO_EPISODES:-5}" --reposer "${DEMO_REPOSER:-none}" --launch bringup/demo.yaml \
  --domain-base "${EXG_DOMAIN:-0}" --out "$OUT/results.jsonl"
"$EXG" report "$OUT/results.jsonl" --out "$OUT/report"
echo "results: $OUT/results.jsonl"
