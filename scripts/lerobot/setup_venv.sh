#!/usr/bin/env bash
# Creates .venv-lerobot/ with lerobot 0.4.4 and the export tools it works with
# (scripts/lerobot/requirements.txt). Several GiB: PyPI's torch wheel brings its CUDA libraries.
# Usage: bash scripts/lerobot/setup_venv.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
exec bash scripts/make_venv.sh "${RSIM_LEROBOT_VENV:-.venv-lerobot}" scripts/lerobot/requirements.txt \
  "import lerobot, torch, onnx, onnxruntime; from importlib.metadata import version; \
print('lerobot', version('lerobot'), 'torch', torch.__version__, 'onnx', onnx.__version__, \
'onnxruntime', onnxruntime.__version__)"
