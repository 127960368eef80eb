# The Slurm backend on a real Slurm (label `cluster`): munged, slurmctld and slurmd on this machine, a 2 x 2
# sweep submitted as a job array, one task stopped partway, resubmitted with --resume, merged, compared with a
# local run (run_slurm_test.sh). Without root or Slurm it skips (exit 77), unless CONAV_REQUIRE_CLUSTER=1
# (scripts/test.sh, CI), where a skip is a failure.
add_test(NAME cluster.slurm_array_resume_merge
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_slurm_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(cluster.slurm_array_resume_merge PROPERTIES
  LABELS "cluster;no-sanitizer" TIMEOUT 300 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)

# The plan, its scripts and shard identities without a scheduler (every build, the sanitizers included).
conav_test(test_cluster_plan test_cluster.cpp LINKS conav_experiment CLI)
