# conav::suite — regression suites: suite files, running their cases on the batch engine, comparing with a
# baseline, side-by-side videos (needs the off-screen renderer). Used by `conav suite`; not installed.
add_library(conav_suite suite.cpp compare_report.cpp)
target_link_libraries(conav_suite PUBLIC conav_sim conav_render PRIVATE conav_plot conav_config yaml-cpp nlohmann_json::nlohmann_json)
conav_warnings(conav_suite)
