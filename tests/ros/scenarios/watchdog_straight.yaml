# The fault-injection run of tests/ros/run_ros_tests.sh: a 4.5 m straight run
# with one obstacle inside the detection radius (so the planner works) but
# 0.6 m off the line (beyond lambda_a: no f_c). The watchdog stops the robot
# mid-run several times; the robot must not be standing next to an obstacle
# when it does, because a stopped robot has no look-ahead (q_g = q_r) and only
# f_c to keep it clear, which is a guidance question, not a watchdog one.
start: [-2.0, 0.0, 0.0]
goal: [2.5, 0.0, 0.0]
obstacles:
  - {x: 0.0, y: 0.9, radius: 0.3}
arena: {xmin: -3, xmax: 3, ymin: -2, ymax: 2}
