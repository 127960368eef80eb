# Runs the repository's suite and compares it with the checked-in baseline; fails on any regression.
# With CONAV_UPDATE_REFERENCES=1 in the environment (scripts/update-references.sh) it accepts the run as the new
# baseline instead, and reports that (the test then counts as skipped: a run that writes does not compare).
# From the source tree, so that the cases' scene paths read as in the committed baseline (relative to it).
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${CONAV} suite run configs/suites/regression.yaml --out ${OUT}/run -q
                WORKING_DIRECTORY ${SOURCE} RESULT_VARIABLE run_rc)
if(NOT run_rc EQUAL 0)
  message(FATAL_ERROR "conav suite run exited ${run_rc}")
endif()
if("$ENV{CONAV_UPDATE_REFERENCES}" STREQUAL "1")
  execute_process(COMMAND ${CONAV} suite accept ${OUT}/run --to ${SOURCE}/configs/suites/regression.baseline.json
                  RESULT_VARIABLE accept_rc)
  if(NOT accept_rc EQUAL 0)
    message(FATAL_ERROR "conav suite accept exited ${accept_rc}")
  endif()
  message("CONAV_UPDATE_REFERENCES=1: wrote ${SOURCE}/configs/suites/regression.baseline.json; run again without it "
          "to compare")
  return()
endif()
execute_process(COMMAND ${CONAV} suite compare ${SOURCE}/configs/suites/regression.baseline.json ${OUT}/run
                        --out ${OUT}/compare RESULT_VARIABLE cmp_rc)
if(NOT cmp_rc EQUAL 0)
  message(FATAL_ERROR "conav suite compare exited ${cmp_rc}: the cases above changed against "
                      "configs/suites/regression.baseline.json; see ${OUT}/compare/compare.html, and after a "
                      "deliberate change rewrite the references with scripts/update-references.sh (or accept "
                      "this run alone: conav suite accept ${OUT}/run --to configs/suites/regression.baseline.json)")
endif()
