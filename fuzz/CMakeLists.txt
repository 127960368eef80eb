# libFuzzer targets: every parser of outside input (docs/testing.md#fuzzing). Built with clang under
# AddressSanitizer + UndefinedBehaviorSanitizer by scripts/fuzz.sh; seeds in tests/fuzz/seeds/<target>/,
# the inputs that once failed in tests/fuzz/regressions/<target>/.
function(conav_fuzz name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  conav_warnings(${name})
  list(APPEND CONAV_FUZZ_TARGETS ${name})
  set(CONAV_FUZZ_TARGETS ${CONAV_FUZZ_TARGETS} PARENT_SCOPE)
endfunction()

conav_fuzz(fuzz_config_yaml fuzz_config_yaml.cpp)
target_link_libraries(fuzz_config_yaml PRIVATE conav_config)
conav_fuzz(fuzz_set_overrides fuzz_set_overrides.cpp)
target_link_libraries(fuzz_set_overrides PRIVATE conav_config)
conav_fuzz(fuzz_scenario_yaml fuzz_scenario_yaml.cpp)
target_link_libraries(fuzz_scenario_yaml PRIVATE conav_io)
conav_fuzz(fuzz_log_reader fuzz_log_reader.cpp)
target_link_libraries(fuzz_log_reader PRIVATE conav_io)
conav_fuzz(fuzz_batch_reader fuzz_batch_reader.cpp)
target_link_libraries(fuzz_batch_reader PRIVATE conav_experiment nlohmann_json::nlohmann_json)
conav_fuzz(fuzz_suite fuzz_suite.cpp)
target_link_libraries(fuzz_suite PRIVATE conav_suite_files)
target_compile_definitions(fuzz_suite PRIVATE CONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
conav_fuzz(fuzz_ros_conversions fuzz_ros_conversions.cpp)
target_link_libraries(fuzz_ros_conversions PRIVATE conav_rt)
# The input-script parser alone: it needs GLFW's key codes (the header) and conav_io's number parser, not the
# viewer or a window.
find_package(glfw3 3.3 REQUIRED)  # Debian: libglfw3-dev
conav_fuzz(fuzz_input_script fuzz_input_script.cpp ${PROJECT_SOURCE_DIR}/src/viewer/input_script.cpp)
target_include_directories(fuzz_input_script PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(fuzz_input_script PRIVATE glfw conav_io)
add_custom_target(fuzz_all DEPENDS ${CONAV_FUZZ_TARGETS})
