#!/usr/bin/env bash
# Builds conav and runs the whole test suite: a Release build, then the unit
# tests again under AddressSanitizer + UndefinedBehaviorSanitizer, then the
# real-time planner hand-over under ThreadSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-2}

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$JOBS"
ctest --test-dir build -j"$JOBS" --output-on-failure

cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCONAV_SANITIZE=address,undefined \
  -DCONAV_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j"$JOBS"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan -j"$JOBS" --output-on-failure -LE no-sanitizer

# The real-time planner's thread hand-over, under ThreadSanitizer.
cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCONAV_SANITIZE=thread \
  -DCONAV_BUILD_BENCH=OFF >/dev/null
cmake --build build-tsan -j"$JOBS" --target test_core_realtime_planner
TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 build-tsan/tests/core/test_core_realtime_planner
