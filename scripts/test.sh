#!/usr/bin/env bash
# Builds conav and runs the whole test suite (docs/testing.md): a Release build,
# then the unit tests again under AddressSanitizer + UndefinedBehaviorSanitizer,
# then the real-time threads' hand-overs under ThreadSanitizer, then the ROS
# hardware backend (-DCONAV_WITH_ROS=ON, its own build dir) against a loopback
# ROS master, and conav-ros on a lab PC without MuJoCo.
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

# The real-time threads' hand-overs under ThreadSanitizer: the planner thread, the real-time runner
# (force loop, planner, log writer), and the viewer's session without a window (force loop, planner, UI).
cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCONAV_SANITIZE=thread \
  -DCONAV_BUILD_BENCH=OFF >/dev/null
cmake --build build-tsan -j"$JOBS" --target test_core_realtime_planner test_rt_realtime_runner test_viewer_session
for t in core/test_core_realtime_planner rt/test_rt_realtime_runner viewer/test_viewer_session; do
  TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 "build-tsan/tests/$t"
done

# The ROS backend: unit tests and the loopback integration test (tests/ros/run_ros_tests.sh:
# rosmaster on 127.0.0.1, simulated robot and stylus nodes, conav-ros between them).
# MuJoCo off: the ROS layer does not need it, and the stage builds only its own targets.
cmake -S . -B build-ros -G Ninja -DCMAKE_BUILD_TYPE=Release -DCONAV_WITH_ROS=ON -DCONAV_BUILD_BENCH=OFF \
  -DCONAV_WITH_MUJOCO=OFF >/dev/null
cmake --build build-ros -j"$JOBS" --target conav_ros_tests
ctest --test-dir build-ros --output-on-failure -L ros
