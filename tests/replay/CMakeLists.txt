# The calibration drive, the import of recorded runs, `conav replay` and `conav identify`.
conav_test(test_replay_io test_replay_io.cpp)
conav_test(test_replay_cli test_replay_cli.cpp CLI)
target_link_libraries(test_replay_cli PRIVATE nlohmann_json::nlohmann_json)
# The hidden robots (10-15 minutes each on the loaded 2-core machine: label identification, run by hand, outside CI and the sanitizer builds).
add_executable(test_replay_hidden_robot test_hidden_robot.cpp)
target_link_libraries(test_replay_hidden_robot PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_replay_hidden_robot PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(test_replay_hidden_robot PRIVATE CONAV_EXE="$<TARGET_FILE:conav>"
  CONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_replay_hidden_robot conav)
add_test(NAME test_replay_hidden_robot COMMAND test_replay_hidden_robot)
set_tests_properties(test_replay_hidden_robot PROPERTIES LABELS "no-sanitizer;identification" TIMEOUT 3600 RUN_SERIAL TRUE)
# ROS 1 bags written with rosbag's API and imported (only with the ROS build).
if(CONAV_WITH_ROS)
  conav_test(test_bag_import test_bag_import.cpp LINKS conav_replay)
  target_include_directories(test_bag_import SYSTEM PRIVATE ${CONAV_ROSBAG_INCLUDES})
  target_link_libraries(test_bag_import PRIVATE ${CONAV_ROSBAG_LIBRARIES})
  target_compile_definitions(test_bag_import PRIVATE CONAV_EXE="$<TARGET_FILE:conav>")
  add_dependencies(test_bag_import conav)
endif()
