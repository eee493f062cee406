#!/usr/bin/env bash
# Reliability checks CI runs after the normal tests (docs/reliability.md):
#   1. libFuzzer over the manifest layer (manifest_fuzzer, robot_fuzzer, suite_fuzzer) and the
#      ONNX layer (npy_fuzzer, onnx_model_fuzzer) and the msgpack-numpy decoder (msgpack_fuzzer), each for RSIM_FUZZ_SECONDS (default 45) from
#      the committed seeds (tests/fuzz/corpus/<target>), with libFuzzer seed RSIM_FUZZ_SEED
#      (default 1, so that a commit's CI run repeats; 0 draws a new one, as nightly does);
#   2. the manifest and nn unit tests under ASan+UBSan (same clang tree as the fuzzers), and with
#      RSIM_HARDENING_FULL=1 (nightly) the whole ctest suite (benchmarks aside): that needs the
#      whole project built with ASan, too slow for every commit on a 2-core runner;
#   3. with RSIM_HARDENING_FULL=1 (nightly) or RSIM_HARDENING_TSAN=1: the parallel evaluator
#      tests (EvalTest.*, 2 workers, journal and resume; ExecuteTest.*, the worker pool alone)
#      and the latency/watchdog tests (LatencyTest.*, a watchdog thread beside the rollout) under
#      TSan. The TSan tree is a second build of the whole stack (6-7 minutes on a 2-core runner),
#      so it left the per-commit run when CI neared 30 minutes.
# Only the targets these checks need are built. Any sanitizer report, crash or failing test
# fails the script. Findings land in build-asan/fuzz-artifacts/.
# Nightly: RSIM_FUZZ_SECONDS=3600 RSIM_FUZZ_SEED=0 RSIM_HARDENING_FULL=1 scripts/ci_hardening.sh
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${RSIM_FUZZ_SECONDS:-45}
fuzz_seed=${RSIM_FUZZ_SEED:-1}
cc=${RSIM_CLANG:-clang-14}
cxx=${RSIM_CLANGXX:-clang++-14}
jobs=$(nproc)
asan=${RSIM_ASAN_DIR:-build-asan}
tsan=${RSIM_TSAN_DIR:-build-tsan}
start=$SECONDS
step() { echo "== ci_hardening [$((SECONDS - start)) s]: $*"; }

# -O1 and line tables only: sanitizer builds compile about twice as fast, reports keep file:line.
common=(-G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRSIM_WERROR=ON -DRSIM_BUILD_BENCHMARKS=OFF
        -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx"
        "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only"
        "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only")

# The manifest layer's unit tests, and the executor's products and convolutions: hand-written
# AVX2/AVX-512 kernels and pointer arithmetic, where UBSan found a product of depth 0 offsetting
# a null pointer (nn/ops/sgemm.cc) once they ran here.
unit_tests=(manifest/yaml_document_test manifest/manifest_test manifest/robot_description_test
            manifest/suite_test manifest/compatibility_test core/confined_folder_test
            core/error_test nn/nn_sgemm_test nn/nn_conv_test nn/nn_executor_test)
fuzzers=(manifest robot suite npy onnx_model msgpack)
full=${RSIM_HARDENING_FULL:-0}

cmake -S . -B "$asan" "${common[@]}" -DRSIM_FUZZ=ON >/dev/null
if [ "$full" = 1 ]; then
  step "configure + build the whole ASan+UBSan tree ($asan)"
  cmake --build "$asan" -j "$jobs"
else
  step "configure + build the ASan+UBSan tree ($asan: fuzzers and ${#unit_tests[@]} unit tests)"
  targets=()
  for f in "${fuzzers[@]}"; do targets+=("${f}_fuzzer"); done
  for t in "${unit_tests[@]}"; do targets+=("$(basename "$t")"); done
  cmake --build "$asan" -j "$jobs" --target "${targets[@]}"
fi

export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_stack_use_after_return=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0}

step "fuzz: ${seconds} s per target"
artifacts=$asan/fuzz-artifacts
mkdir -p "$artifacts"
for f in "${fuzzers[@]}"; do
  work=$asan/fuzz-corpus/$f  # grows here; the committed seeds stay as they are
  mkdir -p "$work"
  "$asan/tests/fuzz/${f}_fuzzer" -max_total_time="$seconds" -seed="$fuzz_seed" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/${f}-" \
    "$work" "tests/fuzz/corpus/$f" \
    >"$artifacts/${f}.log" 2>&1 || {
    tail -n 60 "$artifacts/${f}.log"
    echo "ci_hardening: ${f}_fuzzer found a problem; reproduce with" \
         "$asan/tests/fuzz/${f}_fuzzer $artifacts/${f}-<crash file>" >&2
    exit 1
  }
  grep -E '^stat::number_of_executed_units|^Done' "$artifacts/${f}.log" | sed "s/^/  ${f}: /"
done

if [ "$full" = 1 ]; then
  step "ASan+UBSan: the whole ctest suite"
  ctest --test-dir "$asan" -LE benchmark -j "$jobs" --timeout 900 --output-on-failure \
    >"$asan/ctest.log" 2>&1 || {
    grep -E "Failed|\*\*\*|tests passed" "$asan/ctest.log" | tail -n 40
    echo "ci_hardening: tests failed under ASan+UBSan; the log is $asan/ctest.log" >&2
    exit 1
  }
  grep -E "tests passed" "$asan/ctest.log" | sed "s/^/  /"
else
  step "ASan+UBSan unit tests"
  for t in "${unit_tests[@]}"; do
    echo "  $t"
    "$asan/tests/$t" --gtest_brief=1 >"$asan/$(basename "$t").log" 2>&1 || {
      tail -n 80 "$asan/$(basename "$t").log"
      echo "ci_hardening: $t failed under ASan+UBSan" >&2
      exit 1
    }
  done
fi

if [ "$full" != 1 ] && [ "${RSIM_HARDENING_TSAN:-0}" != 1 ]; then
  step "all hardening checks passed (TSan: nightly, or RSIM_HARDENING_TSAN=1)"
  exit 0
fi

step "configure + build the TSan tree ($tsan: eval_test, execute_test, latency_test)"
cmake -S . -B "$tsan" "${common[@]}" -DRSIM_SANITIZE=thread >/dev/null
cmake --build "$tsan" -j "$jobs" --target eval_test execute_test latency_test

step "TSan: EvalTest.* (2 workers), ExecuteTest.* (1-4 workers), LatencyTest.* (watchdog thread)"
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
"$tsan/tests/eval/eval_test" --gtest_filter='EvalTest.*' --gtest_brief=1
"$tsan/tests/eval/execute_test" --gtest_filter='ExecuteTest.*' --gtest_brief=1
"$tsan/tests/eval/latency_test" --gtest_filter='LatencyTest.*' --gtest_brief=1

step "all hardening checks passed"
