# conav::config — the parameter set as YAML files (yaml-cpp), apart from core,
# which reads no files.
add_library(conav_config params_yaml.cpp)
add_library(conav::config ALIAS conav_config)
set_target_properties(conav_config PROPERTIES EXPORT_NAME config)
target_link_libraries(conav_config PUBLIC conav_core PRIVATE yaml-cpp)
conav_warnings(conav_config)
install(TARGETS conav_config EXPORT conavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
