#!/usr/bin/env bash
# The ROS 2 wire's loopback integration test, on Cyclone DDS alone (no ROS 2): the simulated robot
# (conav_ros2_sim_robot: a unicycle behind a 120 Hz motion-capture stream, 5 ms latency, noise) and the
# simulated stylus (conav_ros2_sim_stylus: the virtual pilot's hand on a haptic driver's topics) as DDS
# participants of their own, and conav-ros2 between them; the same cases, timing rules and checks
# (tests/ros/check_ros_run.py) as the ROS 1 test, tests/ros/run_ros_tests.sh:
#   1. nominal, 3 runs (seeds 1, 2, 3): each reaches the goal without a collision; force-loop rate, tick p99.
#   2. faults: pose stream stopped and resumed, a NaN pose, stylus stream stopped and resumed, a NaN stylus
#      pose, then SIGINT: zero Twist within 2 periods after the limit (+ the loopback allowance).
#   3. hil-haptic (--plant mujoco --operator ros-haptic): the simulated stylus drives the MuJoCo Jetbot inside
#      conav-ros2; the simulated pose, the markers' documented namespaces and the TF as a ROS 2 tool sees them
#      (conav_ros2_listen); skipped, with a message, where MuJoCo is not built (CONAV_WITH_MUJOCO=0).
#   4. hil-robot (--plant ros --operator pilot): the virtual pilot drives the simulated robot participant.
#   5. intruder: a second participant writes on the pose topic mid-episode: zero Twist, both named, resumption.
# The loopback interface has no multicast: CYCLONEDDS_URI pins Cyclone to 127.0.0.1 with unicast discovery
# (127.0.0.1 as the peer), and the run has a domain id of its own (1-99 from the shell's pid).
# Usage: tests/dds/run_dds_tests.sh BUILD_DIR [OUT_DIR]   (BUILD_DIR configured with -DCONAV_WITH_DDS=ON)
# Environment: CONAV_ROS_RT_PRIORITY (default 80; 0 for none), CONAV_ROS_TRANSPORT_SLACK_S (0.003),
# CONAV_DDS_CASES (default "nominal faults hil-haptic hil-robot intruder"), CONAV_WITH_MUJOCO (ctest sets it).
set -euo pipefail

BUILD=$(cd "${1:?usage: run_dds_tests.sh BUILD_DIR [OUT_DIR]}" && pwd)
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${2:-$BUILD/dds-test-out}
CONAV=$BUILD/src/dds/conav-ros2
SCENARIO=$SRC/configs/scenarios/showcase_gap.yaml
LOOPBACK_NAME=run_dds_tests
. "$SRC/tests/support/loopback.sh"
lab_programs dds conav_ros2 conav_dds_tests

DOMAIN=$((1 + $$ % 99))
export CYCLONEDDS_URI="<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>"
echo "run_dds_tests: Cyclone DDS on 127.0.0.1, unicast discovery, domain $DOMAIN"

start_robot() {  # DIR SCENARIO; sets ROBOT_PID
  "$ROBOT" --config "$CONFIG" --scenario "$2" --out "$1/robot" --domain-id "$DOMAIN" --rt-priority "$RT" >"$1/robot.log" 2>&1 &
  ROBOT_PID=$!
  PIDS+=("$ROBOT_PID")
}
start_stylus() {  # DIR SCENARIO; sets STYLUS_PID
  "$STYLUS" --config "$CONFIG" --scenario "$2" --out "$1/stylus" --domain-id "$DOMAIN" --rt-priority "$RT" >"$1/stylus.log" 2>&1 &
  STYLUS_PID=$!
  PIDS+=("$STYLUS_PID")
}
start_conav() {  # DIR SCENARIO SEED [OPTIONS...]; sets CONAV_PID
  local dir=$1 scenario=$2 seed=$3
  shift 3
  "$CONAV" --config "$CONFIG" --scenario "$scenario" --out "$dir/conav" --domain-id "$DOMAIN" --wait-timeout 20 \
    --timeout "${EPISODE_TIMEOUT:-30}" --rt-priority "$RT" --seed "$seed" "$@" >"$dir/conav.out" 2>"$dir/conav.err" &
  CONAV_PID=$!
  PIDS+=("$CONAV_PID")
}
wait_conav() {
  CONAV_RC=0
  wait "$CONAV_PID" || CONAV_RC=$?
  forget "$CONAV_PID"
}
check() {  # CASE DIR
  cat "$2/conav.out"
  "$PY" "$SRC/tests/ros/check_ros_run.py" "$1" "$2" "$CONAV_RC" || { status=1; cat "$2/conav.err"; }
}

select_cases "${CONAV_DDS_CASES:-nominal faults hil-haptic hil-robot intruder}" conav-ros2
rm -rf "$OUT"
status=0

if [[ " $CASES " == *" nominal "* ]]; then
  for seed in 1 2 3; do  # every run must reach the goal
    D=$OUT/nominal-seed$seed
    mkdir -p "$D"
    start_robot "$D" "$SCENARIO"
    start_stylus "$D" "$SCENARIO"
    start_conav "$D" "$SCENARIO" "$seed"
    wait_conav
    stop_pid "$ROBOT_PID"
    stop_pid "$STYLUS_PID"
    check nominal "$D"
  done
fi

if [[ " $CASES " == *" faults "* ]]; then
  D=$OUT/faults
  mkdir -p "$D"
  start_robot "$D" "$FAULT_SCENARIO"
  start_stylus "$D" "$FAULT_SCENARIO"
  start_conav "$D" "$FAULT_SCENARIO" 1
  inject_faults "$D"
  wait_conav
  stop_pid "$ROBOT_PID"
  stop_pid "$STYLUS_PID"
  grep -E "WATCHDOG|watchdog|stop requested" "$D/conav.err" || true
  check faults "$D"
fi

if [[ " $CASES " == *" hil-haptic "* ]]; then
  D=$OUT/hil-haptic
  mkdir -p "$D"
  "$LISTEN" --out "$D/listen.json" --seconds 120 --domain-id "$DOMAIN" >"$D/listen.log" 2>&1 &
  LISTEN_PID=$!
  PIDS+=("$LISTEN_PID")
  "$STYLUS" --config "$CONFIG" --scenario "$SCENARIO" --out "$D/stylus" --domain-id "$DOMAIN" --rt-priority "$RT" \
    --pose-topic conav/sim_pose >"$D/stylus.log" 2>&1 &
  STYLUS_PID=$!
  PIDS+=("$STYLUS_PID")
  EPISODE_TIMEOUT=12 start_conav "$D" "$SCENARIO" 1 --plant mujoco --operator ros-haptic
  wait_conav
  stop_pid "$STYLUS_PID"
  stop_pid "$LISTEN_PID"
  check hil-haptic "$D"
fi

if [[ " $CASES " == *" hil-robot "* ]]; then
  D=$OUT/hil-robot
  mkdir -p "$D"
  start_robot "$D" "$SCENARIO"
  EPISODE_TIMEOUT=12 start_conav "$D" "$SCENARIO" 1 --plant ros --operator pilot --pose-publisher /conav_sim_robot
  wait_conav
  stop_pid "$ROBOT_PID"
  check hil-robot "$D"
fi

if [[ " $CASES " == *" intruder "* ]]; then
  D=$OUT/intruder
  mkdir -p "$D"
  start_robot "$D" "$FAULT_SCENARIO"
  start_conav "$D" "$FAULT_SCENARIO" 1 --plant ros --operator pilot --pose-publisher /conav_sim_robot
  if wait_for_line "$D/conav.err" "episode started" 20; then
    sleep 1.0
    "$INTRUDER" --topic robot/pose --seconds 0.5 --x 1.0 --y 1.0 --domain-id "$DOMAIN" --out "$D/intruder.json" \
      >"$D/intruder.log" 2>&1 || true
    sleep 1.0; sig INT "$CONAV_PID"
  else
    echo "run_dds_tests: conav-ros2 never started its episode"
  fi
  wait_conav
  stop_pid "$ROBOT_PID"
  grep -E "second publisher|stopped for" "$D/conav.err" || true
  check intruder "$D"
fi

[ "$status" -eq 0 ] && echo "run_dds_tests: all passed" || echo "run_dds_tests: FAILED (outputs in $OUT)"
exit "$status"
