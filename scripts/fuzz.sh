#!/usr/bin/env bash
# Runs every libFuzzer target for SECONDS each (default 10) under AddressSanitizer +
# UndefinedBehaviorSanitizer (docs/testing.md#fuzzing). Seeds: the repository's own files (configs/,
# scenarios) and tests/fuzz/seeds/<target>/; first every input in tests/fuzz/regressions/<target>/ is run
# once (inputs that once failed). Fails on a crash, a leak, an uncaught exception, or an input slower than
# 1 s; the failing input is left in build-fuzz/findings/<target>/.
#   scripts/fuzz.sh 10          # what CI runs
#   scripts/fuzz.sh 3600        # an hour each, corpora kept in build-fuzz/corpus/ between runs
# FUZZ_SEED (default 1) fixes libFuzzer's mutation sequence so that a CI failure replays locally;
# FUZZ_SEED=0 draws a fresh one per run.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-10}
FUZZ_SEED=${FUZZ_SEED:-1}
JOBS=${JOBS:-2}
CC=${CC:-clang-14}
CXX=${CXX:-clang++-14}

cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER="$CC" \
  -DCMAKE_CXX_COMPILER="$CXX" -DCONAV_SANITIZE=address,undefined -DCONAV_BUILD_FUZZ=ON -DCONAV_WITH_MUJOCO=OFF \
  -DCONAV_BUILD_TESTS=OFF -DCONAV_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j"$JOBS" --target fuzz_all

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
seeds() {  # the repository's files that are inputs of a target
  case "$1" in
    fuzz_config_yaml) ls configs/*.yaml ;;
    fuzz_scenario_yaml) ls configs/scenarios/*.yaml tests/sim/scenarios/*.yaml ;;
    fuzz_suite) ls configs/suites/* ;;
  esac
}
failed=0
for exe in build-fuzz/fuzz/fuzz_*; do
  [ -x "$exe" ] || continue
  name=$(basename "$exe")
  short=${name#fuzz_}
  corpus=build-fuzz/corpus/$name findings=build-fuzz/findings/$name
  mkdir -p "$corpus" "$findings"
  for f in $(seeds "$name") tests/fuzz/seeds/"$short"/*; do [ -f "$f" ] && cp "$f" "$corpus/"; done
  if ls tests/fuzz/regressions/"$short"/* >/dev/null 2>&1; then
    "$exe" -timeout=1 tests/fuzz/regressions/"$short"/* >"$findings/regressions.log" 2>&1 ||
      { echo "fuzz: $name fails on a regression input (see $findings/regressions.log)"; failed=1; continue; }
  fi
  if "$exe" -max_total_time="$SECONDS_EACH" -timeout=1 -rss_limit_mb=2048 -print_final_stats=1 -seed="$FUZZ_SEED" \
      -artifact_prefix="$findings/" "$corpus" >"$findings/run.log" 2>&1; then
    echo "fuzz: $name: $(grep -o 'stat::number_of_executed_units: *[0-9]*' "$findings/run.log" | grep -o '[0-9]*$') inputs in ${SECONDS_EACH} s, no failure"
  else
    echo "fuzz: $name FAILED; the input is in $findings/ (tail of $findings/run.log below)"
    tail -30 "$findings/run.log"
    failed=1
  fi
done
exit $failed
