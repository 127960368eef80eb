<?xml version="1.0"?>
<!-- conav as a package of a ROS 1 (catkin) workspace: a plain CMake package
     (build_type cmake), built with `catkin build` or `catkin_make_isolated`
     (docs/ros.md). Its version is CMakeLists.txt's project() version; the
     configure step checks that the two agree. -->
<package format="3">
  <name>conav</name>
  <version>0.1.0</version>
  <description>
    Haptic-guided co-navigation of a non-holonomic ground robot (a Jetbot):
    goal prediction, a non-holonomic RRT*, and force feedback to a haptic
    stylus, after "Reactive and Safe Co-Navigation with Haptic Guidance"
    (IROS 2023). conav-ros runs the guidance on the real robot, or on a
    simulated one with the real haptic device (hardware in the loop).
  </description>
  <maintainer email="conav-developers@example.org">conav developers</maintainer>
  <license>Unspecified</license>

  <buildtool_depend>cmake</buildtool_depend>

  <depend>roscpp</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>eigen</depend>
  <depend>ompl</depend>
  <depend>yaml-cpp</depend>
  <depend>boost</depend>

  <exec_depend>rosbag</exec_depend>
  <exec_depend>roslaunch</exec_depend>

  <test_depend>gtest</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
