cmake_minimum_required(VERSION 3.22)
project(conav VERSION 0.1.0 LANGUAGES C CXX
  DESCRIPTION "Haptic-guided co-navigation testbed for a non-holonomic ground robot")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Tests and benchmarks by default only when conav is the top-level project, not a subproject.
option(CONAV_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(CONAV_BUILD_BENCH "Build the Google Benchmark targets" ${PROJECT_IS_TOP_LEVEL})
option(CONAV_WITH_MUJOCO "Build the MuJoCo plant (sim layer physics)" ON)
option(CONAV_WITH_ROS "Build the ROS 1 hardware backend (needs roscpp)" OFF)
option(CONAV_WITH_PYTHON "Build the Python package conav (pybind11; docs/python.md)" OFF)
option(CONAV_WITH_DDS "Build conav-ros2, the ROS 2 wire backend on Cyclone DDS (needs cyclonedds-dev, cyclonedds-tools)" OFF)
option(CONAV_BUILD_FUZZ "Build the libFuzzer targets (clang; scripts/fuzz.sh)" OFF)
set(CONAV_SANITIZE "" CACHE STRING "Sanitizers, e.g. 'address,undefined' or 'thread'")

if(CONAV_SANITIZE)
  add_compile_options(-fsanitize=${CONAV_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${CONAV_SANITIZE})
endif()
if(CONAV_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CONAV_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for the libraries; the targets link libFuzzer
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Warnings for our own targets only.
function(conav_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion)
endfunction()

# conav_library(NAME SOURCES... [PUBLIC LIBRARIES...] [PRIVATE LIBRARIES...]): a static library of ours,
# conav::NAME-without-prefix as its alias, built with our warnings.
function(conav_library name)
  cmake_parse_arguments(PARSE_ARGV 1 CL "" "" "PUBLIC;PRIVATE")
  add_library(${name} STATIC ${CL_UNPARSED_ARGUMENTS})
  string(REGEX REPLACE "^conav_" "" short ${name})
  add_library(conav::${short} ALIAS ${name})
  target_link_libraries(${name} PUBLIC ${CL_PUBLIC} PRIVATE ${CL_PRIVATE})
  conav_warnings(${name})
endfunction()

# conav_program(NAME SOURCES... LINKS LIBRARIES...): an executable of ours, built with our warnings, linking
# LIBRARIES privately.
function(conav_program name)
  cmake_parse_arguments(PARSE_ARGV 1 CP "" "" "LINKS")
  add_executable(${name} ${CP_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${CP_LINKS})
  conav_warnings(${name})
endfunction()

# ---- dependencies (all from Debian packages) --------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ompl REQUIRED)            # OMPL 1.5 exports variables only
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# OMPL as an imported target so that consumers get its include path transitively.
if(NOT TARGET conav_ompl)
  add_library(conav_ompl INTERFACE)
  target_include_directories(conav_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(conav_ompl INTERFACE ${OMPL_LIBRARIES})
endif()

# The one version string: project() above, for every program's --version and the package's version file;
# package.xml (the ROS workspace's view of conav) must say the same.
file(READ ${PROJECT_SOURCE_DIR}/package.xml _conav_package_xml)
string(REGEX MATCH "<version>([^<]*)</version>" _conav_package_version "${_conav_package_xml}")
if(NOT CMAKE_MATCH_1 STREQUAL PROJECT_VERSION)
  message(FATAL_ERROR "package.xml has version '${CMAKE_MATCH_1}', project() ${PROJECT_VERSION}: make them agree")
endif()
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/conav/version.hpp @ONLY)
add_library(conav_version INTERFACE)
target_include_directories(conav_version INTERFACE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)

add_subdirectory(src)
if(CONAV_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

if(CONAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CONAV_WITH_PYTHON)
  add_subdirectory(python)
endif()
if(CONAV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# ---- install + CMake package -------------------------------------------------
# Headers of the exported libraries only: the ROS backend and the viewer are
# programs (conav-ros, conav-view), not libraries of the package.
foreach(part core config io sim experiment)
  install(DIRECTORY include/conav/${part} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/conav)
endforeach()
if(TARGET conav_render)
  install(DIRECTORY include/conav/render DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/conav)
endif()
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/conav/configs)
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/conav/models OPTIONAL)
install(EXPORT conavTargets NAMESPACE conav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/conav)
configure_package_config_file(cmake/conavConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/conavConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/conav)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/conavConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/conavConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/conavConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/conav)

# ---- the target graph, for docs/architecture.md's check ------------------------
# Every target under src/ with the items it links (direct, PUBLIC and PRIVATE alike: a static library's private
# dependencies are on its consumers' link lines too), one line each: "target: item item ...".
function(conav_collect_targets dir out_var)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  set(lines ${${out_var}})
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "UTILITY")
      continue()
    endif()
    set(items "")
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(links ${t} LINK_LIBRARIES)
    else()
      get_target_property(links ${t} INTERFACE_LINK_LIBRARIES)
    endif()
    foreach(l IN LISTS links)
      if(l AND NOT l MATCHES "^\\$<")
        if(TARGET ${l})
          get_target_property(aliased ${l} ALIASED_TARGET)
          if(aliased)
            set(l ${aliased})
          endif()
        endif()
        list(APPEND items ${l})
      endif()
    endforeach()
    list(JOIN items " " joined)
    list(APPEND lines "${t}: ${joined}")
  endforeach()
  foreach(s IN LISTS subdirs)
    conav_collect_targets(${s} lines)
  endforeach()
  set(${out_var} ${lines} PARENT_SCOPE)
endfunction()
set(_conav_target_lines "")
conav_collect_targets(${PROJECT_SOURCE_DIR}/src _conav_target_lines)
list(JOIN _conav_target_lines "\n" _conav_target_text)
file(WRITE ${PROJECT_BINARY_DIR}/conav_targets.txt "${_conav_target_text}\n")
