#!/usr/bin/env bash
# The long run: EPISODES (500) seeded episodes of the demo system (a process per
# component) in one exg eval, recording every process's resident memory after each
# episode (exg eval --memory). A process that leaks grows; each must stay within
# 10% of its RSS after the first WARMUP (50) episodes. Prints a table and writes it
# with the figures to out/soak/summary.txt and out/soak/summary.json.
#   bash bench/soak.sh        (EPISODES=500 WARMUP=50 REPOSER=mpc SEED=20000)
#   make soak
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
EPISODES=${EPISODES:-500}
WARMUP=${WARMUP:-50}
REPOSER=${REPOSER:-mpc}
SEED=${SEED:-20000}
OUT=${OUT:-out/soak}
mkdir -p "$OUT"
rm -f "$OUT/results.jsonl" "$OUT/memory.jsonl"
export PATH=$PWD/$BUILD/bin:$PATH

start=$(date +%s)
exg eval --episodes "$EPISODES" --seed "$SEED" --reposer "$REPOSER" --out "$OUT/results.jsonl" \
  --memory "$OUT/memory.jsonl" --domain-base 180 | tee "$OUT/eval.txt"
wall=$(( $(date +%s) - start ))

python3 - "$OUT" "$WARMUP" "$wall" "$REPOSER" <<'PY'
import json, sys
out, warmup, wall, reposer = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
rows = [json.loads(l) for l in open(f"{out}/memory.jsonl")]
n = len(rows)
if n <= warmup:
    sys.exit(f"only {n} episodes recorded; the soak needs more than WARMUP={warmup}")
at = {r["episodes"]: r["rss_kib"] for r in rows}
base, last = at[warmup], rows[-1]["rss_kib"]
lines = [f"{n} episodes ({reposer}) in {wall} s; RSS after episode {warmup} vs after episode {n} and the most after {warmup}",
         f"{'process':28} {'after ' + str(warmup):>12} {'at the end':>12} {'max':>12} {'end/after':>10}  within 10%"]
figures, ok_all = {}, True
for name in sorted(base):
    later = [r["rss_kib"][name] for r in rows if r["episodes"] > warmup and name in r["rss_kib"]]
    if name not in last or not later:
        lines.append(f"{name:28} {base[name]:>9} KiB  (not running at the end: restarted?)")
        ok_all = False
        continue
    peak, ratio = max(later), last[name] / base[name]
    ok = peak <= 1.10 * base[name]
    ok_all &= ok
    figures[name] = {"after_warmup_kib": base[name], "end_kib": last[name], "max_kib": peak, "ratio": ratio, "ok": ok}
    lines.append(f"{name:28} {base[name]:>8} KiB {last[name]:>8} KiB {peak:>8} KiB {ratio:>10.3f}  {'yes' if ok else 'NO'}")
lines.append("every process within 10%" if ok_all else "SOME PROCESS GREW MORE THAN 10%")
text = "\n".join(lines)
print(text)
open(f"{out}/summary.txt", "w").write(text + "\n")
json.dump({"episodes": n, "warmup": warmup, "wall_s": wall, "reposer": reposer, "processes": figures, "ok": ok_all},
          open(f"{out}/summary.json", "w"), indent=1)
sys.exit(0 if ok_all else 1)
PY
