#!/usr/bin/env bash
# Fuzzes the launch-file parser, point-cloud perception and the CDR reader of every
# message type with libFuzzer for a bounded time each (FUZZ_SECONDS, default 60),
# starting from the corpus kept in tests/fuzz/<target>/. The build (build-fuzz/) is clang with ASan and UBSan.
# New inputs go to out/fuzz/<target>/ (not into the kept corpus); a crash leaves
# its input in out/fuzz/ and fails the script.
#   bash scripts/fuzz.sh            # all three targets
#   FUZZ_SECONDS=600 bash scripts/fuzz.sh perception_fuzz
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${FUZZ_BUILD:-build-fuzz}
SECONDS_EACH=${FUZZ_SECONDS:-60}
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(launch_fuzz perception_fuzz cdr_fuzz)

FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g"
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEXG_FUZZ=ON -DEXG_BENCH=OFF -DEXG_DEBUG_INFO="${DEBUG_INFO:-full}" \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_FLAGS="$FLAGS" -DCMAKE_CXX_FLAGS="$FLAGS" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build "$BUILD" -j"$(nproc)" --target "${TARGETS[@]}"

# Leaks in the libraries under test would be bugs, but yaml-cpp and PCL keep
# static caches that LSan reports at exit: leak checking stays off.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for t in "${TARGETS[@]}"; do
  corpus=tests/fuzz/${t%_fuzz}
  found=out/fuzz/${t%_fuzz}
  mkdir -p "$found"
  echo "== $t: $SECONDS_EACH s from $(ls "$corpus" | wc -l) inputs in $corpus"
  log=out/fuzz/$t.log
  status=0
  "$BUILD/bin/$t" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=4096 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix=out/fuzz/"$t"- "$found" "$corpus" >"$log" 2>&1 || status=$?
  grep -E "^(#|==|INFO: seed|stat::|SUMMARY|.*ERROR)" "$log" | tail -25
  if [ "$status" -ne 0 ]; then
    # The why (an uncaught exception, a sanitizer's report, the stack) is in the lines
    # that are not libFuzzer's progress.
    grep -vE "^#[0-9]+" "$log" | tail -60 >&2
    echo "$t failed (exit $status); the input is in out/fuzz/, the whole log in $log" >&2
    exit "$status"
  fi
done
