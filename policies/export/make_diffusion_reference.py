"""Reference runs of diffusers' schedulers for rsim's C++ sampler (policies/diffusion_sampler.h).

    .venv-export/bin/python policies/export/make_diffusion_reference.py

For each case, the reverse process runs through diffusers' own DDPMScheduler / DDIMScheduler
(pip: diffusers, the library diffusion policies are trained with) on a fixed analytic "model",
starting from rsim's seeded Gaussian noise and with rsim's noise stream substituted for the
scheduler's per-step draws. The result goes to tests/testdata/diffusion/reference.json; the C++
test runs the same cases and must agree to 1e-5.
"""

import json
import math
from pathlib import Path

import numpy as np
import torch
from diffusers import DDIMScheduler, DDPMScheduler
import diffusers.schedulers.scheduling_ddpm as ddpm_module

OUT = Path(__file__).resolve().parents[2] / "tests" / "testdata" / "diffusion" / "reference.json"
MASK = (1 << 64) - 1


class RsimNoise:
    """A port of rsim::policies::GaussianNoise: SplitMix64 bits, Box-Muller pairs, float32."""

    def __init__(self, seed):
        self.state, self.spare = seed & MASK, None

    def uniform(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        z ^= z >> 31
        return ((z >> 11) + 0.5) / 9007199254740992.0

    def fill(self, n):
        out = np.empty(n, np.float32)
        for i in range(n):
            if self.spare is not None:
                out[i], self.spare = self.spare, None
                continue
            radius = math.sqrt(-2.0 * math.log(self.uniform()))
            angle = 2.0 * math.pi * self.uniform()
            self.spare = np.float32(radius * math.sin(angle))
            out[i] = np.float32(radius * math.cos(angle))
        return out


def ddim_chunk(encoder, denoiser, state, image, seed, shape, train_steps=100, inference_steps=10):
    """The chunk rsim's policy call should produce: encode, DDIM (eta 0, leading spacing, the
    squared-cosine schedule, clip 1) from RsimNoise(seed), in the normalised action space."""
    scheduler = DDIMScheduler(num_train_timesteps=train_steps, beta_schedule="squaredcos_cap_v2",
                              clip_sample=True, set_alpha_to_one=True, prediction_type="epsilon",
                              timestep_spacing="leading")
    scheduler.set_timesteps(inference_steps)
    with torch.no_grad():
        cond = encoder(state, image)
        sample = torch.from_numpy(RsimNoise(seed).fill(int(np.prod(shape)))).reshape(1, *shape)
        for t in scheduler.timesteps:
            eps = denoiser(sample, torch.tensor([int(t)]), cond)
            sample = scheduler.step(eps, t, sample).prev_sample
    return sample[0].numpy()


def model(t, x):
    """The analytic stand-in for a denoiser; the C++ test computes the same."""
    i = np.arange(x.size, dtype=np.float64)
    return (0.5 * x.astype(np.float64) + 0.1 * np.cos(0.05 * t + i)).astype(np.float32)


CASES = [
    {"name": "ddpm_cosine_epsilon", "sampler": "ddpm", "train_steps": 100,
     "beta_schedule": "squaredcos_cap_v2", "prediction": "epsilon", "clip_sample": 1.0},
    {"name": "ddim_cosine_epsilon", "sampler": "ddim", "train_steps": 100, "inference_steps": 10,
     "beta_schedule": "squaredcos_cap_v2", "prediction": "epsilon", "clip_sample": 1.0},
    {"name": "ddim_linear_sample_noclip", "sampler": "ddim", "train_steps": 50,
     "inference_steps": 7, "beta_schedule": "linear", "beta_start": 0.0001, "beta_end": 0.02,
     "prediction": "sample", "clip_sample": 0.0, "set_alpha_to_one": 0},
    {"name": "ddpm_scaled_linear_sample", "sampler": "ddpm", "train_steps": 30,
     "beta_schedule": "scaled_linear", "beta_start": 0.00085, "beta_end": 0.012,
     "prediction": "sample", "clip_sample": 1.0},
]


def run(case, n=32):
    common = dict(num_train_timesteps=case["train_steps"], beta_schedule=case["beta_schedule"],
                  beta_start=case.get("beta_start", 0.0001), beta_end=case.get("beta_end", 0.02),
                  clip_sample=case["clip_sample"] > 0,
                  clip_sample_range=case["clip_sample"] or 1.0,
                  prediction_type=case["prediction"])
    step_noise = RsimNoise(8)
    original_randn = ddpm_module.randn_tensor

    def rsim_randn(shape, generator=None, device=None, dtype=None):
        return torch.from_numpy(step_noise.fill(int(np.prod(shape))).reshape(shape))

    if case["sampler"] == "ddpm":
        scheduler = DDPMScheduler(variance_type="fixed_small", **common)
        scheduler.set_timesteps(case["train_steps"])
        ddpm_module.randn_tensor = rsim_randn
    else:
        scheduler = DDIMScheduler(set_alpha_to_one=bool(case.get("set_alpha_to_one", 1)),
                                  timestep_spacing="leading", **common)
        scheduler.set_timesteps(case["inference_steps"])
    # Shaped like an action chunk [batch, horizon, dim]; rsim's sampler sees the flat values.
    sample = torch.from_numpy(RsimNoise(7).fill(n)).reshape(1, n // 2, 2)
    try:
        for t in scheduler.timesteps:
            prediction = torch.from_numpy(model(int(t), sample.numpy().ravel())).reshape(sample.shape)
            sample = scheduler.step(prediction, t, sample).prev_sample
    finally:
        ddpm_module.randn_tensor = original_randn
    metadata = {f"rsim.diffusion.{k}": str(v) for k, v in case.items() if k != "name"}
    return {"name": case["name"], "metadata": metadata, "size": n,
            "timesteps": [int(t) for t in scheduler.timesteps],
            "first_noise_seed7": RsimNoise(7).fill(8).tolist(),
            "result": sample.numpy().ravel().astype(float).tolist()}


def main():
    OUT.parent.mkdir(parents=True, exist_ok=True)
    import diffusers
    cases = [run(c) for c in CASES]
    OUT.write_text(json.dumps({"generator": "policies/export/make_diffusion_reference.py",
                               "diffusers": diffusers.__version__, "torch": torch.__version__,
                               "cases": cases}, indent=1) + "\n")
    print(f"wrote {OUT}: {len(cases)} cases")


if __name__ == "__main__":
    main()
