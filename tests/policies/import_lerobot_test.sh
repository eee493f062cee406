#!/usr/bin/env bash
# policies/export/import_lerobot.py against lerobot itself (ctest label lerobot, registered where
# .venv-lerobot exists): checkpoints made by lerobot's own classes (scripts/lerobot/
# make_checkpoint.py) become rSkills that match lerobot's inference, per call and over an episode
# of select_action against rsim replay (the importer refuses to write one that differs by more
# than 1e-4), pass rsim validate and rsim check, and run under rsim run: ACT chunked
# (n_action_steps 10), with temporal ensembling, and in the layout of lerobot before 0.4
# (migrated by lerobot's own tool); Diffusion Policy with DDIM (10 steps) and
# with DDPM (100), both with lerobot's observation history of 2, rsim's noise injected into
# lerobot's sampler. A checkpoint for another embodiment and an unsupported policy type are
# refused with the reason, nothing written.
#   import_lerobot_test.sh VENV_PYTHON RSIM
set -euo pipefail
python=$1
rsim=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d /tmp/rsim_import_lerobot.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "import_lerobot_test: $*" >&2; exit 1; }

"$python" "$root/scripts/lerobot/make_checkpoint.py" "$work/ckpt-chunked" --n-action-steps 10 >/dev/null
"$python" "$root/scripts/lerobot/make_checkpoint.py" "$work/ckpt-ensembled" \
  --temporal-ensemble-coeff 0.01 --seed 1 >/dev/null
# The same policy (seed 0) as lerobot wrote checkpoints before 0.4: normalisation buffers inside
# model.safetensors, no processor files; the importer migrates it with lerobot's own tool.
"$python" "$root/scripts/lerobot/make_checkpoint.py" "$work/ckpt-legacy" --n-action-steps 10 \
  --legacy >/dev/null
"$python" "$root/scripts/lerobot/make_checkpoint.py" "$work/ckpt-ddim" --type diffusion \
  --scheduler DDIM --inference-steps 10 --seed 2 >/dev/null
"$python" "$root/scripts/lerobot/make_checkpoint.py" "$work/ckpt-ddpm" --type diffusion \
  --scheduler DDPM --seed 3 >/dev/null

for kind in chunked ensembled legacy ddim ddpm; do
  log=$work/import-$kind.log
  "$python" "$root/policies/export/import_lerobot.py" "$work/ckpt-$kind" --embodiment aloha \
    --out "$work/skill-$kind" --rsim "$rsim" >"$log" 2>&1 || { cat "$log"; fail "$kind: import failed"; }
  grep -E "^import_lerobot: (against lerobot|one episode)" "$log"
  grep -q "^import_lerobot: one episode" "$log" || fail "$kind: no episode check"
  grep -q "^rsim validate: ok" "$log" || { cat "$log"; fail "$kind: rsim validate"; }
  grep -q "^rsim check: ok" "$log" || { cat "$log"; fail "$kind: rsim check"; }
  "$rsim" run --skill "$work/skill-$kind" --episodes 1 --max-steps 20 >"$work/run-$kind.log" 2>&1 ||
    { cat "$work/run-$kind.log"; fail "$kind: rsim run"; }
done
grep -q "^n_action_steps: 10$" "$work/skill-chunked/rskill.yaml" || fail "chunked: no n_action_steps 10"
grep -q "^  temporal_ensemble_coeff: 0.01$" "$work/skill-ensembled/rskill.yaml" ||
  fail "ensembled: no temporal_ensemble_coeff"
grep -q '"checkpoint_sha256"' "$work/skill-chunked/provenance.json" || fail "no checkpoint hashes"
grep -q "^import_lerobot: a checkpoint from before lerobot 0.4" "$work/import-legacy.log" ||
  fail "legacy: not migrated"
grep -q '"migrated_from_pre_0_4": true' "$work/skill-legacy/provenance.json" || fail "legacy: provenance"
# Migrated, the old layout is the same policy: both exports give the same chunk.
"$python" - "$work/skill-chunked/model.onnx" "$work/skill-legacy/model.onnx" <<'PY' ||
import sys
import numpy as np
import onnxruntime
a, b = (onnxruntime.InferenceSession(m) for m in sys.argv[1:])
rng = np.random.default_rng(0)
feed = {i.name: rng.random(i.shape).astype(np.float32) for i in a.get_inputs()}
x, y = a.run(None, feed)[0], b.run(None, feed)[0]
sys.exit(0 if np.allclose(x, y, rtol=1e-5, atol=1e-6) else f"legacy differs: {np.abs(x - y).max()}")
PY
  fail "legacy: the migrated checkpoint is not the same policy"
for kind in ddim ddpm; do
  grep -q "^model_family: diffusion$" "$work/skill-$kind/rskill.yaml" || fail "$kind: not a diffusion skill"
  grep -q "^  observation_encoder: encoder.onnx$" "$work/skill-$kind/rskill.yaml" || fail "$kind: no encoder"
  grep -q "^n_action_steps: 10$" "$work/skill-$kind/rskill.yaml" || fail "$kind: no n_action_steps 10"
done

# Refusals: before any export work, with the reason (exit 2), nothing written.
#   expect_refusal LABEL CHECKPOINT EMBODIMENT: the log is $work/LABEL.log
expect_refusal() {
  local label=$1 code=0
  "$python" "$root/policies/export/import_lerobot.py" "$2" --embodiment "$3" \
    --out "$work/refused-$label" --rsim "$rsim" >"$work/$label.log" 2>&1 || code=$?
  [ "$code" = 2 ] || { cat "$work/$label.log"; fail "$label: exit $code, expected 2"; }
  [ ! -e "$work/refused-$label" ] || fail "$label: something was written"
}
expect_refusal ur5e "$work/ckpt-chunked" ur5e
grep -q "state feature 'observation.state' has shape \[14\]; ur5e's state has 6 values" "$work/ur5e.log" ||
  { cat "$work/ur5e.log"; fail "ur5e: the state mismatch is not named"; }
grep -q "camera 'observation.images.top': the ur5e scene has no such camera" "$work/ur5e.log" ||
  fail "ur5e: the camera mismatch is not named"

cp -r "$work/ckpt-chunked" "$work/ckpt-vqbet"
sed -i 's/"type": "act"/"type": "vqbet"/' "$work/ckpt-vqbet/config.json"
expect_refusal vqbet "$work/ckpt-vqbet" aloha
grep -q "unsupported policy type 'vqbet'; expected one of act, diffusion" "$work/vqbet.log" ||
  { cat "$work/vqbet.log"; fail "vqbet: not named"; }
echo "import_lerobot_test: passed"
