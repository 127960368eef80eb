# conav::suite — regression suites.
#   conav_suite_files  suite files, suite.json, the comparison's rules (io + config only: no simulation, no MuJoCo)
#   conav_suite        running the cases and the comparison's pages and side-by-side videos (needs the renderer)
# Used by `conav suite`; not installed.
add_library(conav_suite_files suite_files.cpp)
target_link_libraries(conav_suite_files PUBLIC conav_io PRIVATE conav_config yaml-cpp nlohmann_json::nlohmann_json)
conav_warnings(conav_suite_files)

if(TARGET conav_render)
  add_library(conav_suite suite_run.cpp compare_report.cpp)
  target_link_libraries(conav_suite PUBLIC conav_suite_files conav_experiment conav_render PRIVATE conav_plot nlohmann_json::nlohmann_json)
  conav_warnings(conav_suite)
endif()
