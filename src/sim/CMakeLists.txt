# conav::sim — scenarios, the episode runner and its logs; the MuJoCo plant
# and stylus operator join here (needs core, yaml-cpp, nlohmann-json, MuJoCo).
add_library(conav_sim
  scenario.cpp
  episode.cpp
  logs.cpp
  episode_setup.cpp
)
add_library(conav::sim ALIAS conav_sim)
set_target_properties(conav_sim PROPERTIES EXPORT_NAME sim)
target_link_libraries(conav_sim PUBLIC conav_core conav_config PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
conav_warnings(conav_sim)
install(TARGETS conav_sim EXPORT conavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
