#!/usr/bin/env bash
# `make demo`: brings up bringup/demo.yaml, shows a short tour of the running
# system through the exg CLI, then keeps it running until Ctrl-C (or for
# DEMO_DURATION seconds when that is set).
set -euo pipefail
BUILD=${BUILD:-build}
EXG="$BUILD/bin/exg"
export EXG_DOMAIN=${EXG_DOMAIN:-0}

"$EXG" launch bringup/demo.yaml &
launcher=$!
trap 'kill -INT $launcher 2>/dev/null; wait $launcher' INT TERM

step() { printf '\n\033[1m$ exg %s\033[0m\n' "$*"; "$EXG" "$@" || true; }

for _ in $(seq 1 60); do
  [ "$("$EXG" lifecycle get listener --timeout 0.5 2>/dev/null)" = active ] && break
  sleep 0.5
done
step lifecycle list
step topic list -v
step topic echo exg/listener/heard --count 1
step topic hz exg/chatter --duration 2
step param list talker
step lifecycle swap talker talker_alt
step topic echo exg/chatter --count 1
printf '\nThe demo keeps running (domain %s). Try `%s topic echo exg/chatter` in another shell; Ctrl-C stops it.\n' \
  "$EXG_DOMAIN" "$EXG"

if [ -n "${DEMO_DURATION:-}" ]; then
  sleep "$DEMO_DURATION"
  kill -INT $launcher
fi
wait $launcher
