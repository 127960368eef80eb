add_executable(conav conav_main.cpp)
target_link_libraries(conav PRIVATE conav_core conav_config conav_sim CLI11::CLI11)
conav_warnings(conav)
install(TARGETS conav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
