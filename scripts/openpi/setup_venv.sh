#!/usr/bin/env bash
# Creates .venv-openpi/ with openpi-client and its pinned dependencies (scripts/openpi/
# requirements.txt), for the fixture writer and the Python policy server beside it.
# Usage: bash scripts/openpi/setup_venv.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
exec bash scripts/make_venv.sh "${RSIM_OPENPI_VENV:-.venv-openpi}" scripts/openpi/requirements.txt \
  "from importlib import metadata as m; \
print(*(f'{d} {m.version(d)}' for d in ('openpi-client', 'numpy', 'msgpack', 'websockets', 'onnxruntime')), sep=', ')"
