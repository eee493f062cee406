"""A lerobot checkpoint made by lerobot itself, as `save_pretrained` writes one, for the importer's
tests: lerobot 0.4.4's own ACTPolicy from random initialisation (no hub access here, so no
ImageNet backbone: pretrained_backbone_weights=None), with non-trivial normalisation statistics,
saved with its pre- and post-processor pipelines. Run in .venv-lerobot
(scripts/lerobot/setup_venv.sh):

    .venv-lerobot/bin/python scripts/lerobot/make_checkpoint.py OUT_DIR [--height 96 --width 128]
        [--chunk-size 20] [--n-action-steps 10 | --temporal-ensemble-coeff 0.01] [--state-dim 14]
        [--camera observation.images.top] [--seed 0]
"""

import argparse
import pathlib

import torch
from lerobot.configs.types import FeatureType, NormalizationMode, PolicyFeature
from lerobot.policies.act.configuration_act import ACTConfig
from lerobot.policies.act.modeling_act import ACTPolicy
from lerobot.policies.factory import make_pre_post_processors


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
    args = parser.parse_args()
    cameras = args.camera or ["observation.images.top"]
    action_dim = args.action_dim or args.state_dim

    torch.manual_seed(args.seed)
    inputs = {"observation.state": PolicyFeature(FeatureType.STATE, (args.state_dim,))}
    for key in cameras:
        inputs[key] = PolicyFeature(FeatureType.VISUAL, (3, args.height, args.width))
    config = ACTConfig(
        input_features=inputs,
        output_features={"action": PolicyFeature(FeatureType.ACTION, (action_dim,))},
        chunk_size=args.chunk_size,
        # Temporal ensembling queries every step: lerobot requires n_action_steps == 1 then.
        n_action_steps=1 if args.temporal_ensemble_coeff is not None else args.n_action_steps,
        temporal_ensemble_coeff=args.temporal_ensemble_coeff,
        pretrained_backbone_weights=None,
        # Small transformer: the checkpoints are test data. The backbone stays lerobot's ResNet-18.
        dim_model=64,
        n_heads=4,
        dim_feedforward=128,
        n_encoder_layers=2,
        n_decoder_layers=1,
        latent_dim=16,
        device="cpu",
        normalization_mapping={
            "VISUAL": NormalizationMode.MEAN_STD,
            "STATE": NormalizationMode.MEAN_STD,
            "ACTION": NormalizationMode.MEAN_STD,
        },
    )
    policy = ACTPolicy(config)
    policy.eval()

    # Statistics far from identity, so that an importer that drops or misplaces them fails.
    g = torch.Generator().manual_seed(args.seed + 1)
    stats = {
        "observation.state": {"mean": torch.randn(args.state_dim, generator=g) * 0.5,
                              "std": torch.rand(args.state_dim, generator=g) * 0.8 + 0.2},
        "action": {"mean": torch.randn(action_dim, generator=g) * 0.5,
                   "std": torch.rand(action_dim, generator=g) * 0.8 + 0.2},
    }
    for key in cameras:
        stats[key] = {"mean": (torch.rand(3, 1, 1, generator=g) * 0.4 + 0.3),
                      "std": (torch.rand(3, 1, 1, generator=g) * 0.2 + 0.15)}
    preprocessor, postprocessor = make_pre_post_processors(config, dataset_stats=stats)

    args.out.mkdir(parents=True, exist_ok=True)
    policy.save_pretrained(args.out)
    preprocessor.save_pretrained(args.out)
    postprocessor.save_pretrained(args.out)
    print(f"make_checkpoint: lerobot ACT ({sum(p.numel() for p in policy.parameters()) / 1e6:.1f} M "
          f"parameters, {args.height}x{args.width}, chunk {args.chunk_size}) -> {args.out}")


if __name__ == "__main__":
    main()
