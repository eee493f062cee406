#!/usr/bin/env bash
# Creates .venv-export/ with the pinned training and export tools (requirements.txt). About 5 GiB:
# PyPI's torch wheel brings its CUDA libraries. Usage: bash policies/export/setup_venv.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
venv=${RSIM_EXPORT_VENV:-.venv-export}
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/pip" install --quiet --disable-pip-version-check -r policies/export/requirements.txt
"$venv/bin/python" -c "import torch, onnx, onnxruntime, h5py; print('torch', torch.__version__, \
'onnx', onnx.__version__, 'onnxruntime', onnxruntime.__version__)"
