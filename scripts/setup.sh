#!/usr/bin/env bash
# Quick start, step 1 of 2: install what is missing, build rsim, run the main job.
# Debian 12 (bookworm). Every dependency comes from a registry by name:
#   - Debian packages (release pinned: bookworm), listed in scripts/debian-packages.txt;
#   - MuJoCo's C SDK from the PyPI wheel, version pinned in scripts/mujoco-version.txt;
#   - npm packages pinned exactly in tools/schema-check/package-lock.json (schema cross-check).
# Re-running is cheap: installed packages are skipped and the build is incremental.
#   scripts/setup.sh [--no-run]     --no-run: install and build only
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
run_main_job=1
[ "${1:-}" = "--no-run" ] && run_main_job=0

. /etc/os-release
if [ "${VERSION_CODENAME:-}" != "bookworm" ]; then
  echo "setup: rsim pins Debian 12 (bookworm); this is ${PRETTY_NAME:-unknown}. Continuing." >&2
fi

sudo_cmd=""
[ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"

mapfile -t packages < <(grep -v '^\s*#' scripts/debian-packages.txt | grep -v '^\s*$')
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm run the independent JSON Schema validator; any Node >= 18 already here is fine.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then missing+=(nodejs npm); fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ -f tools/schema-check/package-lock.json ] && [ ! -d tools/schema-check/node_modules ]; then
  echo "setup: installing the pinned npm packages of tools/schema-check"
  (cd tools/schema-check && npm ci --ignore-scripts --no-audit --no-fund --silent)
fi

bash scripts/fetch_mujoco.sh
# gym-aloha's and Meta-World's own scenes (the reference benchmarks), unpacked from their pinned
# wheels and hash-checked
bash scripts/fetch_gym_aloha.sh
bash scripts/fetch_metaworld.sh

build_dir=${RSIM_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRSIM_WERROR=ON >/dev/null
cmake --build "$build_dir" -j "$(nproc)"

if [ "$run_main_job" = 1 ]; then
  # The main job: rsim's own ACT policy (rskills/act-aloha/act.onnx, run in-process by rsim's
  # ONNX executor) on the ALOHA transfer-cube task.
  echo "setup: main job: rsim run --skill act-aloha"
  "$build_dir/eval/rsim" run --skill act-aloha
fi
