# conav::plot — figures drawn with cairo (libcairo2-dev), PNG, PDF and SVG from the same code, text in
# DejaVu Sans (fonts-dejavu-core): conav report, the per-episode figure, the suite comparison.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CONAV_CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo cairo-pdf cairo-svg cairo-png)
add_library(conav_plot plot.cpp figures.cpp)
add_library(conav::plot ALIAS conav_plot)
set_target_properties(conav_plot PROPERTIES EXPORT_NAME plot)
target_link_libraries(conav_plot PUBLIC conav_io PRIVATE conav_config PkgConfig::CONAV_CAIRO nlohmann_json::nlohmann_json)
conav_warnings(conav_plot)
