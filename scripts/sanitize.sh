#!/usr/bin/env bash
# The test suite under sanitizers, each in a build of its own:
#   bash scripts/sanitize.sh asan   # ASan + UBSan, every test but two (build-asan/)
#   bash scripts/sanitize.sh tsan   # TSan, the runtime's tests (build-tsan/)
# With no argument, both. Any report fails the test that triggered it.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc)}
MODES=("$@")
[ ${#MODES[@]} -gt 0 ] || MODES=(asan tsan)

# faults_test and two_hosts_test run whole systems through kills, stalls and a faulty
# network for many minutes: under ASan they take 15 of its 19 minutes of test time
# (twice the slowest other test) and exercise no code the other system tests do not;
# `make test` runs them. Left out here.
LONG_FAULT_RUNS="^(faults_test|two_hosts_test)$"

# The runtime (DDS, components, containers, launch) and its tests.
RUNTIME_TESTS="^(lifecycle_test|parameters_test|types_test|dds_test|component_test|container_test|launch_test|graph_test|liveliness_test)$"

for mode in "${MODES[@]}"; do
  case $mode in
    asan)
      build=build-asan
      # Eigen assumes malloc does not align under ASan and frees with its own aligned
      # free, while PCL (not instrumented) allocated with plain malloc: tell it the
      # truth, as the system's libraries were built.
      flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
      targets=(all)
      tests=""
      skip=$LONG_FAULT_RUNS
      # -O1, as ASan's authors advise: a heavy translation unit (exg eval's) compiles in
      # 35 s instead of 50 s at -O2, and the build is most of this mode's time.
      opt="-O1"
      # Third-party libraries (OSMesa, Cyclone's threads) keep allocations until
      # exit that LSan reports; leaks are watched by the long-run RSS check instead.
      export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1
      export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
      ;;
    tsan)
      build=build-tsan
      flags="-fsanitize=thread -fno-omit-frame-pointer"
      targets=(exg_demo exg_container lifecycle_test parameters_test types_test dds_test component_test container_test launch_test
               graph_test liveliness_test)
      tests=$RUNTIME_TESTS
      skip=""
      opt="-O2"
      export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/scripts/tsan.supp"
      ;;
    *) echo "unknown mode '$mode' (asan or tsan)" >&2; exit 2 ;;
  esac
  echo "== $mode: building $build"
  # The benchmarks' programs are not tests: not built here.
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEXG_DEBUG_INFO="${DEBUG_INFO:-full}" -DEXG_BENCH=OFF \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="$opt -g -DNDEBUG" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$opt -g -DNDEBUG" \
    -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
    -DCMAKE_EXE_LINKER_FLAGS="$flags" -DCMAKE_SHARED_LINKER_FLAGS="$flags" >/dev/null
  cmake --build "$build" -j"$JOBS" --target "${targets[@]}"
  echo "== $mode: testing"
  (cd "$build" && ctest -j"$JOBS" --output-on-failure ${tests:+-R "$tests"} ${skip:+-E "$skip"})
done
