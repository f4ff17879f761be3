#!/usr/bin/env bash
# DDS figures for `make bench`: round-trip latency and throughput of runtime/dds
# against ddsperf, the same sizes in the same run, alternating the two so both see
# the same background load; then the fixed-size types over Cyclone's iceoryx shared
# memory (iox-roudi started here) against the same types over loopback. Each figure
# is the median over its rounds of each round's figure: latency LAT_ROUNDS rounds of
# LAT_SECS s (short and many: two cores make a round's scheduling luck matter),
# throughput ROUNDS rounds of SECS s.
#   bash bench/dds.sh [ROWS.jsonl]     (sizes: SIZES="12 65536 409600 4194304")
# ddsperf runs ping/pong and sub in waitset mode, as runtime/dds delivers through a
# waitset on the component's executor thread.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
ROUNDS=${ROUNDS:-3}
SECS=${SECS:-2}
LAT_ROUNDS=${LAT_ROUNDS:-5}
LAT_SECS=${LAT_SECS:-1}
ROWS=${1:-/dev/null}
read -r -a sizes <<<"${SIZES:-12 65536 409600 4194304}"
export EXG_DOMAIN=${EXG_DOMAIN:-77}
LOOPBACK=file://$PWD/bringup/cyclonedds.xml
SHM=file://$PWD/bench/cyclonedds-shm.xml
export CYCLONEDDS_URI=$LOOPBACK
exg=$BUILD/bin/exg_bench_dds

GROUP=dds
# shellcheck source=bench/dds_common.sh
source bench/dds_common.sh

ddsperf_rtt() {  # median of ddsperf's per-second 50% round trips, us
  # (ddsperf prints half the round trip, (now - ping's timestamp) / 2: doubled here;
  # its first second, the warm-up, is left out. Only the figure after "50%" is taken:
  # until 2026-12-18 the "50" of "50%" went into the median too, which made ddsperf's
  # large round trips look about half what they are.)
  ddsperf -i "$EXG_DOMAIN" -D $((LAT_SECS + 4)) pong waitset >/dev/null 2>&1 &
  local pong=$!
  sleep 0.3
  ddsperf -i "$EXG_DOMAIN" -D $((LAT_SECS + 2)) ping size "$1" waitset 2>/dev/null |
    grep -o ' 50% [0-9.]*us' | tail -n +2 | awk '{ sub(/us$/, "", $2); print 2 * $2 }' | median
  stop $pong
}

ddsperf_rate() {  # ddsperf sub's mean rate between its first and last report, samples/s
  local log
  log=$(mktemp)
  ddsperf -i "$EXG_DOMAIN" -D $((SECS + 3)) sub waitset >"$log" 2>/dev/null &
  local sub=$!
  sleep 0.3
  ddsperf -i "$EXG_DOMAIN" -D $((SECS + 1)) pub size "$1" >/dev/null 2>&1 || true
  stop $sub
  awk '/ size [0-9]+ total / { for (i = 1; i <= NF; ++i) if ($i == "total") n[++k] = $(i + 1); t[k] = $2 }
       END { if (k >= 2 && t[k] > t[1]) print (n[k] - n[1]) / (t[k] - t[1]); else print "NaN" }' "$log"
  rm -f "$log"
}

# The fixed-size types over loopback and over shared memory.
loopback_rtt() { CYCLONEDDS_URI=$LOOPBACK exg_rtt "$1" --fixed; }
shm_rtt() { CYCLONEDDS_URI=$SHM exg_rtt "$1" --fixed; }
loopback_rate() { CYCLONEDDS_URI=$LOOPBACK exg_rate "$1" --fixed; }
shm_rate() { CYCLONEDDS_URI=$SHM exg_rate "$1" --fixed; }

echo "dds: latency ($LAT_ROUNDS rounds of ${LAT_SECS} s) and throughput ($ROUNDS rounds of ${SECS} s) against ddsperf" >&2
for size in "${sizes[@]}"; do
  take_turns "$LAT_ROUNDS" ddsperf_rtt exg_rtt "$size"
  row "round trip $(label "$size")" "$ours" us ddsperf "$base" ratio_max 1.2
  echo "  round trip $(label "$size"): exgrasp $ours us, ddsperf $base us" >&2
done
for size in "${sizes[@]}"; do
  take_turns "$ROUNDS" ddsperf_rate exg_rate "$size"
  mbs=$(awk -v r="$ours" -v s="$size" 'BEGIN { printf "%.0f MB/s", r * s / 1e6 }')
  # What separates the typed row from ddsperf's sub, which counts samples without
  # reading them: each sample is read into a message, one copy more (the borrowed rows
  # below read in place, as ddsperf does).
  [ "$size" -ge 65536 ] && mbs="$mbs; read into a message: a copy of each that ddsperf's sub does not make"
  row "throughput $(label "$size")" "$ours" samples/s ddsperf "$base" ratio_min 0.9 "$mbs"
  echo "  throughput $(label "$size"): exgrasp $ours/s ($mbs), ddsperf $base/s" >&2
done

# The same with pong and sub taking each sample in place (dds::Borrowed, as
# perception takes clouds; pong writes the view it got straight back): a typed
# program's closest match to ddsperf's pong, which writes back the sample as it came.
borrowed_rtt() { exg_rtt "$1" --borrowed; }
borrowed_rate() { exg_rate "$1" --borrowed; }
for size in "${sizes[@]}"; do
  [ "$size" -ge 65536 ] || continue
  take_turns "$LAT_ROUNDS" ddsperf_rtt borrowed_rtt "$size"
  row "round trip $(label "$size"), borrowed" "$ours" us ddsperf "$base" ratio_max 1.2
  echo "  round trip $(label "$size") borrowed: exgrasp $ours us, ddsperf $base us" >&2
done
for size in "${sizes[@]}"; do
  [ "$size" -ge 65536 ] || continue
  take_turns "$ROUNDS" ddsperf_rate borrowed_rate "$size"
  mbs=$(awk -v r="$ours" -v s="$size" 'BEGIN { printf "%.0f MB/s", r * s / 1e6 }')
  row "throughput $(label "$size"), borrowed" "$ours" samples/s ddsperf "$base" ratio_min 0.9 "$mbs"
  echo "  throughput $(label "$size") borrowed: exgrasp $ours/s ($mbs), ddsperf $base/s" >&2
done

# What a copy costs here: a typed round trip copies the payload twice more than
# ddsperf's (whose pong writes back the received sample as it came, while runtime/dds
# reads it into the message and serialises the message again).
for size in 409600 4194304; do
  gbs=$("$exg" memcpy --size "$size" --duration 1 | grep -o 'memcpy [0-9.]*' | grep -o '[0-9.]*')
  two=$(awk -v g="$gbs" -v s="$size" 'BEGIN { printf "two copies: %.0f us", 2 * s / (g * 1e3) }')
  row "memcpy $(label "$size")" "$gbs" GB/s "" NaN "" "" "$two"
  echo "  memcpy $(label "$size"): $gbs GB/s ($two)" >&2
done

# Large samples under Cyclone's default message and socket-buffer sizes, against
# bringup/cyclonedds.xml's (the rows above): both programs, as before the settings.
default_sizes=$(mktemp --suffix=.xml)
sed '/<MaxMessageSize>/d; /<FragmentSize>/d; /<SocketReceiveBufferSize/d; /<SocketSendBufferSize/d' bringup/cyclonedds.xml >"$default_sizes"
default_ddsperf_rtt() { CYCLONEDDS_URI=file://$default_sizes ddsperf_rtt "$1"; }
default_exg_rtt() { CYCLONEDDS_URI=file://$default_sizes exg_rtt "$1"; }
echo "dds: large samples with Cyclone's default message and socket-buffer sizes" >&2
for size in 409600 4194304; do
  take_turns "$LAT_ROUNDS" default_ddsperf_rtt default_exg_rtt "$size"
  row "round trip $(label "$size"), Cyclone's default sizes" "$ours" us ddsperf "$base" "" ""
  echo "  round trip $(label "$size") with default sizes: exgrasp $ours us, ddsperf $base us" >&2
done
rm -f "$default_sizes"

# Shared memory: the fixed-size types, keep last 16, with and without iceoryx.
if ! command -v iox-roudi >/dev/null; then
  row "shared memory (iceoryx)" NaN "" "" NaN "" "" "not run: iox-roudi missing (Debian package iceoryx)"
  exit 0
fi
roudi_log=$(mktemp)
iox-roudi -c bench/roudi.toml >"$roudi_log" 2>&1 &
roudi=$!
trap 'stop $roudi; rm -f "$roudi_log"' EXIT
sleep 1
if ! kill -0 $roudi 2>/dev/null; then
  row "shared memory (iceoryx)" NaN "" "" NaN "" "" "not run: iox-roudi did not start ($(head -c 120 "$roudi_log" | tr -d '"\n'))"
  exit 0
fi
echo "dds: fixed-size types over iceoryx shared memory against loopback" >&2
for size in "${sizes[@]}"; do
  take_turns "$LAT_ROUNDS" loopback_rtt shm_rtt "$size"
  row "round trip $(label "$size"), fixed type, shared memory" "$ours" us "same over loopback" "$base" "" ""
  echo "  round trip $(label "$size") fixed: shared memory $ours us, loopback $base us" >&2
done
for size in "${sizes[@]}"; do
  take_turns "$ROUNDS" loopback_rate shm_rate "$size"
  mbs=$(awk -v r="$ours" -v s="$size" 'BEGIN { if (r == "NaN") print "stalled: samples came in one burst"; else printf "%.0f MB/s", r * s / 1e6 }')
  row "throughput $(label "$size"), fixed type, shared memory" "$ours" samples/s "same over loopback" "$base" "" "" "$mbs"
  echo "  throughput $(label "$size") fixed: shared memory $ours/s, loopback $base/s" >&2
done

# The cloud path: a sequence type (not fixed-size, as clouds are) taken in place
# (dds::Borrowed, as perception takes clouds), with EXG_SHM=1 (shared memory turned on
# as a user turns it on) against loopback. Cyclone serialises the sample into the
# chunk and the reader reads it there; the memcpy rows above give the copy bandwidth.
loopback_seq_rtt() { CYCLONEDDS_URI=$LOOPBACK exg_rtt "$1" --borrowed; }
shm_seq_rtt() { EXG_SHM=1 CYCLONEDDS_URI=$LOOPBACK exg_rtt "$1" --borrowed; }
loopback_seq_rate() { CYCLONEDDS_URI=$LOOPBACK exg_rate "$1" --borrowed; }
shm_seq_rate() { EXG_SHM=1 CYCLONEDDS_URI=$LOOPBACK exg_rate "$1" --borrowed; }
echo "dds: a sequence type (as clouds), borrowed, over shared memory (EXG_SHM=1) against loopback" >&2
for size in 65536 409600 4194304; do
  take_turns "$LAT_ROUNDS" loopback_seq_rtt shm_seq_rtt "$size"
  limit=""  # the goal: a 4 MiB round trip under 2 ms
  [ "$size" = 4194304 ] && limit=2000
  row "round trip $(label "$size"), sequence type (as clouds), shared memory" "$ours" us "same over loopback" "$base" \
    "${limit:+max}" "$limit"
  echo "  round trip $(label "$size") sequence: shared memory $ours us, loopback $base us" >&2
done
for size in 409600 4194304; do
  take_turns "$ROUNDS" loopback_seq_rate shm_seq_rate "$size"
  mbs=$(awk -v r="$ours" -v s="$size" 'BEGIN { if (r == "NaN") print "stalled: samples came in one burst"; else printf "%.0f MB/s", r * s / 1e6 }')
  row "throughput $(label "$size"), sequence type (as clouds), shared memory" "$ours" samples/s "same over loopback" "$base" "" "" "$mbs"
  echo "  throughput $(label "$size") sequence: shared memory $ours/s, loopback $base/s" >&2
done
