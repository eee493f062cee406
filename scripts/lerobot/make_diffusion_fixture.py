"""lerobot's own Diffusion Policy sampling as test data for the C++ side (no Python in ctest).

lerobot's smallest Diffusion Policy still carries a ResNet-18 (45 MB), too large to commit. The
part rsim implements itself is everything after the encoder: the observation history, the
reverse diffusion (DDPM's per-step noise included), the unnormalisation and the chunk schedule.
So this script makes a small Diffusion Policy with lerobot's own classes (DDPM, 100 train
steps, n_obs_steps 2, horizon 8, n_action_steps 4, U-Net channels 8 and 16) and runs one episode
of select_action with rsim's noise stream injected (policies/export/lerobot_diffusion.py), the
state varying every step and the camera image fixed. With the image fixed, lerobot's encoder is
an affine map of the state (its normalisation) beside constant image features, which a small
model reproduces; the script checks it against lerobot's encoder on every step. It writes to OUT:

  encoder.onnx   the reduced encoder: observation.state [1, 4] -> global_cond [1, 36]
  denoiser.onnx  lerobot's U-Net as import_lerobot.py exports it, with its metadata
  states.npy     float32 [steps, 4]: the raw state of each step
  actions.npy    float32 [steps, 4]: lerobot's post-processed select_action per step
  fixture.json   the configuration, the encoder check, versions and the command

tests/eval/lerobot_diffusion_fixture_test.cc runs rsim's diffusion policy on them and must
reproduce the actions. Run in .venv-lerobot:

    .venv-lerobot/bin/python scripts/lerobot/make_diffusion_fixture.py tests/testdata/lerobot_diffusion
"""

import argparse
import json
import pathlib
import sys
import tempfile
from importlib.metadata import version

import numpy as np
import torch

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "policies" / "export"))
import import_lerobot  # noqa: E402
import lerobot_diffusion  # noqa: E402

STEPS = 14  # several chunk boundaries of 4 actions


def reduced_encoder(policy, preprocessor, batches: list, work: pathlib.Path):
    """encoder.onnx for the episode's fixed image: the state's normalisation (affine, measured on
    lerobot's pre-processor) and lerobot's image features, checked against lerobot's encoder on
    every step (the largest absolute difference is returned)."""
    def condition(batch):
        return lerobot_diffusion.step_condition(policy, preprocessor, batch, "observation.state")

    image = batches[0]["observation.images.top"]
    zero = condition({"observation.state": torch.zeros(1, 4), "observation.images.top": image})
    one = condition({"observation.state": torch.ones(1, 4), "observation.images.top": image})

    class Reduced(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.register_buffer("scale", (one - zero)[:, :4])
            self.register_buffer("offset", zero[:, :4])
            self.register_buffer("image_features", zero[:, 4:])

        def forward(self, state):
            return torch.cat([state * self.scale + self.offset, self.image_features], dim=1)

    reduced = Reduced().eval()
    error = max(float((reduced(b["observation.state"]) - condition(b)).abs().max()) for b in batches)
    if error > 1e-6:
        raise RuntimeError(f"the reduced encoder differs from lerobot's by {error}")
    out = work / "encoder.onnx"
    torch.onnx.export(reduced, (torch.zeros(1, 4),), str(out), opset_version=17,
                      input_names=["observation.state"], output_names=["global_cond"], dynamo=False)
    return out, error


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", type=pathlib.Path)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        work = pathlib.Path(scratch)
        checkpoint = work / "checkpoint"
        command = [sys.executable, str(ROOT / "scripts/lerobot/make_checkpoint.py"),
                   str(checkpoint), "--type", "diffusion", "--scheduler", "DDPM",
                   "--chunk-size", "8", "--n-action-steps", "4", "--state-dim", "4",
                   "--height", "48", "--width", "64", "--down-dims", "8,16", "--seed", "11"]
        import subprocess

        subprocess.run(command, check=True, capture_output=True)
        config = json.loads((checkpoint / "config.json").read_text())
        policy, preprocessor, postprocessor = import_lerobot.load(checkpoint, "diffusion")
        keys = ["observation.state", "observation.images.top"]
        example = import_lerobot.random_inputs(keys, config, 0)
        _, denoiser = lerobot_diffusion.export(policy, preprocessor, postprocessor, keys, example,
                                               4, work)
        rng = np.random.default_rng(3)
        image = torch.from_numpy(rng.random((1, 3, 48, 64)).astype(np.float32))
        states = rng.normal(0, 0.5, (STEPS, 4)).astype(np.float32)
        batches = [{"observation.state": torch.from_numpy(states[t:t + 1]),
                    "observation.images.top": image} for t in range(STEPS)]
        encoder, encoder_error = reduced_encoder(policy, preprocessor, batches, work)
        actions = lerobot_diffusion.lerobot_episode(policy, preprocessor, postprocessor, batches)
        args.out.mkdir(parents=True, exist_ok=True)
        for model in (encoder, denoiser):
            (args.out / model.name).write_bytes(model.read_bytes())
        np.save(args.out / "states.npy", states)
        np.save(args.out / "actions.npy", actions.astype(np.float32))
        (args.out / "fixture.json").write_text(json.dumps({
            "policy": "lerobot DiffusionPolicy, random initialisation",
            "n_obs_steps": config["n_obs_steps"], "horizon": config["horizon"],
            "n_action_steps": config["n_action_steps"],
            "noise_scheduler_type": config["noise_scheduler_type"],
            "num_train_timesteps": config["num_train_timesteps"],
            "steps": STEPS, "noise_seed": 0,
            "reduced_encoder_max_abs_error": encoder_error,
            "versions": {p: version(p) for p in ("lerobot", "torch", "diffusers")},
            "command": " ".join(["make_diffusion_fixture.py", str(args.out)]),
        }, indent=1) + "\n")
    print(f"make_diffusion_fixture: {STEPS} steps, U-Net "
          f"{(args.out / 'denoiser.onnx').stat().st_size // 1024} KiB -> {args.out}")


if __name__ == "__main__":
    main()
