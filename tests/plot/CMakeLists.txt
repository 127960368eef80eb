# conav::plot: the three file formats, determinism, and a golden figure within a tolerance.
conav_test(test_plot test_plot.cpp LINKS conav_plot PkgConfig::CONAV_CAIRO)  # neither the simulation nor MuJoCo
