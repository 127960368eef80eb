# Runs the repository's suite and compares it with the checked-in baseline; fails on any regression.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${CONAV} suite run ${SOURCE}/configs/suites/regression.yaml --out ${OUT}/run -q
                RESULT_VARIABLE run_rc)
if(NOT run_rc EQUAL 0)
  message(FATAL_ERROR "conav suite run exited ${run_rc}")
endif()
execute_process(COMMAND ${CONAV} suite compare ${SOURCE}/configs/suites/regression.baseline.json ${OUT}/run
                        --out ${OUT}/compare RESULT_VARIABLE cmp_rc)
if(NOT cmp_rc EQUAL 0)
  message(FATAL_ERROR "conav suite compare exited ${cmp_rc}: the cases above changed against "
                      "configs/suites/regression.baseline.json; see ${OUT}/compare/compare.html, and after a "
                      "deliberate change accept it: conav suite accept ${OUT}/run --to "
                      "configs/suites/regression.baseline.json")
endif()
