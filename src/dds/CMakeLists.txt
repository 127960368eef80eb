# conav::dds — ROS 2's wire on Eclipse Cyclone DDS (Debian 12: cyclonedds-dev, cyclonedds-tools), without rclcpp:
# the ROS 2 messages of idl/ros2_interfaces.idl (C from idlc at build time), participants, writers and readers
# with ROS 2's names and QoS, DdsPlant, DdsHapticOperator, DdsVisualizer, conav-ros2 and the simulated lab's two
# participants. Built only with -DCONAV_WITH_DDS=ON; the real-time loop itself is conav::rt.

find_package(CycloneDDS 0.10 REQUIRED)

# The generated types (ros2_interfaces.{c,h}) compiled once, into a library of their own.
idlc_generate(TARGET conav_ros2_idl FILES ${PROJECT_SOURCE_DIR}/idl/ros2_interfaces.idl
  WARNINGS no-implicit-extensibility)
add_library(conav_ros2_msgs STATIC)
target_link_libraries(conav_ros2_msgs PRIVATE conav_ros2_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(conav_ros2_msgs SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

# dds_sim_node.cpp: what the simulated lab's participants share (runSimNode).
conav_library(conav_dds dds_entities.cpp dds_plant.cpp dds_haptic_operator.cpp dds_visualizer.cpp dds_sim_node.cpp
  PUBLIC conav_rt conav_ros2_msgs PRIVATE CLI11::CLI11)

conav_program(conav-ros2 ${PROJECT_SOURCE_DIR}/src/apps/conav_ros2_main.cpp
  LINKS conav_dds conav_version CLI11::CLI11 nlohmann_json::nlohmann_json)
conav_program(conav_ros2_sim_robot sim_robot_node.cpp LINKS conav_dds CLI11::CLI11 nlohmann_json::nlohmann_json)
conav_program(conav_ros2_sim_stylus sim_stylus_node.cpp LINKS conav_dds CLI11::CLI11)
install(TARGETS conav-ros2 RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# As a ROS 2 package: `ros2 run conav conav-ros2` and the launch file look in PREFIX/lib/conav.
install(TARGETS conav-ros2 conav_ros2_sim_robot conav_ros2_sim_stylus RUNTIME DESTINATION lib/conav)
if(NOT CONAV_WITH_ROS)  # the ROS 1 backend installs them otherwise
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/launch/ DESTINATION ${CMAKE_INSTALL_DATADIR}/conav/launch)
endif()
