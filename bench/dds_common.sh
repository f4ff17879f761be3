# Helpers of the DDS benches (bench/dds.sh, bench/security.sh): runtime/dds's round
# trip and rate through exg_bench_dds, medians, rows of the bench table, rounds that
# take turns. Expects $exg (the bench binary), $ROWS, $GROUP, $SECS, $LAT_SECS.

median() { sort -g | awk '{a[NR]=$1} END {if (NR == 0) print "NaN"; else print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
stop() { kill "$1" 2>/dev/null || true; wait "$1" 2>/dev/null || true; }

exg_rtt() {  # SIZE [--fixed]: median round trip through runtime/dds, us
  "$exg" pong --size "$1" ${2:-} --duration $((LAT_SECS + 4)) &
  local pong=$!
  "$exg" ping --size "$1" ${2:-} --duration "$LAT_SECS" | grep -o 'median [0-9.]*' | grep -o '[0-9.]*' || echo NaN
  stop $pong
}

exg_rate() {  # SIZE [--fixed]: mean rate through runtime/dds, samples/s; NaN when delivery stalled
  # (what arrived came within less than half the publisher's run)
  local log
  log=$(mktemp)
  "$exg" sub --size "$1" ${2:-} --duration $((SECS + 3)) >"$log" &
  local sub=$!
  "$exg" pub --size "$1" ${2:-} --duration "$SECS" || true
  wait $sub || true
  awk -v secs="$SECS" '/ window / { for (i = 1; i <= NF; ++i) { if ($i == "window") w = $(i + 1); if ($i == "rate") r = $(i + 1) } }
       END { print (w != "" && w >= secs / 2) ? r : "NaN" }' "$log"
  rm -f "$log"
}

row() {  # FIGURE VALUE UNIT BASELINE BASELINE_VALUE TARGET_KEY TARGET [NOTE]
  local target=""
  [ -n "$6" ] && target=",\"$6\":$7"
  local note=""
  [ -n "${8:-}" ] && note=",\"note\":\"$8\""
  printf '{"group":"%s","figure":"%s","value":%s,"unit":"%s","baseline":"%s","baseline_value":%s%s%s}\n' \
    "$GROUP" "$1" "$(nan_to_null "$2")" "$3" "$4" "$(nan_to_null "$5")" "$target" "$note" >>"$ROWS"
}
nan_to_null() { case "$1" in NaN|nan|"") echo null ;; *) echo "$1" ;; esac; }
label() { awk -v s="$1" 'BEGIN { if (s >= 1048576) printf "%g MiB", s / 1048576; else if (s >= 1024) printf "%g KiB", s / 1024; else printf "%d B", s }'; }

take_turns() {  # N BASELINE OURS SIZE: N rounds, the two taking turns (so both see the same
  # background load); sets base and ours to their medians
  local a=() b=()
  for _ in $(seq "$1"); do
    a+=("$("$2" "$4")")
    b+=("$("$3" "$4")")
  done
  # (every round NaN: a NaN median, not an empty grep's exit status under pipefail)
  base=$(printf '%s\n' "${a[@]}" | { grep -v NaN || true; } | median)
  ours=$(printf '%s\n' "${b[@]}" | { grep -v NaN || true; } | median)
}
