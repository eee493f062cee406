#!/usr/bin/env bash
# Creates .venv-export/ with the pinned training and export tools (requirements.txt). About 5 GiB:
# PyPI's torch wheel brings its CUDA libraries. Usage: bash policies/export/setup_venv.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
exec bash scripts/make_venv.sh "${RSIM_EXPORT_VENV:-.venv-export}" policies/export/requirements.txt \
  "import torch, onnx, onnxruntime, h5py; print('torch', torch.__version__, \
'onnx', onnx.__version__, 'onnxruntime', onnxruntime.__version__)"
