# Registry-wide: every registered task and expert, nothing written per embodiment.
rsim_add_test(tasks_test SRCS tasks_test.cc LIBS rsim::embodiments)
rsim_add_test(experts_test SRCS experts_test.cc LIBS rsim::eval)
rsim_add_test(registry_test SRCS registry_test.cc LIBS rsim::embodiments)
# One per embodiment: what is particular to its tasks.
rsim_add_test(franka_panda_test SRCS franka_panda_test.cc LIBS rsim::eval)
rsim_add_test(google_robot_test SRCS google_robot_test.cc LIBS rsim::eval)
rsim_add_test(pusht_test SRCS pusht_test.cc LIBS rsim::eval)
rsim_add_test(pusht_coverage_test SRCS pusht_coverage_test.cc LIBS rsim::embodiments)
rsim_add_test(sawyer_test SRCS sawyer_test.cc LIBS rsim::eval)
rsim_add_test(so100_follower_test SRCS so100_follower_test.cc LIBS rsim::eval)
rsim_add_test(ur_test SRCS ur_test.cc LIBS rsim::eval)
rsim_add_test(widowx_test SRCS widowx_test.cc LIBS rsim::eval)
# gym-aloha's own episodes, replayed step for step on its own scene (issue 23).
rsim_add_test(gym_aloha_parity_test SRCS gym_aloha_parity_test.cc LIBS rsim::eval)
# Meta-World's own episodes, replayed on its own scene from its ledger (issue 25).
rsim_add_test(metaworld_parity_test SRCS metaworld_parity_test.cc LIBS rsim::embodiments)

# The recipe of docs/adding-an-embodiment.md, proven: a throw-away embodiment that is nothing but
# its folder under tests/testdata/embodiments/ goes through the same folder scan and generated
# table as the shipped ones, into a test binary of its own, and runs an episode there. It must not
# reach the shipped rsim: its list and its schemas do not name it.
option(RSIM_TEST_EMBODIMENTS
       "Build rsim_with_test_embodiments (rsim plus the throw-away embodiments of tests/testdata)"
       ON)
if(RSIM_TEST_EMBODIMENTS)
  include(RsimEmbodiments)
  set(_dir ${PROJECT_SOURCE_DIR}/tests/testdata/embodiments)
  rsim_embodiment_folders(RSIM_TEST_EMBODIMENTS ${_dir})
  set(_table ${CMAKE_CURRENT_BINARY_DIR}/generated/test_table.cc)
  rsim_embodiment_table(${_table} FUNCTION WithTestEmbodiments PREFIX RSIM_TEST_EMBODIMENTS
                        DATA_DIR ${_dir} BASE Builtin)
  add_executable(rsim_with_test_embodiments test_embodiments_main.cc
                 ${RSIM_TEST_EMBODIMENTS_SOURCES} ${_table})
  rsim_target_defaults(rsim_with_test_embodiments)
  target_link_libraries(rsim_with_test_embodiments PRIVATE rsim::eval)
  foreach(_name IN LISTS RSIM_TEST_EMBODIMENTS_NAMES)
    add_test(NAME test_embodiment_${_name}_runs_an_episode
             COMMAND rsim_with_test_embodiments run --embodiment ${_name} --policy scripted
                     --episodes 1)
    set_tests_properties(test_embodiment_${_name}_runs_an_episode PROPERTIES
                         PASS_REGULAR_EXPRESSION "success 1/1" LABELS "unit" TIMEOUT 120
                         ENVIRONMENT RSIM_ROOT=${PROJECT_SOURCE_DIR})
    add_test(NAME test_embodiment_${_name}_is_not_shipped_list COMMAND rsim list embodiments)
    add_test(NAME test_embodiment_${_name}_is_not_shipped_schema COMMAND rsim schema manifest)
    set_tests_properties(test_embodiment_${_name}_is_not_shipped_list
                         test_embodiment_${_name}_is_not_shipped_schema PROPERTIES
                         PASS_REGULAR_EXPRESSION "aloha"
                         FAIL_REGULAR_EXPRESSION "\"?${_name}\"?[ ,\n]" LABELS "unit" TIMEOUT 60)
  endforeach()
endif()
