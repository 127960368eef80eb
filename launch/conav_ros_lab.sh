#!/usr/bin/env bash
# The lab set-up of the paper, as one command line: the Jetbot driven over WiFi
# (its ROS driver subscribes to a Twist topic), its pose from OptiTrack through a
# VRPN client (vrpn_client_ros publishes <tracker>/pose as PoseStamped), and a
# Geomagic Touch through omni_common's omni_state node (<omni_name>/pose in,
# <omni_name>/force_feedback out). See README.md, "Hardware (ROS)".
#
# Usage: launch/conav_ros_lab.sh SCENARIO OUT_DIR [more conav-ros options]
#   e.g. launch/conav_ros_lab.sh configs/scenarios/showcase_gap.yaml out/lab-gap-1
#
# Start roscore (or point ROS_MASTER_URI at the lab's master), the VRPN client,
# the Jetbot driver and omni_state first. Every topic can be changed here, by
# environment variable, or on the conav-ros command line (later options win).
set -euo pipefail
cd "$(dirname "$0")/.."

SCENARIO=${1:?usage: launch/conav_ros_lab.sh SCENARIO OUT_DIR [conav-ros options]}
OUT=${2:?usage: launch/conav_ros_lab.sh SCENARIO OUT_DIR [conav-ros options]}
shift 2

CONAV_ROS=${CONAV_ROS:-build-ros/src/ros/conav-ros}
CONFIG=${CONAV_CONFIG:-configs/paper.yaml}
POSE_TOPIC=${POSE_TOPIC:-/vrpn_client_node/jetbot/pose}   # OptiTrack rigid body "jetbot", Z-up
CMD_TOPIC=${CMD_TOPIC:-/jetbot/cmd_vel}                   # the Jetbot driver's Twist input
OMNI=${OMNI_NAME:-phantom}                                # omni_state's ~omni_name
CMD_RATE=${CMD_RATE:-100}                                 # Twists per second over WiFi
RT_PRIORITY=${RT_PRIORITY:-80}                            # SCHED_FIFO for the force loop (root or CAP_SYS_NICE)

exec "$CONAV_ROS" --config "$CONFIG" --scenario "$SCENARIO" --out "$OUT" \
  --pose-topic "$POSE_TOPIC" --cmd-topic "$CMD_TOPIC" --cmd-rate "$CMD_RATE" \
  --stylus-topic "/$OMNI/pose" --force-topic "/$OMNI/force_feedback" --force-msg omni \
  --stylus-center 0,0,0 --max-age 0.1 --rt-priority "$RT_PRIORITY" --wait-timeout 30 "$@"
