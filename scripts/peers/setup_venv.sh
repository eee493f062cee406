#!/usr/bin/env bash
# Creates .venv-peers/ with the pinned peer packages (scripts/peers/requirements.txt) that
# `rsim bench` compares rsim against. About 700 MiB. Usage: bash scripts/peers/setup_venv.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
venv=${RSIM_PEERS_VENV:-.venv-peers}
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/pip" install --quiet --disable-pip-version-check -r scripts/peers/requirements.txt
"$venv/bin/python" -c "from importlib import metadata as m; \
print(*(f'{d} {m.version(d)}' for d in ('onnxruntime', 'gym-aloha', 'mujoco')), sep=', ')"
