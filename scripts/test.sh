#!/usr/bin/env bash
# Quick start, step 2 of 2: run the whole test suite (ctest), building first if needed.
# .ci/run calls exactly this. Extra arguments go to ctest (e.g. -R manifest).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${RSIM_BUILD_DIR:-build}
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRSIM_WERROR=ON >/dev/null
fi
cmake --build "$build_dir" -j "$(nproc)"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" -LE benchmark "$@"
