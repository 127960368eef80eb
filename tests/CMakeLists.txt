find_package(GTest REQUIRED)
include(GoogleTest)

function(conav_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE conav_core conav_config conav_sim GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)  # tests/support/*.hpp
  target_compile_definitions(${name} PRIVATE CONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CONAV_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(sim)
if(TARGET conav_render)
  add_subdirectory(render)  # off-screen renderer, video, golden keyframes
endif()
if(CONAV_WITH_ROS)
  add_subdirectory(ros)
endif()
if(TARGET conav_viewer)
  add_subdirectory(viewer)  # conav-view: input devices, session, the window under Xvfb
endif()

# find_package(conav) from an installed tree (needs the libraries built first).
add_test(NAME install.consumer_builds_against_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/install ${PROJECT_BINARY_DIR}/install-test)
set_tests_properties(install.consumer_builds_against_package PROPERTIES
  LABELS "no-sanitizer" TIMEOUT 300 RUN_SERIAL TRUE)
