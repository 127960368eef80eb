# The `conav` program: one cmd_*.cpp per subcommand, registered in main.cpp.
add_executable(conav main.cpp cmd_validate.cpp cmd_run.cpp cmd_bench.cpp cmd_bench_sim.cpp cmd_bench_planner.cpp)
target_link_libraries(conav PRIVATE conav_core conav_config conav_sim CLI11::CLI11)
conav_warnings(conav)
install(TARGETS conav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
