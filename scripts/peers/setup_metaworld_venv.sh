#!/usr/bin/env bash
# Creates .venv-metaworld/: Meta-World 3.1.1 on its own mujoco 3.3.0 (a version gap to rsim's
# 3.17.0, which the recorded parity bounds measure); with --exact, .venv-metaworld-exact/:
# Meta-World installed --no-deps on mujoco 3.17.0, rsim's version, for the exactness fixtures.
# Only the peer scripts that run Meta-World itself need them; ctest checks rsim against their
# committed output without them.
# Usage: bash scripts/peers/setup_metaworld_venv.sh [--exact]
set -euo pipefail
cd "$(dirname "$0")/../.."
probe="from importlib import metadata as m; print(*(f'{d} {m.version(d)}' for d in ('metaworld', 'mujoco', 'numpy')), sep=', ')"
if [ "${1:-}" = --exact ]; then
  venv=${RSIM_METAWORLD_EXACT_VENV:-.venv-metaworld-exact}
  bash scripts/make_venv.sh "$venv" scripts/peers/metaworld_exact_requirements.txt "import mujoco"
  read -r version _ <scripts/metaworld-version.txt
  "$venv/bin/pip" install --quiet --disable-pip-version-check --no-deps "metaworld==$version"
  "$venv/bin/python" -c "$probe"
else
  bash scripts/make_venv.sh "${RSIM_METAWORLD_VENV:-.venv-metaworld}" \
    scripts/peers/metaworld_requirements.txt "$probe"
fi
