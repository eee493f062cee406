"""Writes a tiny diffusion policy (encoder + denoiser ONNX) for rsim's tests, with the chunk that
diffusers' DDIM sampler produces from rsim's seeded noise (tests/testdata/onnx_skills/).

    .venv-export/bin/python policies/export/make_diffusion_test_models.py

PushT's contract: state [b, 2], image observation.image [b, 3, 96, 96], 16-step chunks of 2-D
actions. Random (seeded) weights: the test checks rsim's whole policy call (encode, reverse
diffusion, unnormalise) against the Python pipeline, not a skill.
"""

import math
import sys
from pathlib import Path

import numpy as np
import onnx
import torch
from torch import nn

sys.path.insert(0, str(Path(__file__).resolve().parent))
from make_diffusion_reference import ddim_chunk  # noqa: E402

OUT = Path(__file__).resolve().parents[2] / "tests" / "testdata" / "onnx_skills"
CHUNK, N_DOF, COND = 16, 2, 16
SCHEDULE = {"train_steps": "100", "beta_schedule": "squaredcos_cap_v2", "prediction": "epsilon",
            "sampler": "ddim", "inference_steps": "10", "clip_sample": "1.0",
            "set_alpha_to_one": "1"}
SCALE, OFFSET = [200.0, 150.0], [256.0, 250.0]


class Encoder(nn.Module):
    def __init__(self):
        super().__init__()
        self.conv = nn.Sequential(nn.Conv2d(3, 8, 5, stride=4, padding=2), nn.ReLU(),
                                  nn.Conv2d(8, 8, 3, stride=2, padding=1), nn.ReLU())
        self.out = nn.Linear(8 * 12 * 12 + N_DOF, COND)

    def forward(self, state, image):
        features = self.conv(image - 0.5).flatten(1)
        return torch.tanh(self.out(torch.cat([features, state / 512.0], dim=1)))


class Denoiser(nn.Module):
    def __init__(self):
        super().__init__()
        self.net = nn.Sequential(nn.Linear(CHUNK * N_DOF + 16 + COND, 64), nn.Mish(),
                                 nn.Linear(64, CHUNK * N_DOF))

    def forward(self, noisy_action, timestep, global_cond):
        half = 8
        freqs = torch.exp(torch.arange(half, dtype=torch.float32) * (-math.log(10000.0) / half))
        angles = timestep.float().unsqueeze(1) * freqs.unsqueeze(0)
        embedding = torch.cat([angles.sin(), angles.cos()], dim=1)
        x = torch.cat([noisy_action.flatten(1), embedding, global_cond], dim=1)
        return self.net(x).reshape(noisy_action.shape)


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    torch.manual_seed(3)
    encoder, denoiser = Encoder().eval(), Denoiser().eval()
    state = torch.tensor([[300.0, 180.0]])
    image = torch.from_numpy(np.random.default_rng(4).integers(0, 256, (96, 96, 3), np.uint8))
    image_f = image.permute(2, 0, 1).unsqueeze(0).float() / 255.0

    torch.onnx.export(encoder, (state, image_f), str(OUT / "tiny_diffusion_encoder.onnx"),
                      dynamo=False, opset_version=17,
                      input_names=["observation.state", "observation.image"],
                      output_names=["global_cond"],
                      dynamic_axes={"observation.state": {0: "batch"},
                                    "observation.image": {0: "batch"},
                                    "global_cond": {0: "batch"}})
    noisy = torch.zeros(1, CHUNK, N_DOF)
    path = OUT / "tiny_diffusion_denoiser.onnx"
    torch.onnx.export(denoiser, (noisy, torch.tensor([5]), torch.zeros(1, COND)), str(path),
                      dynamo=False, opset_version=17,
                      input_names=["noisy_action", "timestep", "global_cond"],
                      output_names=["prediction"],
                      dynamic_axes={"noisy_action": {0: "batch"}, "timestep": {0: "batch"},
                                    "global_cond": {0: "batch"}, "prediction": {0: "batch"}})
    proto = onnx.load(str(path))
    for key, value in SCHEDULE.items():
        entry = proto.metadata_props.add()
        entry.key, entry.value = f"rsim.diffusion.{key}", value
    for key, values in (("rsim.action_scale", SCALE), ("rsim.action_offset", OFFSET)):
        entry = proto.metadata_props.add()
        entry.key, entry.value = key, ",".join(str(v) for v in values)
    onnx.save(proto, str(path))

    # The expected chunk: DDIM from rsim's noise for episode seed 1000 (no per-step noise).
    sample = ddim_chunk(encoder, denoiser, state, image_f, 1000, (CHUNK, N_DOF))
    action = sample * np.array(SCALE, np.float32) + np.array(OFFSET, np.float32)
    np.save(OUT / "tiny_diffusion.observation.state.npy", state.numpy())
    np.save(OUT / "tiny_diffusion.observation.image.npy", image.numpy())
    np.save(OUT / "tiny_diffusion.action_seed1000.npy", action.astype(np.float32))
    print(f"wrote tiny diffusion models to {OUT}; first action {action[0]}")


if __name__ == "__main__":
    main()
