#!/usr/bin/env bash
# Creates .venv-gym-aloha-exact/: gym-aloha 0.1.5 (installed --no-deps: it declares mujoco < 3.9.0)
# on mujoco 3.17.0, rsim's version, with dm-control 1.0.50 (scripts/peers/exact_requirements.txt).
# For the exactness fixtures only; `rsim bench` and the as-installed comparisons use .venv-peers.
# Usage: bash scripts/peers/setup_exact_venv.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
venv=${RSIM_EXACT_VENV:-.venv-gym-aloha-exact}
bash scripts/make_venv.sh "$venv" scripts/peers/exact_requirements.txt "import mujoco; print('mujoco', mujoco.__version__)"
read -r version _ <scripts/gym-aloha-version.txt
"$venv/bin/pip" install --quiet --disable-pip-version-check --no-deps "gym-aloha==$version"
"$venv/bin/python" -c "from importlib import metadata as m; \
print(*(f'{d} {m.version(d)}' for d in ('gym-aloha', 'dm-control', 'mujoco', 'numpy')), sep=', ')"
