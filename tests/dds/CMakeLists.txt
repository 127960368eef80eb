# Tests of the ROS 2 wire backend (only with -DCONAV_WITH_DDS=ON), all labelled "dds": the wire (topic names,
# type names, QoS and the serialised bytes of every message against ROS 2's definitions by the CDR rules), the
# argument checks of conav-ros2, and the loopback episode (run_dds_tests.sh: conav-ros2 against the simulated
# robot and stylus participants, Cyclone DDS on 127.0.0.1 only, a domain of its own).
#   cmake --build build --target conav_dds_tests && ctest --test-dir build -L dds

conav_program(test_dds_wire test_dds_wire.cpp LINKS conav_dds GTest::gtest_main)
gtest_discover_tests(test_dds_wire DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds)

# The loopback lab, with a second publisher on a trusted topic (conav_ros2_intruder) and what RViz2 would see:
# the markers, the TF and the simulated pose (conav_ros2_listen).
conav_lab_tests(dds conav_dds conav_ros2 conav-ros2 400 test_dds_wire)
add_test(NAME dds.bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_input.sh ${PROJECT_BINARY_DIR}
  ${PROJECT_SOURCE_DIR})
set_tests_properties(dds.bad_input PROPERTIES LABELS "dds")
