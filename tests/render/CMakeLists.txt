# conav::render: overlays and trace (no OpenGL), the OSMesa renderer, the
# H.264 writer, live vs replayed renders, golden keyframes, the command line.
conav_test(test_render_overlays test_overlays.cpp LINKS conav_render)
conav_test(test_render_offscreen test_offscreen.cpp LINKS conav_render)
conav_test(test_render_video test_video.cpp LINKS conav_render)
conav_test(test_render_episode test_episode_render.cpp LINKS conav_render)
conav_test(test_render_golden test_golden.cpp LINKS conav_render)
conav_test(test_render_cli test_cli.cpp LINKS conav_render CLI)
