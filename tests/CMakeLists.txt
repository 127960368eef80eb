find_package(GTest REQUIRED)
include(GoogleTest)

# conav_test(NAME SOURCES... [LINKS LIBRARIES...] [CLI]): a GoogleTest executable on conav_core and conav_config
# and the LIBRARIES it tests (default: conav_sim). A test of a library that must not pull the simulation
# in (conav_io, conav_plot, conav_suite_files) names it alone, so its link line shows what it needs.
# CLI: the test runs the `conav` program, CONAV_EXE, which is built first.
function(conav_test name)
  cmake_parse_arguments(PARSE_ARGV 1 CT "CLI" "" "LINKS")
  if(NOT CT_LINKS)
    set(CT_LINKS conav_sim)
  endif()
  conav_test_target(${name} ${CT_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${CT_LINKS})
  if(CT_CLI)
    target_compile_definitions(${name} PRIVATE CONAV_EXE="$<TARGET_FILE:conav>")
    add_dependencies(${name} conav)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# conav_test_target(NAME SOURCES...): the executable of a test on conav_core, conav_config and GoogleTest's main,
# with tests/support/*.hpp and the source and build trees' paths (CONAV_SOURCE_DIR, CONAV_BINARY_DIR).
function(conav_test_target name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE conav_core conav_config GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # tests/support/*.hpp
  target_compile_definitions(${name} PRIVATE CONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CONAV_BINARY_DIR="${PROJECT_BINARY_DIR}")
endfunction()

# A GoogleTest executable run as one ctest (for sweeps: one label, one timeout, all cores to itself).
function(conav_sweep_test name)
  conav_test_target(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE conav_experiment)
  add_test(NAME ${name} COMMAND ${name})
  # The sanitizer builds skip them (-LE no-sanitizer); `ctest -L sweep` runs them alone.
  set_tests_properties(${name} PROPERTIES LABELS "no-sanitizer;sweep" TIMEOUT 600 RUN_SERIAL TRUE)
endfunction()

# 1 where MuJoCo is built, else 0: the loopback tests' hil-haptic case (conav-ros --plant mujoco) is skipped,
# with a message, without it.
if(CONAV_WITH_MUJOCO)
  set(CONAV_MUJOCO_BUILT 1)
else()
  set(CONAV_MUJOCO_BUILT 0)
endif()

# conav_lab_tests(BACKEND LIBRARY PREFIX PROGRAM TIMEOUT [TARGETS...]): a transport's loopback lab test: the
# intruder and listener nodes (PREFIX_intruder, PREFIX_listen, on LIBRARY), the target conav_BACKEND_tests that
# builds them with PROGRAM, the simulated robot and stylus (PREFIX_sim_*) and TARGETS, and the test
# BACKEND.loopback_integration (run_BACKEND_tests.sh; labelled BACKEND, serial, TIMEOUT seconds).
function(conav_lab_tests backend library prefix program timeout)
  conav_program(${prefix}_intruder intruder_node.cpp LINKS ${library} CLI11::CLI11 nlohmann_json::nlohmann_json)
  conav_program(${prefix}_listen listen_node.cpp LINKS ${library} CLI11::CLI11 nlohmann_json::nlohmann_json)
  add_custom_target(conav_${backend}_tests DEPENDS ${program} ${prefix}_sim_robot ${prefix}_sim_stylus
    ${prefix}_intruder ${prefix}_listen ${ARGN})
  add_test(NAME ${backend}.loopback_integration COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_${backend}_tests.sh
    ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/${backend}-test-out)
  set_tests_properties(${backend}.loopback_integration PROPERTIES LABELS "${backend};no-sanitizer" TIMEOUT ${timeout}
    RUN_SERIAL TRUE ENVIRONMENT "CONAV_WITH_MUJOCO=${CONAV_MUJOCO_BUILT}")
endfunction()

add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(experiment)
add_subdirectory(rt)
add_subdirectory(plot)  # cairo figures
add_subdirectory(replay)  # calibration drive, import, replay, identify
if(TARGET conav_render)
  add_subdirectory(render)  # off-screen renderer, video, golden keyframes
  add_subdirectory(suite)   # regression suites
endif()
if(CONAV_WITH_ROS)
  add_subdirectory(ros)
endif()
if(CONAV_WITH_DDS)
  add_subdirectory(dds)
endif()
add_subdirectory(cluster)  # the Slurm backend on a real Slurm (label `cluster`)
if(TARGET conav_viewer)
  add_subdirectory(viewer)  # conav-view: input devices, session, the window under Xvfb
endif()

# Every command README.md and docs/*.md show with a conav program parses: its subcommand and options exist.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(_conav_docs_programs --conav $<TARGET_FILE:conav>)
if(TARGET conav-view)
  list(APPEND _conav_docs_programs --conav-view $<TARGET_FILE:conav-view>)
endif()
if(TARGET conav-ros)
  list(APPEND _conav_docs_programs --conav-ros $<TARGET_FILE:conav-ros>)
endif()
add_test(NAME docs.commands_parse
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_commands.py --root ${PROJECT_SOURCE_DIR}
          ${_conav_docs_programs})
set_tests_properties(docs.commands_parse PROPERTIES LABELS "no-sanitizer;docs")

# find_package(conav) from an installed tree (needs the libraries built first).
add_test(NAME install.consumer_builds_against_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/install ${PROJECT_BINARY_DIR}/install-test)
set_tests_properties(install.consumer_builds_against_package PROPERTIES
  LABELS "no-sanitizer" TIMEOUT 300 RUN_SERIAL TRUE)

# docs/architecture.md's target graph is the build's, and the reader libraries link neither sim nor MuJoCo.
add_test(NAME docs.architecture_targets
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_architecture.py
          --doc ${PROJECT_SOURCE_DIR}/docs/architecture.md --targets ${PROJECT_BINARY_DIR}/conav_targets.txt)
set_tests_properties(docs.architecture_targets PROPERTIES LABELS "no-sanitizer;docs")
