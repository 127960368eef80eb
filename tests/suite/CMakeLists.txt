# conav::suite's files: suite files, suite.json and the comparison's rules, linked without the simulation.
conav_test(test_suite_files test_suite_files.cpp LINKS conav_suite_files)
# `conav suite run | compare | accept` end to end (side-by-side videos read back with libavformat).
conav_test(test_suite_cli test_suite_cli.cpp LINKS conav_suite conav_render CLI)

# configs/suites/regression.yaml against configs/suites/regression.baseline.json, as a lab's CI would gate on it.
# Exit 1 (a regression) prints the changed cases; compare.html under the build tree shows them side by side.
add_test(NAME suite.repository_baseline
  COMMAND ${CMAKE_COMMAND} -DCONAV=$<TARGET_FILE:conav> -DSOURCE=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/repository -P ${CMAKE_CURRENT_SOURCE_DIR}/repository_baseline.cmake)
# The baseline was accepted from a Release build; the sanitizer builds compile with other optimisations.
# CONAV_UPDATE_REFERENCES=1 accepts the run instead (scripts/update-references.sh): reported as skipped.
set_tests_properties(suite.repository_baseline PROPERTIES LABELS "no-sanitizer;suite" TIMEOUT 600
                     SKIP_REGULAR_EXPRESSION "CONAV_UPDATE_REFERENCES=1: wrote")
