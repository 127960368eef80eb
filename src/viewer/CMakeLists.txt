# conav::viewer — the live GLFW window (conav-view). Needs sim, rt, MuJoCo, GLFW
# and the renderer's GL-context-independent overlays (conav_render_overlays,
# no OSMesa: OSMesa and GLFW both provide OpenGL and stay in different
# executables). lodepng for screenshots.
find_package(glfw3 3.3 REQUIRED)  # Debian: libglfw3-dev
find_package(mujoco REQUIRED)
find_path(CONAV_VIEW_LODEPNG_INCLUDE_DIR lodepng.h REQUIRED)
find_library(CONAV_VIEW_LODEPNG_LIBRARY lodepng REQUIRED)
if(NOT TARGET conav_render_overlays)
  message(FATAL_ERROR "conav-view needs the conav_render_overlays target (src/render); "
                      "configure with -DCONAV_BUILD_VIEWER=OFF to build without the viewer")
endif()

add_library(conav_viewer live_input.cpp input_script.cpp recorder.cpp session.cpp widgets.cpp
  window.cpp input_devices.cpp camera.cpp scene_view.cpp capture.cpp scenario_list.cpp viewer_app.cpp)
add_library(conav::viewer ALIAS conav_viewer)
target_include_directories(conav_viewer SYSTEM PRIVATE ${CONAV_VIEW_LODEPNG_INCLUDE_DIR})
target_link_libraries(conav_viewer
  PUBLIC conav_sim conav_rt conav_config mujoco::mujoco glfw Threads::Threads
  PRIVATE conav_render_overlays ${CONAV_VIEW_LODEPNG_LIBRARY})
conav_warnings(conav_viewer)

add_executable(conav-view ${PROJECT_SOURCE_DIR}/src/apps/conav_view_main.cpp)
target_link_libraries(conav-view PRIVATE conav_viewer conav_version CLI11::CLI11)
# Next to `conav` in the build tree.
set_target_properties(conav-view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/src/apps)
conav_warnings(conav-view)
install(TARGETS conav-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
