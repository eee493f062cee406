rsim_add_test(renderer_test SRCS renderer_test.cc LIBS rsim::sim)
rsim_add_test(action_map_test SRCS action_map_test.cc LIBS rsim::sim)
rsim_add_test(aloha_render_test SRCS aloha_render_test.cc LIBS rsim::sim)
rsim_add_test(scene_smoke_test SRCS scene_smoke_test.cc LIBS rsim::sim)
