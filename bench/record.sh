#!/usr/bin/env bash
# Recording figures for `make bench`: what `exg eval --record` costs (the same EPISODES
# seeded reposer_mpc episodes without and with a recording each, one job; episodes per
# minute, the ratio, the file size per episode, and whether every result line is the
# same), and whether `exg bag play` holds 10 Hz of full-size clouds (the sim's clouds
# recorded at the rate it renders them, about 2.5 Hz here, played back sped up to
# 10 Hz onto a domain of its own and measured there with `exg topic hz`).
#   bash bench/record.sh [ROWS.jsonl]     (EPISODES=6, SEED=5000, DOMAIN=150)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
EXG=$BUILD/bin/exg
EPISODES=${EPISODES:-6}
SEED=${SEED:-5000}
DOMAIN=${DOMAIN:-150}
ROWS=${1:-/dev/null}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

timed_eval() {  # OUT [ARGS...]: runs the episodes, prints the wall time in seconds
  local out=$1 start end
  shift
  start=$(date +%s.%N)
  "$EXG" eval --episodes "$EPISODES" --seed "$SEED" --reposer mpc --domain-base "$DOMAIN" --out "$out" "$@" >/dev/null 2>&1
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { print b - a }'
}

echo "record: $EPISODES episodes without a recording, then with one each" >&2
t_plain=$(timed_eval "$work/plain.jsonl")
t_rec=$(timed_eval "$work/rec.jsonl" --record "$work/rec")

echo "record: the sim's clouds, recorded for 8 s and played back at 10 Hz" >&2
EXG_DOMAIN=$DOMAIN "$EXG" launch bringup/sim.yaml publish_rate_hz:=10 >"$work/sim.log" 2>&1 &
sim=$!
until EXG_DOMAIN=$DOMAIN "$EXG" lifecycle get sim --timeout 1 2>/dev/null | grep -q active; do sleep 0.5; done
EXG_DOMAIN=$DOMAIN "$EXG" bag record exg/sim/points -o "$work/clouds.mcap" --duration 8 2>"$work/record.log"
kill -INT $sim
wait $sim || true
"$EXG" bag info "$work/clouds.mcap" >"$work/info.txt"
recorded_hz=$(awk '$1 == "exg/sim/points" {print $5}' "$work/info.txt")
play_domain=$((DOMAIN + 1))
EXG_DOMAIN=$play_domain "$EXG" topic hz exg/sim/points --duration 5 --wait 10 >"$work/hz.txt" 2>&1 &
hz=$!
EXG_DOMAIN=$play_domain "$EXG" bag play "$work/clouds.mcap" --wait 10 --loop \
  --rate "$(awk -v r="$recorded_hz" 'BEGIN { print 10 / r }')" >"$work/play.log" 2>&1 &
play=$!
wait $hz || true
kill -INT $play
wait $play || true

python3 - "$work" "$t_plain" "$t_rec" "$EPISODES" "$ROWS" <<'PY'
import json, os, re, statistics, sys
work, t_plain, t_rec, n, rows_path = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
def results(name):
    drop = {"stage_seconds", "job", "interruptions", "recording"}
    out = {}
    for line in open(f"{work}/{name}.jsonl"):
        e = json.loads(line)
        if "provenance" in e:
            continue
        for a in e.get("actions", []):
            a.pop("decision_s", None)
        out[e["seed"]] = {k: v for k, v in e.items() if k not in drop}
    return out
plain, rec = results("plain"), results("rec")
same = sum(plain[s] == rec.get(s) for s in plain)
sizes = [os.path.getsize(f"{work}/rec/{f}") / 2**20 for f in os.listdir(f"{work}/rec") if f.endswith(".mcap")]
rows = []
def row(figure, value, unit, **extra):
    rows.append({"group": "record", "figure": figure, "value": value, "unit": unit, **extra})
per_min_plain, per_min_rec = 60 * n / t_plain, 60 * n / t_rec
row("episodes per minute, no recording", per_min_plain, "ep/min", note=f"{n} episodes in {t_plain:.0f} s, reposer_mpc")
row("episodes per minute, --record", per_min_rec, "ep/min", baseline="no recording", baseline_value=per_min_plain,
    ratio_min=0.95, note=f"results identical seed by seed: {same}/{len(plain)}")
row("recording size per episode (median)", statistics.median(sizes), "MiB", note=f"{len(sizes)} files, zstd")
hz = re.findall(r"average rate: ([0-9.]+)", open(f"{work}/hz.txt").read())
recorded = re.search(r"exg/sim/points +\S+ +(\d+) msgs +([0-9.]+) Hz", open(f"{work}/info.txt").read())
size = re.search(r"exg/sim/points .* Hz +([0-9.]+) MiB", open(f"{work}/info.txt").read())
if hz and recorded:
    row("bag play, full clouds at 10 Hz", float(hz[-1]), "Hz", baseline="asked", baseline_value=10.0, ratio_min=0.95,
        note=f"{recorded.group(1)} clouds recorded at {recorded.group(2)} Hz, "
             f"{float(size.group(1)) * 1024 / int(recorded.group(1)):.0f} KiB each, looped")
with open(rows_path, "a") as f:
    for r in rows:
        f.write(json.dumps(r) + "\n")
for r in rows:
    print(r, file=sys.stderr)
PY
