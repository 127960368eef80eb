# Tests of the ROS backend (only with -DCONAV_WITH_ROS=ON), all labelled "ros":
# the obstacle topic's conversion, the simulated robot and stylus nodes, and the
# loopback integration test (run_ros_tests.sh: a real rosmaster on 127.0.0.1,
# conav-ros against the simulated nodes). The real-time loop's own tests are in
# tests/rt (default build).
#   cmake --build build-ros --target conav_ros_tests && ctest --test-dir build-ros -L ros

function(conav_ros_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE conav_ros GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE CONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  conav_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ros)
endfunction()

conav_ros_test(test_ros_obstacles test_ros_obstacles.cpp)

# The loopback lab, with a second publisher on a trusted topic and a listener of the markers, the TF and the
# simulated pose.
conav_lab_tests(ros conav_ros conav_ros conav-ros 300 test_ros_obstacles)

# package.xml (catkin_pkg), the launch files (roslaunch's parser, against the programs' --help) and conav.rviz.
add_test(NAME ros.package_and_launch_files
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_package.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
          ${PROJECT_VERSION})
set_tests_properties(ros.package_and_launch_files PROPERTIES LABELS "ros")
