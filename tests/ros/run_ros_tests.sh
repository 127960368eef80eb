#!/usr/bin/env bash
# The ROS loopback integration test: a real ROS 1 master on 127.0.0.1, the
# simulated robot (unicycle behind a 120 Hz motion-capture stream with 5 ms
# latency and noise) and the simulated stylus (the virtual pilot's hand on the
# Geomagic Touch driver's topics), and conav-ros between them.
#   1. nominal: conav-ros guides the robot through the showcase scenario to the
#      goal without a collision; prints force-loop rate, jitter and pose ->
#      command latency.
#   2. faults (tests/ros/scenarios/watchdog_straight.yaml): pose stream stopped
#      and resumed, a NaN pose, stylus stream stopped and resumed, a NaN stylus
#      pose, then SIGINT: zero Twist within 2 control periods after the limit,
#      resumption, clear log lines, clean stop.
#   3. hil-haptic (--plant mujoco --operator ros-haptic): the simulated stylus
#      drives the MuJoCo Jetbot inside conav-ros at 1 kHz of wall time; checks
#      no collision, the loop's rate, sim time against wall time, the simulated
#      pose published on conav/sim_pose at its rate, the RViz markers' namespaces
#      (docs/ros.md) and the robot's TF.
#   4. hil-robot (--plant ros --operator pilot): the virtual pilot drives the
#      simulated robot node; no collision, the loop's rate, a zero Twist last.
#   5. intruder: a second node publishes on the pose topic mid-episode; checks
#      the zero Twist, the message naming both nodes, and the resumption.
# Usage: tests/ros/run_ros_tests.sh BUILD_DIR [OUT_DIR]   (BUILD_DIR configured with -DCONAV_WITH_ROS=ON)
# Environment: CONAV_ROS_RT_PRIORITY (SCHED_FIFO priority for the loops, default
# 80; 0 for none), CONAV_ROS_SCENARIO (default configs/scenarios/showcase_gap.yaml),
# CONAV_ROS_TRANSPORT_SLACK_S (loopback allowance of the end-to-end bounds, 0.003),
# CONAV_ROS_CASES (which runs, default "nominal faults hil-haptic hil-robot intruder"), CONAV_WITH_MUJOCO (0: the
# build has no MuJoCo, so hil-haptic, which runs conav-ros --plant mujoco, is skipped with a message; ctest sets it).
set -euo pipefail

BUILD=$(cd "${1:?usage: run_ros_tests.sh BUILD_DIR [OUT_DIR]}" && pwd)
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${2:-$BUILD/ros-test-out}
CONAV=$BUILD/src/ros/conav-ros
SCENARIO=${CONAV_ROS_SCENARIO:-$SRC/configs/scenarios/showcase_gap.yaml}
LOOPBACK_NAME=run_ros_tests
. "$SRC/tests/support/loopback.sh"
lab_programs ros conav_ros conav_ros_tests
command -v rosmaster >/dev/null || { echo "run_ros_tests: rosmaster missing (scripts/install-deps.sh)" >&2; exit 2; }

# Everything ROS writes stays in a temporary folder; the master and the nodes
# speak over loopback only, on a free port (no clash with a lab master on 11311).
TMP=$(mktemp -d "${TMPDIR:-/tmp}/conav-ros-test.XXXXXX")
LOOPBACK_TMP=$TMP
export ROS_HOME=$TMP/ros_home ROS_LOG_DIR=$TMP/ros_log ROS_IP=127.0.0.1
unset ROS_HOSTNAME ROS_NAMESPACE
PORT=$("$PY" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$PORT/

rosmaster --core -p "$PORT" >"$TMP/master.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do
  "$PY" -c 'import sys, xmlrpc.client; xmlrpc.client.ServerProxy(sys.argv[1]).getPid("/probe")' "$ROS_MASTER_URI" \
    2>/dev/null && break
  sleep 0.1
done
"$PY" -c 'import sys, xmlrpc.client; xmlrpc.client.ServerProxy(sys.argv[1]).getPid("/probe")' "$ROS_MASTER_URI" \
  >/dev/null || { echo "run_ros_tests: rosmaster did not come up"; cat "$TMP/master.log"; exit 1; }
echo "run_ros_tests: rosmaster at $ROS_MASTER_URI (logs under $TMP)"


# start_nodes DIR FORCE_MSG SCENARIO: the simulated robot and stylus; sets ROBOT_PID, STYLUS_PID
start_nodes() {
  local dir=$1 force_msg=$2 scenario=$3
  "$ROBOT" --config "$CONFIG" --scenario "$scenario" --out "$dir/robot" --rt-priority "$RT" \
    >"$dir/robot.log" 2>&1 &
  ROBOT_PID=$!
  PIDS+=("$ROBOT_PID")
  "$STYLUS" --config "$CONFIG" --scenario "$scenario" --out "$dir/stylus" --rt-priority "$RT" --force-msg "$force_msg" \
    >"$dir/stylus.log" 2>&1 &
  STYLUS_PID=$!
  PIDS+=("$STYLUS_PID")
}
stop_nodes() {
  stop_pid "$ROBOT_PID"
  stop_pid "$STYLUS_PID"
}
start_conav() {  # DIR FORCE_MSG SCENARIO [SEED [OPTIONS...]]: conav-ros in the background (episode limit
  # $EPISODE_TIMEOUT s, default 30); sets CONAV_PID
  local dir=$1 force_msg=$2 scenario=$3 seed=${4:-1}
  shift $(($# < 4 ? $# : 4))
  "$CONAV" --config "$CONFIG" --scenario "$scenario" --out "$dir/conav" --wait-timeout 20 --timeout "${EPISODE_TIMEOUT:-30}" \
    --rt-priority "$RT" --force-msg "$force_msg" --seed "$seed" "$@" >"$dir/conav.out" 2>"$dir/conav.err" &
  CONAV_PID=$!
  PIDS+=("$CONAV_PID")
}
wait_conav() {  # sets CONAV_RC
  CONAV_RC=0
  wait "$CONAV_PID" || CONAV_RC=$?
  forget "$CONAV_PID"
}

select_cases "${CONAV_ROS_CASES:-nominal faults hil-haptic hil-robot intruder}" conav-ros
rm -rf "$OUT"
mkdir -p "$OUT/nominal" "$OUT/faults" "$OUT/hil-haptic" "$OUT/hil-robot" "$OUT/intruder"
status=0

if [[ " $CASES " == *" nominal "* ]]; then
# 1. nominal (force feedback as omni_msgs/OmniFeedback). The real-time planner
# is not deterministic (wall-clock budget), so neither is the episode: when the
# pilot merely circles the goal until the timeout (no collision, a property of
# the PD pilot's turn-rate limit, not of the transport), run once more.
for seed in 1 2; do
  D=$OUT/nominal
  [ "$seed" = 1 ] || { mv "$D" "$OUT/nominal-seed1"; mkdir -p "$D"; }
  start_nodes "$D" omni "$SCENARIO"
  start_conav "$D" omni "$SCENARIO" "$seed"
  wait_conav
  stop_nodes
  cat "$D/conav.out"
  if "$PY" "$SRC/tests/ros/check_ros_run.py" nominal "$D" "$CONAV_RC"; then break; fi
  if [ "$seed" = 1 ] && grep -q '"outcome": "timeout"' "$D/conav/summary.json" 2>/dev/null \
     && grep -q '"collided": false' "$D/robot/robot_report.json" 2>/dev/null; then
    echo "run_ros_tests: seed 1 timed out without a collision (the pilot circled the goal); once more with seed 2"
    continue
  fi
  status=1
  cat "$D/conav.err"
  break
done
fi

if [[ " $CASES " == *" faults "* ]]; then

# 2. faults, timed from the episode's start (force feedback as geometry_msgs/WrenchStamped)
D=$OUT/faults
start_nodes "$D" wrench "$FAULT_SCENARIO"
start_conav "$D" wrench "$FAULT_SCENARIO"
inject_faults "$D"
wait_conav
stop_nodes
cat "$D/conav.out"
grep -E "WATCHDOG|watchdog|stop requested" "$D/conav.err" || true
"$PY" "$SRC/tests/ros/check_ros_run.py" faults "$D" "$CONAV_RC" || { status=1; cat "$D/conav.err"; }
fi

if [[ " $CASES " == *" hil-haptic "* ]]; then
# 3. the person's haptic device (here the simulated stylus node) drives the MuJoCo
# Jetbot inside conav-ros; the stylus node's pilot watches the simulated pose.
D=$OUT/hil-haptic
"$LISTEN" --out "$D/listen.json" --seconds 120 >"$D/listen.log" 2>&1 &
LISTEN_PID=$!
PIDS+=("$LISTEN_PID")
"$STYLUS" --config "$CONFIG" --scenario "$SCENARIO" --out "$D/stylus" --rt-priority "$RT" --force-msg omni \
  --pose-topic conav/sim_pose >"$D/stylus.log" 2>&1 &
STYLUS_PID=$!
PIDS+=("$STYLUS_PID")
EPISODE_TIMEOUT=12 start_conav "$D" omni "$SCENARIO" 1 --plant mujoco --operator ros-haptic
wait_conav
stop_pid "$STYLUS_PID"
sig INT "$LISTEN_PID"
wait "$LISTEN_PID" 2>/dev/null || true
forget "$LISTEN_PID"
cat "$D/conav.out"
"$PY" "$SRC/tests/ros/check_ros_run.py" hil-haptic "$D" "$CONAV_RC" || { status=1; cat "$D/conav.err"; }
fi

if [[ " $CASES " == *" hil-robot "* ]]; then
# 4. the virtual pilot (eq. 9) drives the robot (here the simulated robot node): no person at risk.
D=$OUT/hil-robot
"$ROBOT" --config "$CONFIG" --scenario "$SCENARIO" --out "$D/robot" --rt-priority "$RT" >"$D/robot.log" 2>&1 &
ROBOT_PID=$!
PIDS+=("$ROBOT_PID")
EPISODE_TIMEOUT=12 start_conav "$D" omni "$SCENARIO" 1 --plant ros --operator pilot --pose-publisher /conav_sim_robot
wait_conav
stop_pid "$ROBOT_PID"
cat "$D/conav.out"
"$PY" "$SRC/tests/ros/check_ros_run.py" hil-robot "$D" "$CONAV_RC" || { status=1; cat "$D/conav.err"; }
fi

if [[ " $CASES " == *" intruder "* ]]; then
# 5. a second publisher on the pose topic (a simulated robot left running, a stray
# node) 1 s into the episode, for 0.5 s; then the operator stops the run.
D=$OUT/intruder
"$ROBOT" --config "$CONFIG" --scenario "$FAULT_SCENARIO" --out "$D/robot" --rt-priority "$RT" >"$D/robot.log" 2>&1 &
ROBOT_PID=$!
PIDS+=("$ROBOT_PID")
start_conav "$D" omni "$FAULT_SCENARIO" 1 --plant ros --operator pilot --pose-publisher /conav_sim_robot
if wait_for_line "$D/conav.err" "episode started" 20; then
  sleep 1.0
  "$INTRUDER" --topic robot/pose --seconds 0.5 --x 1.0 --y 1.0 --out "$D/intruder.json" >"$D/intruder.log" 2>&1 || true
  sleep 1.0; sig INT "$CONAV_PID"
else
  echo "run_ros_tests: conav-ros never started its episode"
fi
wait_conav
stop_pid "$ROBOT_PID"
cat "$D/conav.out"
grep -E "second publisher|stopped for" "$D/conav.err" || true
"$PY" "$SRC/tests/ros/check_ros_run.py" intruder "$D" "$CONAV_RC" || { status=1; cat "$D/conav.err"; }
fi

[ "$status" -eq 0 ] && echo "run_ros_tests: all passed" || echo "run_ros_tests: FAILED (outputs in $OUT)"
exit "$status"
