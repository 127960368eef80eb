# conav::render — drawing episodes without a display.
#
#   conav_render_overlays  overlays (path, goals, forces, HUD, plot) and the
#                          episode trace; MuJoCo + sim only, so the GLFW
#                          viewer can use it too
#   conav_render           OSMesa off-screen renderer, H.264 video (FFmpeg
#                          libraries), PNG stills (lodepng); never GLFW
find_package(mujoco REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CONAV_OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(CONAV_FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
find_path(LODEPNG_INCLUDE_DIR lodepng.h REQUIRED)
find_library(LODEPNG_LIBRARY lodepng REQUIRED)

add_library(conav_render_overlays overlays.cpp episode_trace.cpp)
add_library(conav::render_overlays ALIAS conav_render_overlays)
set_target_properties(conav_render_overlays PROPERTIES EXPORT_NAME render_overlays)
target_link_libraries(conav_render_overlays PUBLIC conav_sim mujoco::mujoco)
conav_warnings(conav_render_overlays)

add_library(conav_render offscreen.cpp video.cpp image_io.cpp episode_render.cpp golden.cpp)
add_library(conav::render ALIAS conav_render)
set_target_properties(conav_render PROPERTIES EXPORT_NAME render)
target_include_directories(conav_render SYSTEM PRIVATE ${LODEPNG_INCLUDE_DIR})
target_link_libraries(conav_render
  PUBLIC conav_render_overlays
  PRIVATE PkgConfig::CONAV_OSMESA PkgConfig::CONAV_FFMPEG ${LODEPNG_LIBRARY} nlohmann_json::nlohmann_json
          Threads::Threads)
conav_warnings(conav_render)

# Exported as conav::render_overlays and conav::render; the package config
# finds OSMesa and FFmpeg again (a static library's private dependencies are
# linked by its consumers).
install(TARGETS conav_render_overlays conav_render EXPORT conavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
