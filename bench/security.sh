#!/usr/bin/env bash
# DDS Security's cost for `make bench`: runtime/dds's round trip and throughput with
# security on (a keystore made here with `exg security`, the governance every exgrasp
# system uses: discovery, liveliness and data encrypted, messages signed) against the
# same without it, the two taking turns in one run (so both see the same background
# load); medians of rounds, as bench/dds.sh measures. Then whole reposer_mpc episodes
# (bringup/demo.yaml, a process per component, system start included) secured against
# not, rounds alternated.
#   bash bench/security.sh [ROWS.jsonl]     (SIZES="12 409600", EPISODES=4 (0: none), SEED=6000, EPISODE_ROUNDS=2)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
ROUNDS=${ROUNDS:-3}
SECS=${SECS:-2}
LAT_ROUNDS=${LAT_ROUNDS:-5}
LAT_SECS=${LAT_SECS:-1}
ROWS=${1:-/dev/null}
read -r -a sizes <<<"${SIZES:-12 409600}"
export EXG_DOMAIN=${EXG_DOMAIN:-78}
# Both sides without topic discovery endpoints, as a secured participant always is
# (runtime/dds turns them off under EXG_SECURITY): the two differ in security alone.
export CYCLONEDDS_URI="${CYCLONEDDS_URI:-file://$PWD/bringup/cyclonedds.xml},<Discovery><EnableTopicDiscoveryEndpoints>false</EnableTopicDiscoveryEndpoints></Discovery>"
exg=$BUILD/bin/exg_bench_dds
GROUP=security
# shellcheck source=bench/dds_common.sh
source bench/dds_common.sh

keys=$(mktemp -d)
trap 'rm -rf "$keys"' EXIT
"$BUILD/bin/exg" security create-keystore "$keys/k" >/dev/null
"$BUILD/bin/exg" security create-enclave "$keys/k" bench --all-topics >/dev/null
"$BUILD/bin/exg" security create-enclave "$keys/k" cli --all-topics >/dev/null
"$BUILD/bin/exg" security create-enclave "$keys/k" --launch bringup/demo.yaml >/dev/null

secure_rtt() { EXG_SECURITY=$keys/k EXG_ENCLAVE=bench exg_rtt "$1"; }
secure_rate() { EXG_SECURITY=$keys/k EXG_ENCLAVE=bench exg_rate "$1"; }

echo "security: round trip ($LAT_ROUNDS rounds of ${LAT_SECS} s) and throughput ($ROUNDS rounds of ${SECS} s), on against off" >&2
for size in "${sizes[@]}"; do
  take_turns "$LAT_ROUNDS" exg_rtt secure_rtt "$size"
  row "round trip $(label "$size"), DDS Security on" "$ours" us "security off" "$base" "" ""
  echo "  round trip $(label "$size"): security on $ours us, off $base us" >&2
done
for size in "${sizes[@]}"; do
  take_turns "$ROUNDS" exg_rate secure_rate "$size"
  mbs=$(awk -v r="$ours" -v s="$size" 'BEGIN { if (r == "NaN") print "stalled: samples came in one burst"; else printf "%.0f MB/s", r * s / 1e6 }')
  row "throughput $(label "$size"), DDS Security on" "$ours" samples/s "security off" "$base" "" "" "$mbs"
  echo "  throughput $(label "$size"): security on $ours/s ($mbs), off $base/s" >&2
done

EPISODES=${EPISODES:-4}
SEED=${SEED:-6000}
EPISODE_ROUNDS=${EPISODE_ROUNDS:-2}
[ "$EPISODES" -gt 0 ] || exit 0
timed_eval() {  # NAME [VAR=VALUE...]: the wall time of exg eval's EPISODES episodes, s
  local name=$1 start end
  shift
  start=$(date +%s.%N)
  if ! env "$@" "$BUILD/bin/exg" eval --episodes "$EPISODES" --seed "$SEED" --reposer mpc --domain-base "$EXG_DOMAIN" \
    --out "$keys/$name.jsonl" >"$keys/$name.log" 2>&1; then
    echo "security: the $name run failed:" >&2
    tail -20 "$keys/$name.log" >&2
    return 1
  fi
  end=$(date +%s.%N)
  rm -f "$keys/$name.jsonl"*
  awk -v a="$start" -v b="$end" 'BEGIN { print b - a }'
}
on=() off=()
for r in $(seq "$EPISODE_ROUNDS"); do
  echo "security: round $r of $EPISODE_ROUNDS: $EPISODES episodes without security, then with" >&2
  t=$(timed_eval off EXG_SECURITY=) || exit 1
  off+=("$t")
  t=$(timed_eval on EXG_SECURITY="$keys/k") || exit 1
  on+=("$t")
done
per_minute() { awk -v n="$EPISODES" '{ print 60 * n / $1 }'; }
ours=$(printf '%s\n' "${on[@]}" | per_minute | median)
base=$(printf '%s\n' "${off[@]}" | per_minute | median)
row "episodes a minute, DDS Security on" "$ours" episodes/min "security off" "$base" "" "" \
  "$EPISODES reposer_mpc episodes from seed $SEED, system start included"
echo "  episodes: security on $ours a minute, off $base" >&2
