rsim_add_test(cli_test SRCS cli_test.cc LIBS rsim::eval)
rsim_add_test(rollout_test SRCS rollout_test.cc LIBS rsim::eval)
rsim_add_test(check_command_test SRCS check_command_test.cc LIBS rsim::eval)
rsim_add_test(aloha_rollout_test SRCS aloha_rollout_test.cc LIBS rsim::eval)
rsim_add_test(video_writer_test SRCS video_writer_test.cc LIBS rsim::eval)

# The exported JSON Schemas, proven by an independent validator (ajv, from npm): every in-tree
# file passes, a known-bad one fails.
find_program(NODE_EXECUTABLE node)
set(_check ${PROJECT_SOURCE_DIR}/tools/schema-check/check.mjs)
set(_schemas ${PROJECT_SOURCE_DIR}/manifest/schema)
file(GLOB _manifests ${PROJECT_SOURCE_DIR}/rskills/*/rskill.yaml)
file(GLOB _robots ${PROJECT_SOURCE_DIR}/scenes/*/robot.yaml)
file(GLOB _suites ${PROJECT_SOURCE_DIR}/eval/suites/*.yaml)
if(NODE_EXECUTABLE)
  add_test(NAME schema_ajv_manifests COMMAND ${NODE_EXECUTABLE} ${_check}
           ${_schemas}/manifest.schema.json ${_manifests}
           ${PROJECT_SOURCE_DIR}/tests/testdata/openral_v1/act-aloha.rskill.yaml)
  add_test(NAME schema_ajv_robots COMMAND ${NODE_EXECUTABLE} ${_check}
           ${_schemas}/robot.schema.json ${_robots})
  add_test(NAME schema_ajv_suites COMMAND ${NODE_EXECUTABLE} ${_check}
           ${_schemas}/suite.schema.json ${_suites})
  add_test(NAME schema_ajv_refuses_bad_manifest COMMAND ${NODE_EXECUTABLE} ${_check}
           ${_schemas}/manifest.schema.json
           ${PROJECT_SOURCE_DIR}/tests/testdata/bad/string_chunk_size.rskill.yaml)
  set_tests_properties(schema_ajv_refuses_bad_manifest PROPERTIES WILL_FAIL TRUE)
  set_tests_properties(schema_ajv_manifests schema_ajv_robots schema_ajv_suites
                       schema_ajv_refuses_bad_manifest PROPERTIES LABELS "schema" TIMEOUT 60)
else()
  message(WARNING "node not found: the ajv schema checks are not registered (run scripts/setup.sh)")
endif()
