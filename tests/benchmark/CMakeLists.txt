# Google Benchmark programs (-DRSIM_BUILD_BENCHMARKS=ON): rsim's harness against bare MuJoCo.
# Registered with the ctest label `benchmark` (a short run each); scripts/test.sh leaves them out.
function(rsim_add_benchmark name)
  add_executable(${name} ${name}.cc)
  rsim_target_defaults(${name})
  target_link_libraries(${name} PRIVATE benchmark::benchmark rsim::eval)
  target_compile_definitions(${name} PRIVATE RSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name} --benchmark_min_time=0.05
                                        --benchmark_repetitions=5
                                        --benchmark_report_aggregates_only=true)
  set_tests_properties(${name} PROPERTIES LABELS "benchmark" TIMEOUT 600)
endfunction()

rsim_add_benchmark(physics_benchmark)
rsim_add_benchmark(render_benchmark)
rsim_add_benchmark(manifest_benchmark)
rsim_add_benchmark(policy_benchmark)
