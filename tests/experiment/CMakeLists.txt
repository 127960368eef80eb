# conav::experiment: batches (shards, histograms, aggregation, files, merging, checkpoints) and sweeps.
conav_test(test_experiment_batch test_batch.cpp LINKS conav_experiment nlohmann_json::nlohmann_json CLI)
conav_test(test_experiment_sweep test_sweep.cpp LINKS conav_experiment nlohmann_json::nlohmann_json CLI)
# Interrupts `conav batch` with signals after a fixed number of finished trials: labelled `sweep` (not
# under the sanitizers), since it runs a few thousand trials.
conav_sweep_test(test_experiment_batch_checkpoint test_batch_checkpoint.cpp)
target_compile_definitions(test_experiment_batch_checkpoint PRIVATE CONAV_EXE="$<TARGET_FILE:conav>")
target_link_libraries(test_experiment_batch_checkpoint PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_experiment_batch_checkpoint conav)
