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

# The simulated lab: a unicycle robot behind a motion-capture stream, and the
# virtual pilot's hand on a Geomagic Touch driver's topics.
add_executable(conav_ros_sim_robot sim_robot_node.cpp)
target_link_libraries(conav_ros_sim_robot PRIVATE conav_ros CLI11::CLI11 nlohmann_json::nlohmann_json)
conav_warnings(conav_ros_sim_robot)
add_executable(conav_ros_sim_stylus sim_stylus_node.cpp)
target_link_libraries(conav_ros_sim_stylus PRIVATE conav_ros CLI11::CLI11)
conav_warnings(conav_ros_sim_stylus)

add_custom_target(conav_ros_tests DEPENDS conav-ros conav_ros_sim_robot conav_ros_sim_stylus test_ros_obstacles)

add_test(NAME ros.loopback_integration
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_ros_tests.sh ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/ros-test-out)
set_tests_properties(ros.loopback_integration PROPERTIES LABELS "ros;no-sanitizer" TIMEOUT 300 RUN_SERIAL TRUE)
