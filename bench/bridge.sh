#!/usr/bin/env bash
# The Foxglove bridge's cost for `make bench`: the same EPISODES seeded reposer_mpc
# episodes on the demo system, one job, without the bridge and then with it in the
# system and a Foxglove ws-protocol client (tests/js/check_bridge.mjs --all)
# subscribed to every channel it advertises; episodes per minute, the ratio, what
# the client received, and whether every result line is the same.
#   bash bench/bridge.sh [ROWS.jsonl]     (EPISODES=6, SEED=5000, DOMAIN=152, PORT=18765)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
EXG=$BUILD/bin/exg
EPISODES=${EPISODES:-6}
SEED=${SEED:-5000}
DOMAIN=${DOMAIN:-152}
PORT=${PORT:-18765}
ROWS=${1:-/dev/null}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The demo system with the bridge in it (exg eval wants a quiet domain: the bridge
# comes up with the system, not beside it).
cat >"$work/demo_view.yaml" <<YAML
launch:
  - include: {file: $PWD/bringup/demo.yaml}
  - container:
      name: foxglove_bridge_container
      components:
        - {type: foxglove_bridge::FoxgloveBridge, name: foxglove_bridge, state: active, params: {port: $PORT}}
YAML

timed_eval() {  # OUT [ARGS...]: runs the episodes, prints the wall time in seconds
  local out=$1 start end
  shift
  start=$(date +%s.%N)
  "$EXG" eval --episodes "$EPISODES" --seed "$SEED" --reposer mpc --domain-base "$DOMAIN" --out "$out" "$@" >/dev/null 2>&1
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { print b - a }'
}

echo "bridge: $EPISODES episodes without the bridge" >&2
t_plain=$(timed_eval "$work/plain.jsonl")
echo "bridge: $EPISODES episodes with the bridge and a client subscribed to everything" >&2
(
  # The client connects once the bridge listens, and counts until told to stop.
  until (echo >"/dev/tcp/127.0.0.1/$PORT") 2>/dev/null; do sleep 0.2; done
  exec node --experimental-websocket tests/js/check_bridge.mjs "ws://127.0.0.1:$PORT" --all --timeout 100000 >"$work/client.json"
) &
client=$!
t_view=$(timed_eval "$work/view.jsonl" --launch "$work/demo_view.yaml")
pkill -TERM -P $client node 2>/dev/null || kill -TERM $client 2>/dev/null || true
wait $client || true

python3 - "$work" "$t_plain" "$t_view" "$EPISODES" "$ROWS" <<'PY'
import json, sys
work, t_plain, t_view, n, rows_path = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
def results(name):
    drop = {"stage_seconds", "job", "interruptions"}
    out = {}
    for line in open(f"{work}/{name}.jsonl"):
        e = json.loads(line)
        if "provenance" in e:
            continue
        for a in e.get("actions", []):
            a.pop("decision_s", None)
        out[e["seed"]] = {k: v for k, v in e.items() if k not in drop}
    return out
plain, view = results("plain"), results("view")
same = sum(plain[s] == view.get(s) for s in plain)
try:
    client = json.load(open(f"{work}/client.json"))
except (OSError, ValueError):
    client = {"channels": [], "received": {"messages": 0, "bytes": 0}, "statuses": []}
dropped = [s["message"] for s in client.get("statuses", []) if "dropped" in s["message"]]
rows = []
def row(figure, value, unit, **extra):
    rows.append({"group": "bridge", "figure": figure, "value": value, "unit": unit, **extra})
per_min_plain, per_min_view = 60 * n / t_plain, 60 * n / t_view
row("episodes per minute, no bridge", per_min_plain, "ep/min", note=f"{n} episodes in {t_plain:.0f} s, reposer_mpc")
row("episodes per minute, bridge + client on every channel", per_min_view, "ep/min", baseline="no bridge",
    baseline_value=per_min_plain, ratio_min=0.9, note=f"results identical seed by seed: {same}/{len(plain)}")
row("bridge client: messages received", client["received"]["messages"], "messages",
    note=f"{len(client['channels'])} channels, {client['received']['bytes'] / 2**20:.0f} MiB, "
         f"{len(dropped)} drop reports")
with open(rows_path, "a") as f:
    for r in rows:
        f.write(json.dumps(r) + "\n")
print(f"bridge: {per_min_plain:.2f} ep/min without, {per_min_view:.2f} with ({per_min_view / per_min_plain:.3f}x); "
      f"{same}/{len(plain)} results identical; the client got {client['received']['messages']} messages "
      f"({client['received']['bytes'] / 2**20:.0f} MiB) on {len(client['channels'])} channels, {len(dropped)} drop reports",
      file=sys.stderr)
PY
