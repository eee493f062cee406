#!/usr/bin/env bash
# Creates (or brings up to date) a Python virtual environment from a pinned requirements file,
# then runs a probe that prints what was installed. The one body behind scripts/peers/setup_venv.sh
# and policies/export/setup_venv.sh. Usage: bash scripts/make_venv.sh VENV REQUIREMENTS PROBE_PY
set -euo pipefail
if [ $# -ne 3 ]; then
  echo "usage: bash scripts/make_venv.sh VENV REQUIREMENTS PROBE_PY" >&2
  exit 2
fi
venv=$1
requirements=$2
probe=$3
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/pip" install --quiet --disable-pip-version-check -r "$requirements"
"$venv/bin/python" -c "$probe"
