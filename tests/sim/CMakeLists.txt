rsim_add_test(renderer_test SRCS renderer_test.cc LIBS rsim::sim)
rsim_add_test(action_map_test SRCS action_map_test.cc LIBS rsim::sim)
rsim_add_test(aloha_render_test SRCS aloha_render_test.cc LIBS rsim::sim)
rsim_add_test(mujoco_errors_test SRCS mujoco_errors_test.cc LIBS rsim::sim)
