#!/usr/bin/env bash
# A relocatable install (cmake/RsimInstall.cmake): install to P1, move it to P2, and run the main
# job from / with an empty environment. Then no source or build path may be in the binary.
# Usage: relocatable_install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$(cd "$2" && pwd -P)
build_abs=$(cd "$build" && pwd -P)
scratch=$(mktemp -d "${TMPDIR:-/tmp}/rsim_install_test.XXXXXX")
trap 'rm -rf "$scratch"' EXIT

cmake --install "$build" --prefix "$scratch/p1" --strip >"$scratch/install.log"
mv "$scratch/p1" "$scratch/p2"
rsim=$scratch/p2/bin/rsim

fail() { echo "relocatable_install_test: $*" >&2; exit 1; }

# The main job, from /, with nothing in the environment: the data must come from P2/share/rsim.
run_log=$scratch/run.log
(cd / && env -i "$rsim" run --skill act-aloha --episodes 1) >"$run_log" 2>&1 ||
  { cat "$run_log"; fail "rsim run --skill act-aloha failed from the moved install"; }
grep -q "episode   1/1" "$run_log" || { cat "$run_log"; fail "no episode reported"; }

# Every suite is found from the install (rsim's own, and the reference suites).
suites=$(cd / && env -i "$rsim" list suites)
expected=$(find "$source/eval/suites" -name '*.yaml' | wc -l)
listed=$(grep -cE "^[a-z][a-z0-9_]* +[a-z]" <<<"$suites" || true)
[ "$listed" -eq "$expected" ] || { echo "$suites"; fail "listed $listed suites, expected $expected"; }

# A reference task runs on the scenes installed with it, checked against their hashes.
reference_log=$scratch/reference.log
(cd / && env -i "$rsim" run --embodiment aloha --task transfer_cube_gym_aloha --policy scripted \
  --episodes 1) >"$reference_log" 2>&1 ||
  { cat "$reference_log"; fail "the gym-aloha task failed from the moved install"; }
grep -q "success 1/1" "$reference_log" || { cat "$reference_log"; fail "its episode did not succeed"; }
# And a Meta-World task: its scenes, hash list and ledger installed with it.
(cd / && env -i "$rsim" run --embodiment sawyer --task reach_metaworld --policy scripted \
  --episodes 1) >"$reference_log" 2>&1 ||
  { cat "$reference_log"; fail "the Meta-World task failed from the moved install"; }
grep -q "success 1/1" "$reference_log" || { cat "$reference_log"; fail "its episode did not succeed"; }

# No source or build path compiled in.
if strings "$rsim" | grep -F -e "$source" -e "$build_abs"; then
  fail "the installed binary names the source or build tree (above)"
fi
echo "relocatable install: ran act-aloha, the gym-aloha and a Meta-World task from /, listed $listed suites, no source path in the binary"
