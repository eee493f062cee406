#!/usr/bin/env bash
# Creates .venv-peers/ with the pinned peer packages (scripts/peers/requirements.txt) that
# `rsim bench` compares rsim against. About 700 MiB. Usage: bash scripts/peers/setup_venv.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
exec bash scripts/make_venv.sh "${RSIM_PEERS_VENV:-.venv-peers}" scripts/peers/requirements.txt \
  "from importlib import metadata as m; \
print(*(f'{d} {m.version(d)}' for d in ('onnxruntime', 'gym-aloha', 'mujoco')), sep=', ')"
