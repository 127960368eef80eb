# conav::plot: the three file formats, determinism, and a golden figure within a tolerance.
conav_test(test_plot test_plot.cpp)
target_link_libraries(test_plot PRIVATE conav_plot PkgConfig::CONAV_CAIRO)
