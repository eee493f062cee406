"""A lerobot Diffusion Policy in rsim's diffusion contract (docs/onnx.md), for import_lerobot.py.

rsim runs a diffusion policy as two models and samples in C++: the observation encoder (here
lerobot's pre-processor, its ResNet with spatial softmax and the state, for one observation) and
the denoiser (lerobot's conditional U-Net), whose metadata carries the noise scheduler, the
unnormalisation (lerobot's post-processor is affine per DoF: action = sample * scale + offset) and
the observation history (n_obs_steps). Everything is checked against lerobot's own modules on the
same inputs, and over an episode against lerobot's select_action with rsim's noise stream (the
initial sample and DDPM's per-step draws) injected into lerobot's sampler.
"""

import pathlib
import subprocess
import warnings

import numpy as np

from make_diffusion_reference import RsimNoise


class Unsupported(Exception):
    """A scheduler setting rsim's sampler does not implement."""


def step_condition(policy, preprocessor, inputs: dict, state_key: str):
    """lerobot's global conditioning of one observation: pre-processor, then the state and every
    camera's image features (DiffusionModel._prepare_global_conditioning with one step)."""
    import torch

    batch = preprocessor(dict(inputs))
    obs = {"observation.state": batch[state_key][:, None]}
    if policy.config.image_features:
        images = torch.stack([batch[k] for k in policy.config.image_features], dim=-4)
        obs["observation.images"] = images[:, None]
    return policy.diffusion._prepare_global_conditioning(obs)


def schedule_metadata(policy) -> dict:
    """The denoiser's rsim.diffusion.* keys from lerobot's diffusers scheduler."""
    from diffusers import DDIMScheduler, DDPMScheduler

    scheduler = policy.diffusion.noise_scheduler
    c = scheduler.config
    if isinstance(scheduler, DDPMScheduler):
        sampler = "ddpm"
        if c.variance_type != "fixed_small":
            raise Unsupported(f"DDPM variance_type {c.variance_type!r}; rsim's is fixed_small")
    elif isinstance(scheduler, DDIMScheduler):
        sampler = "ddim"
        if c.timestep_spacing != "leading" or c.steps_offset != 0:
            raise Unsupported(f"DDIM timestep_spacing {c.timestep_spacing!r}, steps_offset "
                              f"{c.steps_offset}; rsim's are 'leading' and 0")
    else:
        raise Unsupported(f"scheduler {type(scheduler).__name__}")
    if getattr(c, "thresholding", False):
        raise Unsupported("dynamic thresholding")
    return {
        "rsim.diffusion.train_steps": str(c.num_train_timesteps),
        "rsim.diffusion.beta_schedule": c.beta_schedule,
        "rsim.diffusion.beta_start": repr(float(c.beta_start)),
        "rsim.diffusion.beta_end": repr(float(c.beta_end)),
        "rsim.diffusion.prediction": c.prediction_type,
        "rsim.diffusion.sampler": sampler,
        "rsim.diffusion.inference_steps": str(policy.diffusion.num_inference_steps),
        "rsim.diffusion.clip_sample": repr(float(c.clip_sample_range)) if c.clip_sample else "0",
        "rsim.diffusion.set_alpha_to_one": "1" if getattr(c, "set_alpha_to_one", True) else "0",
    }


def unnormalisation(postprocessor, action_dim: int):
    """lerobot's post-processor as scale and offset per DoF, checked to be affine."""
    import torch

    offset = postprocessor(torch.zeros(1, action_dim)).numpy()[0].astype(np.float64)
    scale = postprocessor(torch.ones(1, action_dim)).numpy()[0].astype(np.float64) - offset
    half = postprocessor(torch.full((1, action_dim), -0.5)).numpy()[0]
    if not np.allclose(half, offset - 0.5 * scale, rtol=1e-5, atol=1e-6):
        raise Unsupported("the post-processor is not affine per DoF")
    return scale, offset


def static_center_crops(policy, image_shape):
    """Swaps each image encoder's torchvision CenterCrop for the same crop at fixed offsets: the
    tracer hands CenterCrop the image size as tensors, which it cannot round. The offsets are
    CenterCrop's, round((size - crop) / 2), for images at least as large as the crop (lerobot's
    config requires it)."""
    import torch

    class StaticCenterCrop(torch.nn.Module):
        def __init__(self, crop):
            super().__init__()
            h, w = crop.size if isinstance(crop.size, (tuple, list)) else (crop.size, crop.size)
            self.top = int(round((image_shape[0] - h) / 2.0))
            self.left = int(round((image_shape[1] - w) / 2.0))
            self.h, self.w = h, w

        def forward(self, x):
            return x[..., self.top:self.top + self.h, self.left:self.left + self.w]

    rgb = policy.diffusion.rgb_encoder if policy.config.image_features else []
    for encoder in (rgb if isinstance(rgb, torch.nn.ModuleList) else [rgb]):
        if getattr(encoder, "do_crop", False):
            encoder.center_crop = StaticCenterCrop(encoder.center_crop)


def export(policy, preprocessor, postprocessor, keys: list, example: dict, action_dim: int,
           work: pathlib.Path) -> tuple[pathlib.Path, pathlib.Path]:
    """Writes WORK/encoder.onnx and WORK/denoiser.onnx (opset 17, batch 1, static shapes)."""
    import onnx
    import torch

    if policy.config.image_features:
        first = next(iter(policy.config.image_features.values()))
        static_center_crops(policy, tuple(first.shape[1:]))

    class Encoder(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.policy = policy

        def forward(self, *tensors):
            return step_condition(self.policy, preprocessor, dict(zip(keys, tensors)), keys[0])

    class Denoiser(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.unet = policy.diffusion.unet

        def forward(self, noisy_action, timestep, global_cond):
            return self.unet(noisy_action, timestep, global_cond=global_cond)

    # The tracer warns about Python loops over tensors whose counts the features fix. The
    # wrappers are put in eval mode: the exporter restores a wrapper's own mode afterwards, and a
    # wrapper left training would switch lerobot's modules to training too (random crops).
    warnings.filterwarnings("ignore", category=torch.jit.TracerWarning)
    encoder, denoiser = work / "encoder.onnx", work / "denoiser.onnx"
    torch.onnx.export(Encoder().eval(), tuple(example[k] for k in keys), str(encoder), opset_version=17,
                      input_names=keys, output_names=["global_cond"], dynamo=False)
    cond = step_condition(policy, preprocessor, example, keys[0])
    k = policy.config.n_obs_steps
    noisy = torch.zeros(1, policy.config.horizon, action_dim)
    torch.onnx.export(Denoiser().eval(), (noisy, torch.tensor([1], dtype=torch.long), cond.repeat(1, k)),
                      str(denoiser), opset_version=17,
                      input_names=["noisy_action", "timestep", "global_cond"],
                      output_names=["prediction"], dynamo=False)
    scale, offset = unnormalisation(postprocessor, action_dim)
    metadata = schedule_metadata(policy)
    metadata["rsim.observation_history"] = str(k)
    metadata["rsim.action_scale"] = ",".join(repr(float(v)) for v in scale)
    metadata["rsim.action_offset"] = ",".join(repr(float(v)) for v in offset)
    model = onnx.load(str(denoiser))
    for key, value in metadata.items():
        prop = model.metadata_props.add()
        prop.key, prop.value = key, value
    onnx.save(model, str(denoiser))
    return encoder, denoiser


def relative_error(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / max(float(np.max(np.abs(b))), 1e-12))


def run_model(rsim: str, model: pathlib.Path, feed: dict, output: str, work: pathlib.Path):
    """One call of `model` in `rsim policy run` on the .npy inputs `feed`."""
    args = [rsim, "policy", "run", str(model)]
    for name, value in feed.items():
        file = work / f"{name}.npy"
        np.save(file, value)
        args += ["--input", f"{name}={file}"]
    args += ["--output", f"{output}={work / (output + '.npy')}"]
    subprocess.run(args, check=True, capture_output=True, text=True)
    return np.load(work / f"{output}.npy")


def verify(policy, preprocessor, keys: list, random_inputs, encoder: pathlib.Path,
           denoiser: pathlib.Path, rsim: str, work: pathlib.Path, calls: int = 3) -> dict:
    """Encoder and denoiser against lerobot's modules on the same inputs, in onnxruntime and in
    rsim's executor: the largest relative errors."""
    import onnxruntime
    import torch

    sessions = {m: onnxruntime.InferenceSession(str(m), providers=["CPUExecutionProvider"])
                for m in (encoder, denoiser)}
    worst = {"encoder_onnxruntime": 0.0, "encoder_rsim": 0.0,
             "denoiser_onnxruntime": 0.0, "denoiser_rsim": 0.0}
    g = torch.Generator().manual_seed(5)
    history = policy.config.n_obs_steps
    for call in range(calls):
        inputs = random_inputs(seed=100 + call)
        expected = step_condition(policy, preprocessor, inputs, keys[0]).numpy()
        feed = {name: value.numpy() for name, value in inputs.items()}
        worst["encoder_onnxruntime"] = max(worst["encoder_onnxruntime"], relative_error(
            sessions[encoder].run(["global_cond"], feed)[0], expected))
        worst["encoder_rsim"] = max(worst["encoder_rsim"], relative_error(
            run_model(rsim, encoder, feed, "global_cond", work), expected))
        cond = torch.cat([step_condition(policy, preprocessor, random_inputs(seed=200 + 10 * call + j),
                                         keys[0]) for j in range(history)], dim=1)
        noisy = torch.randn(1, policy.config.horizon, policy.config.action_feature.shape[0],
                            generator=g)
        t = torch.tensor([int(torch.randint(0, policy.diffusion.noise_scheduler.config
                                            .num_train_timesteps, (1,), generator=g))])
        expected = policy.diffusion.unet(noisy, t, global_cond=cond).numpy()
        feed = {"noisy_action": noisy.numpy(), "timestep": t.numpy(), "global_cond": cond.numpy()}
        worst["denoiser_onnxruntime"] = max(worst["denoiser_onnxruntime"], relative_error(
            sessions[denoiser].run(["prediction"], feed)[0], expected))
        worst["denoiser_rsim"] = max(worst["denoiser_rsim"], relative_error(
            run_model(rsim, denoiser, feed, "prediction", work), expected))
    return {"calls": calls, **{f"max_relative_error_{name}": v for name, v in worst.items()}}


def lerobot_episode(policy, preprocessor, postprocessor, batches: list, seed: int = 0):
    """lerobot's select_action over the observations, post-processed, with rsim's noise stream for
    `seed` (rsim replay resets its policy with seed 0): each new chunk's initial sample, then
    DDPM's per-step draws, in the order rsim's sampler takes them."""
    import diffusers.schedulers.scheduling_ddpm as ddpm_module
    import torch

    noise = RsimNoise(seed)
    horizon, dim = policy.config.horizon, policy.config.action_feature.shape[0]
    original = ddpm_module.randn_tensor

    def rsim_randn(shape, generator=None, device=None, dtype=None):
        return torch.from_numpy(noise.fill(int(np.prod(shape))).reshape(shape))

    ddpm_module.randn_tensor = rsim_randn
    try:
        policy.reset()
        actions = []
        for batch in batches:
            x_t = None
            if len(policy._queues["action"]) == 0:  # this step samples a new chunk
                x_t = torch.from_numpy(noise.fill(horizon * dim).reshape(1, horizon, dim))
            actions.append(postprocessor(policy.select_action(preprocessor(batch), noise=x_t))
                           .numpy()[0])
    finally:
        ddpm_module.randn_tensor = original
    return np.stack(actions)
