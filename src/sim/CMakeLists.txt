# conav::sim — scenarios, the episode runner and its logs; the MuJoCo plant
# and stylus operator join here (needs core, yaml-cpp, nlohmann-json, MuJoCo).
add_library(conav_sim
  scenario.cpp
  episode.cpp
  episode_step.cpp
  logs.cpp
  log_reader.cpp
  episode_setup.cpp
  velocity_estimator.cpp
  latency.cpp
  batch.cpp
  sweep.cpp
)
if(CONAV_WITH_MUJOCO)
  find_package(mujoco REQUIRED)  # Debian: libmujoco-dev (+ libqhull-dev to configure)
  target_sources(conav_sim PRIVATE mujoco_scene.cpp mujoco_plant.cpp stylus_operator.cpp)
  target_link_libraries(conav_sim PUBLIC mujoco::mujoco)
  target_compile_definitions(conav_sim PUBLIC CONAV_WITH_MUJOCO=1)
  # sim::modelsDir: programs of this build tree read the source tree's models, installed ones the prefix's.
  target_compile_definitions(conav_sim PRIVATE
    CONAV_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
    CONAV_BUILD_TREE_DIR="${PROJECT_BINARY_DIR}"
    CONAV_INSTALL_MODELS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/conav/models")
endif()
add_library(conav::sim ALIAS conav_sim)
set_target_properties(conav_sim PROPERTIES EXPORT_NAME sim)
target_link_libraries(conav_sim PUBLIC conav_core conav_config PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
conav_warnings(conav_sim)
install(TARGETS conav_sim EXPORT conavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
