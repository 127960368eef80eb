# conav::render: overlays and trace (no OpenGL), the OSMesa renderer, the
# H.264 writer, live vs replayed renders, golden keyframes, the command line.
function(conav_render_test name)
  conav_test(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE conav_render)
endfunction()

conav_render_test(test_render_overlays test_overlays.cpp)
conav_render_test(test_render_offscreen test_offscreen.cpp)
conav_render_test(test_render_video test_video.cpp)
conav_render_test(test_render_episode test_episode_render.cpp)
conav_render_test(test_render_golden test_golden.cpp)
conav_render_test(test_render_cli test_cli.cpp)
target_compile_definitions(test_render_cli PRIVATE CONAV_EXE="$<TARGET_FILE:conav>")
add_dependencies(test_render_cli conav)
