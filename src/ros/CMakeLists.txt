# conav::ros — what includes ROS headers (roscpp, Debian 12 packages): RosPlant
# (Twist out, motion-capture PoseStamped in), RosHapticOperator (Geomagic Touch
# stylus PoseStamped in, OmniFeedback or WrenchStamped out), the obstacle topic,
# and conav-ros. The real-time loop itself is conav::rt. Built only with
# -DCONAV_WITH_ROS=ON; nothing else in the tree needs ROS.

find_package(roscpp REQUIRED)
find_package(geometry_msgs REQUIRED)
# ROS 1 messages are header-only: the RViz markers' and the TF frame's headers are all conav-ros needs of them
# (find_package of these packages would pull in catkin and its Python).
find_path(CONAV_VISUALIZATION_MSGS_INCLUDE visualization_msgs/MarkerArray.h)
find_path(CONAV_TF2_MSGS_INCLUDE tf2_msgs/TFMessage.h)
if(NOT CONAV_VISUALIZATION_MSGS_INCLUDE OR NOT CONAV_TF2_MSGS_INCLUDE)
  message(FATAL_ERROR "CONAV_WITH_ROS needs the RViz marker and TF messages: "
    "apt-get install libvisualization-msgs-dev libtf2-msgs-dev")
endif()

# ---- omni_msgs/OmniFeedback.h from msg/omni_msgs/OmniFeedback.msg (gencpp) ------
# Debian ships gencpp (python3-gencpp) and the message definitions
# (ros-geometry-msgs, ros-std-msgs); we call the generator directly, no catkin.
find_program(CONAV_ROS_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH
  DOC "Python 3 with Debian's genmsg/gencpp (not a pyenv/venv one)")
find_program(CONAV_ROS_PYTHON NAMES python3)
find_file(CONAV_GENCPP_SCRIPT gen_cpp.py PATHS /usr/lib/gencpp NO_DEFAULT_PATH)
find_path(CONAV_GENCPP_TEMPLATE_DIR msg.h.template PATHS /usr/share/gencpp NO_DEFAULT_PATH)
find_path(CONAV_GEOMETRY_MSGS_MSG_DIR Vector3.msg
  PATHS ${geometry_msgs_DIR}/../msg /usr/share/geometry_msgs/msg NO_DEFAULT_PATH)
find_path(CONAV_STD_MSGS_MSG_DIR Header.msg PATHS /usr/share/std_msgs/msg NO_DEFAULT_PATH)
if(NOT CONAV_ROS_PYTHON OR NOT CONAV_GENCPP_SCRIPT OR NOT CONAV_GENCPP_TEMPLATE_DIR
   OR NOT CONAV_GEOMETRY_MSGS_MSG_DIR OR NOT CONAV_STD_MSGS_MSG_DIR)
  message(FATAL_ERROR "CONAV_WITH_ROS needs the ROS message generator and definitions: "
    "apt-get install python3-gencpp python3-genmsg ros-geometry-msgs ros-std-msgs "
    "(python3='${CONAV_ROS_PYTHON}', gen_cpp.py='${CONAV_GENCPP_SCRIPT}', "
    "template='${CONAV_GENCPP_TEMPLATE_DIR}', geometry_msgs/msg='${CONAV_GEOMETRY_MSGS_MSG_DIR}')")
endif()
execute_process(COMMAND ${CONAV_ROS_PYTHON} -c "import genmsg, gencpp"
  RESULT_VARIABLE _conav_genmsg_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT _conav_genmsg_rc EQUAL 0)
  message(FATAL_ERROR "${CONAV_ROS_PYTHON} cannot import genmsg/gencpp: set CONAV_ROS_PYTHON to Debian's /usr/bin/python3")
endif()

# omni_msgs/OmniFeedback.h: the workspace's own omni_msgs when it has one (a catkin workspace with the
# Geomagic Touch driver), else generated here from msg/omni_msgs/OmniFeedback.msg (the driver's definition).
find_path(CONAV_OMNI_MSGS_INCLUDE omni_msgs/OmniFeedback.h)
set(CONAV_ROS_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
if(CONAV_OMNI_MSGS_INCLUDE)
  message(STATUS "conav-ros: omni_msgs from ${CONAV_OMNI_MSGS_INCLUDE}")
  add_custom_target(conav_ros_msgs_gen)
else()
  set(CONAV_ROS_MSG_DIR ${PROJECT_SOURCE_DIR}/msg/omni_msgs)
  set(_omni_feedback_h ${CONAV_ROS_GEN_DIR}/omni_msgs/OmniFeedback.h)
  add_custom_command(OUTPUT ${_omni_feedback_h}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CONAV_ROS_GEN_DIR}/omni_msgs
    COMMAND ${CONAV_ROS_PYTHON} ${CONAV_GENCPP_SCRIPT} ${CONAV_ROS_MSG_DIR}/OmniFeedback.msg
            -p omni_msgs -Iomni_msgs:${CONAV_ROS_MSG_DIR}
            -Igeometry_msgs:${CONAV_GEOMETRY_MSGS_MSG_DIR} -Istd_msgs:${CONAV_STD_MSGS_MSG_DIR}
            -o ${CONAV_ROS_GEN_DIR}/omni_msgs -e ${CONAV_GENCPP_TEMPLATE_DIR}
    DEPENDS ${CONAV_ROS_MSG_DIR}/OmniFeedback.msg ${CONAV_GENCPP_SCRIPT}
            ${CONAV_GENCPP_TEMPLATE_DIR}/msg.h.template
    COMMENT "gencpp: omni_msgs/OmniFeedback.msg -> omni_msgs/OmniFeedback.h"
    VERBATIM)
  add_custom_target(conav_ros_msgs_gen DEPENDS ${_omni_feedback_h})
endif()

# roscpp and the generated messages as one interface target; SYSTEM, so that
# ROS headers do not trip our warning flags.
add_library(conav_roscpp INTERFACE)
target_include_directories(conav_roscpp SYSTEM INTERFACE ${roscpp_INCLUDE_DIRS}
  ${geometry_msgs_INCLUDE_DIRS} ${CONAV_VISUALIZATION_MSGS_INCLUDE} ${CONAV_TF2_MSGS_INCLUDE} ${CONAV_ROS_GEN_DIR}
  ${CONAV_OMNI_MSGS_INCLUDE})
target_link_libraries(conav_roscpp INTERFACE ${roscpp_LIBRARIES})

# sim_node.cpp: what the simulated lab's nodes share (runSimNode).
conav_library(conav_ros ros_plant.cpp ros_haptic_operator.cpp ros_obstacles.cpp ros_visualizer.cpp sim_node.cpp
  PUBLIC conav_rt conav_roscpp PRIVATE CLI11::CLI11)
# Everything that links conav_ros is ordered after the header generation.
add_dependencies(conav_ros conav_ros_msgs_gen)

conav_program(conav-ros ${PROJECT_SOURCE_DIR}/src/apps/conav_ros_main.cpp
  LINKS conav_ros conav_version CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS conav-ros RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# As a package of a ROS workspace: `rosrun conav conav-ros` and roslaunch look in PREFIX/lib/conav
# (not the multiarch libdir).
install(TARGETS conav-ros RUNTIME DESTINATION lib/conav)
install(FILES ${PROJECT_SOURCE_DIR}/package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/conav)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/launch/ DESTINATION ${CMAKE_INSTALL_DATADIR}/conav/launch)

# The simulated lab: a unicycle robot behind a motion-capture stream, and the virtual pilot's hand on a
# Geomagic Touch driver's topics (launch/loopback.launch, the loopback tests, a lab without hardware).
conav_program(conav_ros_sim_robot sim_robot_node.cpp LINKS conav_ros CLI11::CLI11 nlohmann_json::nlohmann_json)
conav_program(conav_ros_sim_stylus sim_stylus_node.cpp LINKS conav_ros CLI11::CLI11)
install(TARGETS conav_ros_sim_robot conav_ros_sim_stylus RUNTIME DESTINATION lib/conav)
