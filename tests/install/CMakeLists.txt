# A consumer project: proves `find_package(conav)` works against an installed conav.
cmake_minimum_required(VERSION 3.22)
project(conav_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(conav REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE conav::core conav::config conav::io conav::sim conav::experiment)
if(TARGET conav::render)  # a conav built with MuJoCo exports its renderer too
  target_link_libraries(consumer PRIVATE conav::render)
  target_compile_definitions(consumer PRIVATE CONAV_CONSUMER_RENDER=1)
endif()
