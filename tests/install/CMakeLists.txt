# A consumer project: proves `find_package(conav)` works against an installed conav.
cmake_minimum_required(VERSION 3.22)
project(conav_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(conav REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE conav::core conav::config conav::sim)
