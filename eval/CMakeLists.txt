# rsim::eval — the rsim command line and (later) rollouts, evaluation, results and gates.

# The commit the binary is built from, refreshed at every build (cmake/GitRevision.cmake).
set(RSIM_GIT_REVISION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/eval/git_revision.h)
add_custom_target(rsim_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${RSIM_GIT_REVISION_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitRevision.cmake
  BYPRODUCTS ${RSIM_GIT_REVISION_HEADER}
  VERBATIM)

add_library(rsim_eval
  action_schedule.cc
  bench_command.cc
  bench_loops.cc
  bench_peers.cc
  batch_jobs.cc
  bench_probe.cc
  bench_remote.cc
  build_info.cc
  check_command.cc
  collect_command.cc
  cli.cc
  eval_command.cc
  execute.cc
  fault_injection.cc
  gate.cc
  gate_command.cc
  interrupt.cc
  inventory_command.cc
  journal.cc
  matrix.cc
  nightly_command.cc
  nightly_page.cc
  plan.cc
  policy_command.cc
  progress.cc
  render_command.cc
  replay_command.cc
  report.cc
  session.cc
  subprocess.cc
  submit_command.cc
  results.cc
  rollout.cc
  run_command.cc
  video_writer.cc
  watchdog.cc
  workspace.cc
  writeback.cc
)
add_library(rsim::eval ALIAS rsim_eval)
rsim_target_defaults(rsim_eval)
target_link_libraries(rsim_eval PRIVATE ${OpenCV_LIBS} HDF5::HDF5)
target_include_directories(rsim_eval SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(rsim_eval PUBLIC rsim::manifest rsim::sim rsim::policies rsim::embodiments
                                PRIVATE CLI11::CLI11 OpenSSL::Crypto)
target_link_libraries(rsim_eval PUBLIC rsim::nn)
add_dependencies(rsim_eval rsim_git_revision)
target_include_directories(rsim_eval PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(rsim_eval PRIVATE RSIM_VERSION="${PROJECT_VERSION}")

add_executable(rsim main.cc)
rsim_target_defaults(rsim)
target_link_libraries(rsim PRIVATE rsim::eval)
