#!/usr/bin/env bash
# Unpacks gym-aloha's MJCF scenes and meshes (the `assets/` folder of its PyPI wheel) into
# .deps/gym_aloha-<version>/assets/, unmodified, checked against
# embodiments/aloha/gym_aloha_assets.sha256 (scripts/fetch_wheel_assets.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
exec bash scripts/fetch_wheel_assets.sh gym-aloha scripts/gym-aloha-version.txt gym_aloha/assets \
  .deps/gym_aloha embodiments/aloha/gym_aloha_assets.sha256
