# rsim::eval — the rsim command line and (later) rollouts, evaluation, results and gates.
execute_process(COMMAND git -C "${PROJECT_SOURCE_DIR}" rev-parse --short=12 HEAD
                OUTPUT_VARIABLE RSIM_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT RSIM_GIT_REVISION)
  set(RSIM_GIT_REVISION "unknown")
endif()

add_library(rsim_eval
  bench_command.cc
  check_command.cc
  collect_command.cc
  cli.cc
  eval_command.cc
  fault_injection.cc
  gate.cc
  gate_command.cc
  interrupt.cc
  journal.cc
  matrix.cc
  nightly_command.cc
  policy_command.cc
  render_command.cc
  session.cc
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
target_link_libraries(rsim_eval PUBLIC rsim::manifest rsim::sim rsim::policies PRIVATE CLI11::CLI11 OpenSSL::Crypto)
target_link_libraries(rsim_eval PUBLIC rsim::nn)
target_compile_definitions(rsim_eval PRIVATE
  RSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RSIM_VERSION="${PROJECT_VERSION}"
  RSIM_GIT_REVISION="${RSIM_GIT_REVISION}")

add_executable(rsim main.cc)
rsim_target_defaults(rsim)
target_link_libraries(rsim PRIVATE rsim::eval)
