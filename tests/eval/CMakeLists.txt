rsim_add_test(cli_test SRCS cli_test.cc LIBS rsim::eval)
rsim_add_test(bench_command_test SRCS bench_command_test.cc LIBS rsim::eval)
rsim_add_test(policy_command_test SRCS policy_command_test.cc LIBS rsim::eval)
rsim_add_test(rollout_test SRCS rollout_test.cc LIBS rsim::eval)
rsim_add_test(lerobot_diffusion_fixture_test SRCS lerobot_diffusion_fixture_test.cc LIBS rsim::eval)
rsim_add_test(session_test SRCS session_test.cc LIBS rsim::eval)
rsim_add_test(collect_command_test SRCS collect_command_test.cc LIBS rsim::eval)
rsim_add_test(onnx_skill_test SRCS onnx_skill_test.cc LIBS rsim::eval)
rsim_add_test(check_command_test SRCS check_command_test.cc LIBS rsim::eval)
rsim_add_test(untrusted_skill_test SRCS untrusted_skill_test.cc LIBS rsim::eval)
rsim_add_test(aloha_rollout_test SRCS aloha_rollout_test.cc LIBS rsim::eval)
rsim_add_test(eval_test SRCS eval_test.cc LIBS rsim::eval)
# eval's three steps, each on its own.
rsim_add_test(plan_test SRCS plan_test.cc LIBS rsim::eval)
rsim_add_test(execute_test SRCS execute_test.cc LIBS rsim::eval)
rsim_add_test(report_test SRCS report_test.cc LIBS rsim::eval)
rsim_add_test(gate_test SRCS gate_test.cc LIBS rsim::eval)
rsim_add_test(nightly_test SRCS nightly_test.cc LIBS rsim::eval)
rsim_add_test(nightly_page_test SRCS nightly_page_test.cc LIBS rsim::eval)
# The nightly page in a real headless browser (Debian's chromium): parsed structure and a
# screenshot (tests/eval/nightly_page_browser_test.sh).
add_test(NAME nightly_page_browser
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/nightly_page_browser_test.sh $<TARGET_FILE:rsim>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(nightly_page_browser PROPERTIES LABELS "unit" TIMEOUT 300)
rsim_add_test(matrix_test SRCS matrix_test.cc LIBS rsim::eval)
rsim_add_test(video_writer_test SRCS video_writer_test.cc LIBS rsim::eval)
# Soak: 200 episodes with rendering in one process (RSS and fd growth). Select it with -R SoakTest.
rsim_add_test(soak_test SRCS soak_test.cc LIBS rsim::eval)
rsim_add_test(zero_alloc_test SRCS zero_alloc_test.cc ../counting_allocator.cc LIBS rsim::eval)
# Reliability: latency budget and watchdog, divergence, journal and write-path kill points, and
# child processes of the built rsim (hang + watchdog + --resume, SIGKILL, SIGINT).
rsim_add_test(latency_test SRCS latency_test.cc LIBS rsim::eval)
rsim_add_test(divergence_test SRCS divergence_test.cc LIBS rsim::eval)
rsim_add_test(results_test SRCS results_test.cc LIBS rsim::eval)
rsim_add_test(crash_safety_test SRCS crash_safety_test.cc LIBS rsim::eval)
rsim_add_test(child_process_test SRCS child_process_test.cc LIBS rsim::eval)
target_compile_definitions(child_process_test PRIVATE RSIM_BINARY="$<TARGET_FILE:rsim>")
add_dependencies(child_process_test rsim)

# The exported JSON Schemas, proven by an independent validator (ajv, from npm): every in-tree
# file passes, a known-bad one fails.
find_program(NODE_EXECUTABLE node)
set(_check ${PROJECT_SOURCE_DIR}/tools/schema-check/check.mjs)
set(_schemas ${PROJECT_SOURCE_DIR}/manifest/schema)
file(GLOB _manifests ${PROJECT_SOURCE_DIR}/rskills/*/rskill.yaml)
file(GLOB _robots ${PROJECT_SOURCE_DIR}/embodiments/*/robot.yaml)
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
  add_test(NAME schema_ajv_refuses_bad_policy_server COMMAND ${NODE_EXECUTABLE} ${_check}
           ${_schemas}/manifest.schema.json
           ${PROJECT_SOURCE_DIR}/tests/testdata/bad/http_policy_server.rskill.yaml)
  set_tests_properties(schema_ajv_refuses_bad_policy_server PROPERTIES WILL_FAIL TRUE)
  file(GLOB _records ${PROJECT_SOURCE_DIR}/rskills/*/eval/*.json)
  add_test(NAME schema_ajv_eval_records COMMAND ${NODE_EXECUTABLE} ${_check}
           ${PROJECT_SOURCE_DIR}/eval/schema/run_result.schema.json ${_records})
  set_tests_properties(schema_ajv_eval_records PROPERTIES LABELS "schema" TIMEOUT 60)
  # SIGINT partial results (rsim run --json, rsim eval) validate too.
  add_test(NAME schema_ajv_partial_results
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/partial_schema_check.sh $<TARGET_FILE:rsim>
                   ${NODE_EXECUTABLE} ${_check} ${PROJECT_SOURCE_DIR}/eval/schema/run_result.schema.json)
  set_tests_properties(schema_ajv_partial_results PROPERTIES LABELS "schema" TIMEOUT 120)
  set_tests_properties(schema_ajv_manifests schema_ajv_robots schema_ajv_suites
                       schema_ajv_refuses_bad_manifest PROPERTIES LABELS "schema" TIMEOUT 60)
else()
  message(WARNING "node not found: the ajv schema checks are not registered (run scripts/setup.sh)")
endif()

# The regression gates CI runs on every commit: static for every in-tree skill, and a small
# dynamic gate (the first 10 episodes) of every skill with a recorded baseline, against it (same
# seeds): each task's scripted expert, and the trained act-aloha and diffusion-pusht (their ONNX
# policies, rendered); diffusion-pusht's suite is scored by coverage, so its gate compares
# per-episode max coverage.
add_test(NAME gate_static_all
         COMMAND rsim gate --all --junit ${CMAKE_BINARY_DIR}/gate_static.xml)
set(_gated_tests gate_static_all)
file(GLOB _recorded_skills RELATIVE ${PROJECT_SOURCE_DIR}/rskills
     ${PROJECT_SOURCE_DIR}/rskills/*/eval)
# act-aloha-gym renders gym-aloha's scene at about 0.11 s per control step on llvmpipe: 10 of its
# 400-step episodes took 170 to over 300 s of the limit on this 2-core VM. Its replay is bit-exact,
# so 4 episodes catch a drift as surely.
set(_gate_episodes_act_aloha_gym 4)
foreach(_record IN LISTS _recorded_skills)
  get_filename_component(_skill ${_record} DIRECTORY)
  string(REPLACE "-" "_" _id ${_skill})
  set(_episodes 10)
  if(DEFINED _gate_episodes_${_id})
    set(_episodes ${_gate_episodes_${_id}})
  endif()
  add_test(NAME gate_dynamic_${_id}
           COMMAND rsim gate --skill ${_skill} --dynamic --episodes ${_episodes} --jobs 2
                   --junit ${CMAKE_BINARY_DIR}/gate_dynamic_${_id}.xml)
  list(APPEND _gated_tests gate_dynamic_${_id})
endforeach()
set_tests_properties(${_gated_tests} PROPERTIES LABELS "gate" TIMEOUT 300)
# The replay check bites: with every action nudged by one ulp (a stand-in for an executor change
# that moves outputs by rounding), the dynamic gate reports the record as drifted, naming the
# suite and its episodes.
add_test(NAME gate_replay_reports_drift
         COMMAND rsim gate --skill scripted-aloha-transfer-cube --dynamic --episodes 2 --jobs 2)
set_tests_properties(gate_replay_reports_drift PROPERTIES
                     LABELS "gate" TIMEOUT 120 ENVIRONMENT "RSIM_FAULT_PERTURB_ACTIONS=1"
                     PASS_REGULAR_EXPRESSION
                     "record drifted: re-record in this change: rsim_aloha_transfer_cube: 2 of 2 replayed episodes differ from the record \\(transfer_cube #0, transfer_cube #1\\); the executor and physics fingerprints match the record's")
# A replay on another kernel path than the record's is refused with the reason, not called a drift.
add_test(NAME gate_replay_refuses_another_kernel_path
         COMMAND rsim gate --skill diffusion-pusht --dynamic --episodes 2 --jobs 2)
set_tests_properties(gate_replay_refuses_another_kernel_path PROPERTIES
                     LABELS "gate" TIMEOUT 120 ENVIRONMENT "RSIM_ISA=scalar"
                     PASS_REGULAR_EXPRESSION
                     "baseline not comparable: recorded on kernel path avx2, (this run used scalar \\(RSIM_ISA\\)|which this CPU lacks)")

# The compatibility matrix as users run it: exit 1 if any verdict differs from the expectation.
add_test(NAME check_all_matrix COMMAND rsim check --all)
set_tests_properties(check_all_matrix PROPERTIES LABELS "gate" TIMEOUT 300)

rsim_add_test(remote_policy_test SRCS remote_policy_test.cc LIBS rsim::eval)
target_compile_definitions(remote_policy_test
                           PRIVATE RSIM_TEST_POLICY_SERVER="$<TARGET_FILE:test_policy_server>")
add_dependencies(remote_policy_test test_policy_server)

# Past one machine: `rsim submit slurm` against a real one-node Slurm that each case starts on
# loopback (scripts/slurm/local_cluster.sh, Debian's slurmctld, slurmd and munge) and stops by
# its daemons' pids: a 4-shard array merges into the single run's result, a requeued task
# resumes from its journal, a failing shard fails the merge by name and records nothing. Longer
# than the default timeout: a case waits up to 150 s for its jobs, and a case ctest kills would
# leave its daemons running (the tear-down that stops them would not run).
rsim_add_test(slurm_test SRCS slurm_test.cc LIBS rsim::eval LABELS slurm TIMEOUT 300)
target_compile_definitions(slurm_test PRIVATE RSIM_BINARY="$<TARGET_FILE:rsim>")
add_dependencies(slurm_test rsim)
rsim_add_test(batch_jobs_test SRCS batch_jobs_test.cc LIBS rsim::eval)
rsim_add_test(submit_command_test SRCS submit_command_test.cc LIBS rsim::eval)
rsim_add_test(replay_command_test SRCS replay_command_test.cc LIBS rsim::eval)
