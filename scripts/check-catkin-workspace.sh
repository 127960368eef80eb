#!/usr/bin/env bash
# Builds conav as a package of a throw-away catkin workspace with
# catkin_make_isolated (Debian's catkin; conav is a plain CMake package, which
# plain catkin_make cannot build), installs it, and checks what a ROS user then
# finds: `rosrun conav conav-ros --version`, the launch files and the configs
# under share/conav. Outside CI (a full build, ~10 min on two cores).
#   bash scripts/check-catkin-workspace.sh [WORKSPACE_DIR]   (default: a temporary folder, removed after)
# Needs: apt-get install catkin rosbash (besides scripts/install-deps.sh).
set -euo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
for tool in catkin_make_isolated rosrun; do
  command -v $tool >/dev/null || { echo "check-catkin-workspace: $tool missing (apt-get install catkin rosbash)" >&2; exit 2; }
done
WS=${1:-$(mktemp -d "${TMPDIR:-/tmp}/conav-ws.XXXXXX")}
[ -n "${1:-}" ] || trap 'rm -rf "$WS"' EXIT
mkdir -p "$WS/src"
ln -sfn "$SRC" "$WS/src/conav"
cd "$WS"
# Debian's catkin runs on /usr/bin/python3 (catkin_pkg lives there, not in a pyenv or venv).
PATH=/usr/bin:$PATH catkin_make_isolated --install -j"${JOBS:-2}" \
  --cmake-args -DCMAKE_BUILD_TYPE=Release -DCONAV_WITH_ROS=ON -DCONAV_BUILD_TESTS=OFF -DCONAV_BUILD_BENCH=OFF \
  -DCONAV_WITH_MUJOCO="${CONAV_WITH_MUJOCO:-OFF}"
export ROS_PACKAGE_PATH=$WS/install_isolated/share
export PATH=$WS/install_isolated/bin:$PATH
for f in lib/conav/conav-ros lib/conav/conav_ros_sim_robot lib/conav/conav_ros_sim_stylus share/conav/package.xml \
         share/conav/launch/lab.launch share/conav/launch/hil_haptic.launch share/conav/launch/hil_robot.launch \
         share/conav/launch/loopback.launch share/conav/launch/conav.rviz share/conav/configs/paper.yaml; do
  [ -e "$WS/install_isolated/$f" ] || { echo "check-catkin-workspace: $f not installed" >&2; exit 1; }
done
/usr/bin/python3 - "$WS/install_isolated/share" <<'PY'
import sys, rospkg
path = rospkg.RosPack([sys.argv[1]]).get_path("conav")
print("check-catkin-workspace: rospack finds conav at", path)
PY
PATH=/usr/bin:$PATH rosrun conav conav-ros --version
echo "check-catkin-workspace: passed ($WS)"
