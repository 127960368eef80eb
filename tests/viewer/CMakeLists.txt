# conav::viewer tests. The input devices, the input script and the session
# need no display (and run under the sanitizers too); the window tests run
# conav-view as a process under its own Xvfb (with_xvfb.sh), labelled
# no-sanitizer (Mesa's llvmpipe under ASan is slow and leaks by design).
function(conav_viewer_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE conav_viewer GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # tests/support/*.hpp
  target_compile_definitions(${name} PRIVATE CONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CONAV_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} TEST_PREFIX viewer. DISCOVERY_TIMEOUT 60 PROPERTIES LABELS viewer)
endfunction()
conav_viewer_test(test_viewer_input test_live_input.cpp test_input_script.cpp)
conav_viewer_test(test_viewer_session test_session.cpp)
conav_viewer_test(test_viewer_pieces test_viewer_pieces.cpp)
target_include_directories(test_viewer_pieces PRIVATE ${PROJECT_SOURCE_DIR}/src/viewer)  # the window's private pieces

add_executable(test_viewer_app test_viewer_app.cpp)
target_link_libraries(test_viewer_app PRIVATE conav_sim conav_config GTest::gtest_main nlohmann_json::nlohmann_json
  ${CONAV_VIEW_LODEPNG_LIBRARY})
target_include_directories(test_viewer_app SYSTEM PRIVATE ${CONAV_VIEW_LODEPNG_INCLUDE_DIR})
target_include_directories(test_viewer_app PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # tests/support/*.hpp
target_compile_definitions(test_viewer_app PRIVATE CONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CONAV_BINARY_DIR="${PROJECT_BINARY_DIR}" CONAV_VIEW_EXE="$<TARGET_FILE:conav-view>" CONAV_EXE="$<TARGET_FILE:conav>")
add_dependencies(test_viewer_app conav-view conav)
# One ctest per group, each with its own X server.
foreach(group Window Input Controls Exit Pilot BadInput Bench)
  add_test(NAME viewer.app.${group}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/with_xvfb.sh $<TARGET_FILE:test_viewer_app> --gtest_filter=${group}.*)
  set_tests_properties(viewer.app.${group} PROPERTIES LABELS "no-sanitizer;viewer" TIMEOUT 300)
endforeach()
# The pacing figures need the machine to themselves.
set_tests_properties(viewer.app.Bench PROPERTIES RUN_SERIAL TRUE)
