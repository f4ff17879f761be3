#!/usr/bin/env bash
# ctest fixture of shared_memory_test: `start` runs iox-roudi with bringup/roudi.toml
# unless one runs already, `stop` ends the one `start` started. RouDi outlives the test
# because it sends SIGTERM to every process still registered with it when it stops.
#   roudi_fixture.sh start|stop IOX_ROUDI SOURCE_DIR
set -euo pipefail
roudi=$2
src=$3
pidfile=${TMPDIR:-/tmp}/exg_test_roudi.pid
log=${TMPDIR:-/tmp}/exg_test_roudi.log
case "$1" in
start)
  [ -x "$roudi" ] || { echo "iox-roudi not found ($roudi): install Debian's iceoryx (scripts/install-deps.sh)" >&2; exit 1; }
  setsid "$roudi" -c "$src/bringup/roudi.toml" </dev/null >"$log" 2>&1 &
  pid=$!
  for _ in $(seq 200); do  # up to 20 s
    if grep -q "RouDi is ready for clients" "$log"; then echo "$pid" >"$pidfile"; exit 0; fi
    if ! kill -0 "$pid" 2>/dev/null; then
      # One already runs (its lock is held): the test uses that one and it is left alone.
      if grep -qi "already running\|lock" "$log"; then exit 0; fi
      echo "iox-roudi ended at start:" >&2; cat "$log" >&2; exit 1
    fi
    sleep 0.1
  done
  echo "iox-roudi did not come up in 20 s:" >&2; cat "$log" >&2; exit 1
  ;;
stop)
  [ -f "$pidfile" ] || exit 0
  pid=$(cat "$pidfile")
  rm -f "$pidfile"
  kill -INT "$pid" 2>/dev/null || exit 0
  for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || exit 0; sleep 0.1; done
  kill -KILL "$pid" 2>/dev/null || true
  ;;
*) echo "usage: roudi_fixture.sh start|stop IOX_ROUDI SOURCE_DIR" >&2; exit 2 ;;
esac
