#!/usr/bin/env bash
# Rewrites every reference the tests check against, then checks them in a second run:
#   renders/*.png                                 golden keyframes (tests/render/test_golden.cpp)
#   tests/plot/golden/histogram.png               the plot golden (tests/plot/test_plot.cpp)
#   tests/sim/mujoco_fidelity_reference.json      the MuJoCo fidelity record (tests/sim/test_mujoco_fidelity.cpp)
#   configs/suites/regression.baseline.json       the regression suite's baseline (suite.repository_baseline)
# The writing run sets CONAV_UPDATE_REFERENCES=1: each of those tests writes its reference, says what it wrote
# and skips its comparison. The checking run is the same tests without it. Review `git diff` before committing.
#
# Usage: scripts/update-references.sh [BUILD_DIR] [--no-check]     (default build/; run from anywhere)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$root/build"
check=1
for arg in "$@"; do
  case "$arg" in
    --no-check) check=0 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) build=$(cd "$arg" && pwd) ;;
  esac
done

cmake --build "$build" -j"${JOBS:-2}" --target conav test_render_golden test_plot test_sim_mujoco_fidelity
unset CONAV_MODELS_DIR  # the fidelity record is of the source tree's models

references() {
  "$build/tests/render/test_render_golden" --gtest_filter='Showcases/Golden.*'
  "$build/tests/plot/test_plot" --gtest_filter='Plot.HistogramMatchesItsGoldenAndItsAxes'
  "$build/tests/sim/test_sim_mujoco_fidelity"
  ctest --test-dir "$build" -R '^suite\.repository_baseline$' --output-on-failure
}

echo "== writing the references (CONAV_UPDATE_REFERENCES=1)"
(export CONAV_UPDATE_REFERENCES=1 && references)
if [ "$check" = 1 ]; then
  echo "== checking them"
  references
fi
echo "== what changed"
git -C "$root" status --short -- renders tests/plot/golden tests/sim/mujoco_fidelity_reference.json \
  configs/suites/regression.baseline.json
