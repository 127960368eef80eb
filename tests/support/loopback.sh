# What the two loopback integration tests (tests/ros/run_ros_tests.sh, tests/dds/run_dds_tests.sh) share:
# the children they started and how they stop them, signals, waiting for a log line, and the faults case's
# timeline, the programs and files they run. Source it after setting SRC, BUILD and LOOPBACK_NAME (the script's
# name in messages); LOOPBACK_TMP, where the run has one, is a folder removed at exit.

PY=/usr/bin/python3  # Debian's, with numpy
[ -x "$PY" ] || PY=python3
CONFIG=$SRC/configs/paper.yaml
FAULT_SCENARIO=$SRC/tests/ros/scenarios/watchdog_straight.yaml
RT=${CONAV_ROS_RT_PRIORITY:-80}

# lab_programs DIR PREFIX TARGET: the simulated lab's programs of one backend (ROBOT and STYLUS in
# BUILD/src/DIR, INTRUDER and LISTEN in BUILD/tests/DIR, named PREFIX_...) and CONAV; exits 2 naming the first
# one missing and TARGET, which builds them all.
lab_programs() {
  ROBOT=$BUILD/src/$1/$2_sim_robot
  STYLUS=$BUILD/src/$1/$2_sim_stylus
  INTRUDER=$BUILD/tests/$1/$2_intruder
  LISTEN=$BUILD/tests/$1/$2_listen
  local exe
  for exe in "$CONAV" "$ROBOT" "$STYLUS" "$INTRUDER" "$LISTEN"; do
    [ -x "$exe" ] || { echo "$LOOPBACK_NAME: $exe missing (cmake --build $BUILD --target $3)" >&2; exit 2; }
  done
}

# select_cases LIST PROGRAM: CASES, the cases of LIST to run: all of them, but hil-haptic (PROGRAM --plant mujoco)
# is skipped with a message where the build has no MuJoCo (CONAV_WITH_MUJOCO=0).
select_cases() {
  CASES=$1
  if [ "${CONAV_WITH_MUJOCO:-1}" = 0 ] && [[ " $CASES " == *" hil-haptic "* ]]; then
    echo "$LOOPBACK_NAME: SKIPPED hil-haptic: it runs $2 --plant mujoco, and this build has no MuJoCo (-DCONAV_WITH_MUJOCO=OFF)"
    CASES=" $CASES "
    CASES=${CASES/ hil-haptic / }
  fi
}

PIDS=()  # our live children: only these are ever signalled
forget() {
  local keep=() p
  for p in "${PIDS[@]}"; do [ "$p" = "$1" ] || keep+=("$p"); done
  PIDS=("${keep[@]}")
}
stop_pid() {  # SIGTERM one of our children and reap it
  kill -TERM "$1" 2>/dev/null || true
  wait "$1" 2>/dev/null || true
  forget "$1"
}
cleanup() {
  local rc=$? i
  trap - EXIT INT TERM
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do stop_pid "${PIDS[i]}"; done  # newest first
  [ -z "${LOOPBACK_TMP:-}" ] || rm -rf "$LOOPBACK_TMP"
  exit "$rc"
}
trap cleanup EXIT INT TERM

sig() {  # SIGNAL PID, tolerating a process that has already ended
  kill -"$1" "$2" 2>/dev/null || echo "$LOOPBACK_NAME: process $2 ended before SIG$1"
}
wait_for_line() {  # FILE TEXT SECONDS
  for _ in $(seq $(($3 * 20))); do
    grep -q "$2" "$1" 2>/dev/null && return 0
    sleep 0.05
  done
  return 1
}

# inject_faults DIR: once DIR/conav.err says the episode started, the faults case's timeline on ROBOT_PID,
# STYLUS_PID and CONAV_PID (tests/ros/check_ros_run.py checks what the records show of it).
inject_faults() {
  if wait_for_line "$1/conav.err" "episode started" 20; then
    sleep 1.0; sig USR1 "$ROBOT_PID"    # pose stream stops ...
    sleep 0.4; sig USR1 "$ROBOT_PID"    # ... and returns
    sleep 0.6; sig USR2 "$ROBOT_PID"    # one NaN pose
    sleep 0.5; sig USR1 "$STYLUS_PID"   # stylus stream stops ...
    sleep 0.3; sig USR1 "$STYLUS_PID"   # ... and returns
    sleep 0.4; sig USR2 "$STYLUS_PID"   # one NaN stylus pose
    sleep 0.4; sig INT "$CONAV_PID"     # the operator stops the run
  else
    echo "$LOOPBACK_NAME: the program never started its episode"
  fi
}
