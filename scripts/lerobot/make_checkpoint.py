"""A lerobot checkpoint made by lerobot itself, as `save_pretrained` writes one, for the importer's
tests: lerobot 0.4.4's own ACTPolicy or DiffusionPolicy from random initialisation (no hub access
here, so no ImageNet backbone: pretrained_backbone_weights=None), with non-trivial normalisation
statistics, saved with its pre- and post-processor pipelines. Run in .venv-lerobot
(scripts/lerobot/setup_venv.sh):

    .venv-lerobot/bin/python scripts/lerobot/make_checkpoint.py OUT_DIR [--height 96 --width 128]
        [--chunk-size 20] [--n-action-steps 10 | --temporal-ensemble-coeff 0.01] [--state-dim 14]
        [--camera observation.images.top] [--seed 0] [--full-size]
    .venv-lerobot/bin/python scripts/lerobot/make_checkpoint.py OUT_DIR --type diffusion
        [--scheduler DDPM|DDIM] [--train-steps 100] [--inference-steps N] [--n-obs-steps 2]
        [--chunk-size 16 (the horizon)] [--n-action-steps 8] ...
"""

import argparse
import pathlib

import torch
from lerobot.configs.types import FeatureType, NormalizationMode, PolicyFeature
from lerobot.policies.act.configuration_act import ACTConfig
from lerobot.policies.act.modeling_act import ACTPolicy
from lerobot.policies.diffusion.configuration_diffusion import DiffusionConfig
from lerobot.policies.diffusion.modeling_diffusion import DiffusionPolicy
from lerobot.policies.factory import make_pre_post_processors


def vector_stats(n: int, g: torch.Generator) -> dict:
    """Mean and std (ACT's MEAN_STD) and min and max (Diffusion's MIN_MAX), far from identity."""
    mean = torch.randn(n, generator=g) * 0.5
    half_range = torch.rand(n, generator=g) * 0.8 + 0.4
    return {"mean": mean, "std": torch.rand(n, generator=g) * 0.8 + 0.2,
            "min": mean - half_range, "max": mean + half_range}


def write_legacy_buffers(out: pathlib.Path, config, stats: dict) -> None:
    """Adds the statistics to OUT/model.safetensors as lerobot's Normalize / Unnormalize modules
    stored them before 0.4 (normalize_inputs.buffer_<key with _>.<stat>, normalize_targets and
    unnormalize_outputs for the action), only the statistics of each feature's mode."""
    from safetensors.torch import load_file, save_file

    weights = load_file(str(out / "model.safetensors"))
    kinds = {key: f.type.name for key, f in {**config.input_features,
                                              **config.output_features}.items()}
    for key, values in stats.items():
        mode = config.normalization_mapping[kinds[key]]
        names = ("mean", "std") if mode == NormalizationMode.MEAN_STD else ("min", "max")
        buffer = "buffer_" + key.replace(".", "_")
        modules = (["normalize_targets", "unnormalize_outputs"] if key == "action"
                   else ["normalize_inputs"])
        for module in modules:
            for name in names:
                weights[f"{module}.{buffer}.{name}"] = values[name].clone().contiguous()
    save_file(weights, str(out / "model.safetensors"))


def act_config(args, inputs: dict, action_dim: int) -> ACTConfig:
    # A small transformer for the importer's tests (the backbone stays lerobot's ResNet-18), or
    # lerobot's own default sizes (51.6 M parameters) for the executor's benchmark models.
    transformer = {} if args.full_size else {
        "dim_model": 64, "n_heads": 4, "dim_feedforward": 128, "n_encoder_layers": 2,
        "n_decoder_layers": 1, "latent_dim": 16}
    return ACTConfig(
        input_features=inputs,
        output_features={"action": PolicyFeature(FeatureType.ACTION, (action_dim,))},
        chunk_size=args.chunk_size,
        # Temporal ensembling queries every step: lerobot requires n_action_steps == 1 then.
        n_action_steps=1 if args.temporal_ensemble_coeff is not None else args.n_action_steps,
        temporal_ensemble_coeff=args.temporal_ensemble_coeff,
        pretrained_backbone_weights=None,
        **transformer,
        device="cpu",
        normalization_mapping={
            "VISUAL": NormalizationMode.MEAN_STD,
            "STATE": NormalizationMode.MEAN_STD,
            "ACTION": NormalizationMode.MEAN_STD,
        },
    )


def diffusion_config(args, inputs: dict, action_dim: int) -> DiffusionConfig:
    # lerobot's defaults but a small U-Net (the checkpoints are test data), the backbone its
    # ResNet-18 with group norm, a centre crop at inference; normalisation as lerobot's default
    # (images MEAN_STD, state and action MIN_MAX).
    return DiffusionConfig(
        input_features=inputs,
        output_features={"action": PolicyFeature(FeatureType.ACTION, (action_dim,))},
        n_obs_steps=args.n_obs_steps,
        horizon=args.chunk_size,
        n_action_steps=args.n_action_steps,
        crop_shape=(args.height - 12, args.width - 16),
        pretrained_backbone_weights=None,
        down_dims=tuple(int(d) for d in args.down_dims.split(",")),
        diffusion_step_embed_dim=32,
        spatial_softmax_num_keypoints=16,
        noise_scheduler_type=args.scheduler,
        num_train_timesteps=args.train_steps,
        num_inference_steps=args.inference_steps,
        device="cpu",
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", type=pathlib.Path)
    parser.add_argument("--height", type=int, default=96)
    parser.add_argument("--width", type=int, default=128)
    parser.add_argument("--chunk-size", type=int, default=20)
    parser.add_argument("--n-action-steps", type=int, default=10)
    parser.add_argument("--temporal-ensemble-coeff", type=float, default=None)
    parser.add_argument("--state-dim", type=int, default=14)
    parser.add_argument("--action-dim", type=int, default=None, help="default: --state-dim")
    parser.add_argument("--camera", action="append", default=None,
                        help="image feature key (repeatable; default observation.images.top)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--full-size", action="store_true",
                        help="act: lerobot's default transformer sizes, not the small test one")
    parser.add_argument("--type", choices=("act", "diffusion"), default="act")
    parser.add_argument("--scheduler", choices=("DDPM", "DDIM"), default="DDPM",
                        help="diffusion: the noise scheduler")
    parser.add_argument("--train-steps", type=int, default=100, help="diffusion: T")
    parser.add_argument("--inference-steps", type=int, default=None,
                        help="diffusion: reverse steps (default: T)")
    parser.add_argument("--n-obs-steps", type=int, default=2, help="diffusion: observation history")
    parser.add_argument("--down-dims", default="32,64", help="diffusion: the U-Net's channels")
    parser.add_argument("--legacy", action="store_true",
                        help="write the layout of lerobot before 0.4: the statistics as "
                             "normalisation buffers inside model.safetensors, no processor files")
    args = parser.parse_args()
    cameras = args.camera or ["observation.images.top"]
    action_dim = args.action_dim or args.state_dim

    torch.manual_seed(args.seed)
    inputs = {"observation.state": PolicyFeature(FeatureType.STATE, (args.state_dim,))}
    for key in cameras:
        inputs[key] = PolicyFeature(FeatureType.VISUAL, (3, args.height, args.width))
    if args.type == "act":
        config = act_config(args, inputs, action_dim)
        policy = ACTPolicy(config)
    else:
        config = diffusion_config(args, inputs, action_dim)
        policy = DiffusionPolicy(config)
    policy.eval()

    # Statistics far from identity, so that an importer that drops or misplaces them fails.
    g = torch.Generator().manual_seed(args.seed + 1)
    stats = {"observation.state": vector_stats(args.state_dim, g),
             "action": vector_stats(action_dim, g)}
    for key in cameras:
        stats[key] = {"mean": (torch.rand(3, 1, 1, generator=g) * 0.4 + 0.3),
                      "std": (torch.rand(3, 1, 1, generator=g) * 0.2 + 0.15)}
    preprocessor, postprocessor = make_pre_post_processors(config, dataset_stats=stats)

    args.out.mkdir(parents=True, exist_ok=True)
    policy.save_pretrained(args.out)
    if args.legacy:
        write_legacy_buffers(args.out, config, stats)
    else:
        preprocessor.save_pretrained(args.out)
        postprocessor.save_pretrained(args.out)
    print(f"make_checkpoint: lerobot {args.type} ({sum(p.numel() for p in policy.parameters()) / 1e6:.1f}"
          f" M parameters, {args.height}x{args.width}, chunk {args.chunk_size}) -> {args.out}")


if __name__ == "__main__":
    main()
