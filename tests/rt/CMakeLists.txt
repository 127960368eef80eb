# conav::rt: the real-time loop without ROS (default build, and under the sanitizers).
function(conav_rt_test name)
  conav_test(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE conav_rt)
endfunction()

conav_rt_test(test_rt_watchdog test_watchdog.cpp)
conav_rt_test(test_rt_pose_conversion test_pose_conversion.cpp)
conav_rt_test(test_rt_haptic_mapping test_haptic_mapping.cpp)
conav_rt_test(test_rt_timing test_timing.cpp)
conav_rt_test(test_rt_pacer test_pacer.cpp)
conav_rt_test(test_rt_obstacle_board test_obstacle_board.cpp)
conav_rt_test(test_rt_realtime_runner test_realtime_runner.cpp)
conav_rt_test(test_rt_publisher_gate test_publisher_gate.cpp)
