#!/usr/bin/env bash
# The equivalence check of docs/remote_policies.md: a skill's ONNX export run in-process by rsim's
# executor, and the same file served by onnxruntime (serve.py --policy onnx, on 127.0.0.1, the
# `rsim` mapping, so the server sees exactly what the in-process policy sees), over one suite's
# seeds. The two differ only in floating point; a closed loop can amplify that, so outcomes may
# differ: the report pairs them episode by episode (compare_outcomes.py).
#
# Usage: bash scripts/openpi/equivalence.sh [--skill act-aloha] [--suite rsim_aloha_transfer_cube]
#                                           [--jobs 2] [--out DIR]
# Needs build/eval/rsim (or $RSIM_BIN) and .venv-openpi (bash scripts/openpi/setup_venv.sh).
set -euo pipefail
cd "$(dirname "$0")/../.."
skill=act-aloha
suite=rsim_aloha_transfer_cube
jobs=2
out=results/equivalence/$(date -u +%Y%m%dT%H%M%SZ)
while [ $# -gt 0 ]; do
  case $1 in
    --skill) skill=$2; shift 2 ;;
    --suite) suite=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "equivalence.sh: unknown argument '$1' (expected --skill, --suite, --jobs, --out)" >&2
       exit 2 ;;
  esac
done
rsim=${RSIM_BIN:-build/eval/rsim}
python=${RSIM_OPENPI_VENV:-.venv-openpi}/bin/python
[ -x "$rsim" ] || { echo "equivalence.sh: no $rsim: build rsim first (scripts/setup.sh)" >&2; exit 2; }
[ -x "$python" ] || { echo "equivalence.sh: no $python: run bash scripts/openpi/setup_venv.sh" >&2; exit 2; }
manifest=rskills/$skill/rskill.yaml
[ -f "$manifest" ] || { echo "equivalence.sh: no skill '$skill' ($manifest)" >&2; exit 2; }
model=$(sed -n 's|^weights_uri: local://\(.*\.onnx\)$|\1|p' "$manifest")
[ -n "$model" ] || { echo "equivalence.sh: $manifest has no weights_uri: local://MODEL.onnx" >&2; exit 2; }
mkdir -p "$out"

"$python" scripts/openpi/serve.py --policy onnx --model "rskills/$skill/$model" >"$out/server.log" 2>&1 &
server=$!
trap 'kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true' EXIT
port=
for _ in $(seq 1 300); do  # at most 60 s for onnxruntime to load
  port=$(sed -n 's/^port \([0-9]*\)$/\1/p' "$out/server.log")
  [ -n "$port" ] && break
  kill -0 "$server" 2>/dev/null || { cat "$out/server.log" >&2; exit 4; }
  sleep 0.2
done
[ -n "$port" ] || { echo "equivalence.sh: the server did not start in 60 s" >&2; exit 4; }

echo "equivalence: $skill on $suite, in-process" >&2
"$rsim" eval --skill "$skill" --suite "$suite" --jobs "$jobs" --out "$out/in_process"
echo "equivalence: $skill on $suite, served by onnxruntime at ws://127.0.0.1:$port" >&2
"$rsim" eval --skill "$skill" --suite "$suite" --jobs "$jobs" --out "$out/served" \
  --policy "ws://127.0.0.1:$port" --policy-mapping rsim
{
  echo "# $skill on $suite: in-process (rsim's executor) vs served (onnxruntime)"
  echo
  echo "$("$python" -c 'import onnxruntime; print("onnxruntime", onnxruntime.__version__)'), $("$rsim" --version)"
  echo
  python3 scripts/openpi/compare_outcomes.py "$out/in_process/result.json" "$out/served/result.json" \
    --names in-process served
} | tee "$out/equivalence.md"
