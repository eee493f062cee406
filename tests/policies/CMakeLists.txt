rsim_add_test(baselines_test SRCS baselines_test.cc LIBS rsim::eval)
rsim_add_test(diffusion_sampler_test SRCS diffusion_sampler_test.cc LIBS rsim::policies)
rsim_add_test(diffusion_history_test SRCS diffusion_history_test.cc LIBS rsim::policies)
rsim_add_test(ik_test SRCS scripted/ik_test.cc LIBS rsim::eval)
rsim_add_test(trajectory_test SRCS scripted/trajectory_test.cc LIBS rsim::policies)
rsim_add_test(expert_test SRCS scripted/expert_test.cc LIBS rsim::eval)

# The policy server the remote-policy tests start (tests/eval/remote_policy_test.cc).
add_executable(test_policy_server test_policy_server.cc)
rsim_target_defaults(test_policy_server)
target_link_libraries(test_policy_server PRIVATE rsim::net Boost::headers Threads::Threads)

# lerobot checkpoints in (policies/export/import_lerobot.py), proven against lerobot itself: only
# where its venv exists (scripts/lerobot/setup_venv.sh; several GiB, so not part of the set-up).
set(_lerobot_python ${PROJECT_SOURCE_DIR}/.venv-lerobot/bin/python)
if(EXISTS ${_lerobot_python})
  add_test(NAME import_lerobot
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/import_lerobot_test.sh ${_lerobot_python}
                   $<TARGET_FILE:rsim>)
  set_tests_properties(import_lerobot PROPERTIES LABELS "lerobot" TIMEOUT 600)
endif()
