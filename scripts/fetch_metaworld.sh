#!/usr/bin/env bash
# Unpacks Meta-World's MJCF scenes, meshes and textures (the `metaworld/assets/` folder of its
# PyPI wheel) into .deps/metaworld-<version>/assets/, unmodified, checked against
# embodiments/sawyer/metaworld_assets.sha256 (scripts/fetch_wheel_assets.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
exec bash scripts/fetch_wheel_assets.sh metaworld scripts/metaworld-version.txt metaworld/assets \
  .deps/metaworld embodiments/sawyer/metaworld_assets.sha256
