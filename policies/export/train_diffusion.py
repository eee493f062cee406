"""Trains rsim's small Diffusion Policy (diffusion_model.py) on `rsim collect` demonstrations, and
exports it as the encoder + denoiser pair rsim samples in C++.

    python policies/export/train_diffusion.py --data data/pusht_96x96 \
        --out policies/export/runs/diffusion_pusht --steps 20000 --lr 5e-4 --noise-samples 2
    python policies/export/train_diffusion.py --data data/pusht_96x96 \
        --out policies/export/runs/diffusion_pusht_ft --steps 9000 --lr 3e-4 --noise-samples 2 \
        --seed 1 --init-from policies/export/runs/diffusion_pusht/checkpoint.pt [--export DIR]

(the shipped diffusion-pusht: a first stage, then a second one from its EMA weights.)

Training: epsilon prediction under diffusers' DDPMScheduler (squared-cosine, 100 steps), actions
normalised to [-1, 1] by the dataset's min/max, an exponential moving average of the weights
(what is exported). Checkpoints every --checkpoint-every steps and resumes from --out, like
train_act.py. Export writes encoder.onnx and denoiser.onnx with the schedule, the action scale
and offset and the provenance in the denoiser's metadata, provenance.json, and test_io/ (a dataset
frame and the chunk the PyTorch pipeline samples from it, which rsim's test compares with).
"""

import argparse
import copy
import hashlib
import json
import sys
import time
from pathlib import Path

import numpy as np
import torch
from diffusers import DDPMScheduler

sys.path.insert(0, str(Path(__file__).resolve().parent))
from diffusion_model import ConditionalUnet1D, KeypointEncoder, ObservationEncoder  # noqa: E402
from make_diffusion_reference import ddim_chunk  # noqa: E402
from train_act import learning_rate, load_dataset, save_atomically  # noqa: E402

CONFIG_KEYS = ("data", "horizon", "batch", "lr", "steps", "seed", "camera", "train_steps",
               "encoder", "noise_samples", "init_from")
ENCODERS = {"cnn": ObservationEncoder, "keypoints": KeypointEncoder}


class Policy(torch.nn.Module):
    def __init__(self, state_dim, action_dim, image_hw, encoder="keypoints"):
        super().__init__()
        self.encoder = ENCODERS[encoder](state_dim, image_hw)
        self.denoiser = ConditionalUnet1D(action_dim, 128)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--camera", default="image")
    parser.add_argument("--horizon", type=int, default=16)
    parser.add_argument("--batch", type=int, default=64)
    parser.add_argument("--lr", type=float, default=3e-4)
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--train-steps", type=int, default=100, help="diffusion timesteps")
    parser.add_argument("--inference-steps", type=int, default=10, help="DDIM steps at export")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--encoder", choices=sorted(ENCODERS), default="keypoints")
    parser.add_argument("--noise-samples", type=int, default=1,
                        help="noisy copies of each sample's chunk: the encoder runs once for all")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--checkpoint-every", type=int, default=250)
    parser.add_argument("--stop-after", type=int, default=0)
    parser.add_argument("--init-from", help="start from another run's checkpoint.pt (its EMA "
                        "weights; a fresh optimiser and learning-rate schedule)")
    parser.add_argument("--export", help="skill folder: write encoder.onnx + denoiser.onnx there")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    config = {k: getattr(args, k) for k in CONFIG_KEYS}
    meta, data_sha256, states, actions, images = load_dataset(Path(args.data), args.camera)
    config["data_sha256"] = data_sha256
    all_states, all_actions = np.concatenate(states), np.concatenate(actions)
    action_low, action_high = all_actions.min(0), all_actions.max(0)
    state_dim, action_dim = all_states.shape[1], all_actions.shape[1]
    image_hw = images[0].shape[1:3]

    policy = Policy(state_dim, action_dim, image_hw, args.encoder)
    policy.encoder.state_low.copy_(torch.from_numpy(all_states.min(0)))
    policy.encoder.state_high.copy_(torch.from_numpy(np.maximum(all_states.max(0),
                                                                all_states.min(0) + 1e-3)))
    ema = copy.deepcopy(policy).requires_grad_(False)
    optimizer = torch.optim.AdamW(policy.parameters(), lr=args.lr, weight_decay=1e-6)
    scheduler = DDPMScheduler(num_train_timesteps=args.train_steps,
                              beta_schedule="squaredcos_cap_v2", clip_sample=True,
                              prediction_type="epsilon")
    if args.init_from:
        start = torch.load(args.init_from, weights_only=False)
        policy.load_state_dict(start["ema"])  # the smoother weights the first run exported
        ema.load_state_dict(start["ema"])
        config["init_from_sha256"] = hashlib.sha256(Path(args.init_from).read_bytes()).hexdigest()
        config["init_from_step"] = start["step"]
    rng = np.random.default_rng(args.seed)
    torch.manual_seed(args.seed)
    step = 0
    checkpoint_path = out / "checkpoint.pt"
    if checkpoint_path.exists():
        checkpoint = torch.load(checkpoint_path, weights_only=False)
        if checkpoint["config"] != config:
            differing = sorted(k for k in config if checkpoint["config"].get(k) != config[k])
            raise SystemExit(f"{checkpoint_path}: started with another configuration "
                             f"(differs in {', '.join(differing)}); use another --out")
        policy.load_state_dict(checkpoint["model"])
        ema.load_state_dict(checkpoint["ema"])
        optimizer.load_state_dict(checkpoint["optimizer"])
        rng.bit_generator.state = checkpoint["numpy_rng"]
        torch.set_rng_state(checkpoint["torch_rng"])
        step = checkpoint["step"]
        print(f"resuming {out} at step {step}/{args.steps}", flush=True)

    if args.export:
        export(ema, args, config, step, action_low, action_high, checkpoint_path, image_hw,
               (states[0][0], images[0][0]))
        return

    def checkpoint_now():
        save_atomically({"config": config, "step": step, "model": policy.state_dict(),
                         "ema": ema.state_dict(), "optimizer": optimizer.state_dict(),
                         "numpy_rng": rng.bit_generator.state,
                         "torch_rng": torch.get_rng_state()}, checkpoint_path)

    low, span = torch.from_numpy(action_low), torch.from_numpy(np.maximum(action_high - action_low,
                                                                           1e-3))
    lengths = np.array([len(s) for s in states])
    started, first_step, loss_sum, count = time.time(), step, 0.0, 0
    with open(out / "log.jsonl", "a") as log:
        while step < args.steps:
            for group in optimizer.param_groups:
                group["lr"] = learning_rate(step, args.steps, args.lr, warmup=500)
            episodes = rng.integers(0, len(states), args.batch)
            ts = (rng.random(args.batch) * lengths[episodes]).astype(np.int64)
            state = torch.from_numpy(np.stack([states[e][t] for e, t in zip(episodes, ts)]))
            image = torch.from_numpy(np.stack([images[e][t] for e, t in zip(episodes, ts)]))
            image = image.permute(0, 3, 1, 2).float().div_(255.0)
            target = np.empty((args.batch, args.horizon, action_dim), np.float32)
            for i, (e, t) in enumerate(zip(episodes, ts)):
                future = actions[e][t:t + args.horizon]
                target[i, :len(future)] = future
                target[i, len(future):] = future[-1]
            x0 = ((torch.from_numpy(target) - low) / span * 2 - 1).repeat(args.noise_samples, 1, 1)
            noise = torch.randn_like(x0)
            k = torch.from_numpy(rng.integers(0, args.train_steps, len(x0)))
            noisy = scheduler.add_noise(x0, noise, k)
            cond = policy.encoder(state, image).repeat(args.noise_samples, 1)
            predicted = policy.denoiser(noisy, k, cond)
            loss = torch.nn.functional.mse_loss(predicted, noise)
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            optimizer.step()
            with torch.no_grad():
                decay = min(0.999, (1 + step) / (10 + step))
                for e_param, param in zip(ema.parameters(), policy.parameters()):
                    e_param.mul_(decay).add_(param, alpha=1 - decay)
            step += 1
            loss_sum, count = loss_sum + loss.item(), count + 1
            if step % 50 == 0 or step == args.steps:
                rate = (step - first_step) / (time.time() - started)
                log.write(json.dumps({"step": step, "mse": loss_sum / count,
                                      "steps_per_s": rate}) + "\n")
                log.flush()
                print(f"step {step}/{args.steps}  mse {loss_sum / count:.4f}  {rate:.2f} steps/s"
                      f"  eta {(args.steps - step) / max(rate, 1e-9) / 60:.0f} min", flush=True)
                loss_sum, count = 0.0, 0
            if step % args.checkpoint_every == 0 or step == args.steps:
                checkpoint_now()
            if args.stop_after and step - first_step >= args.stop_after:
                checkpoint_now()
                print(f"stopping at step {step} (--stop-after); run again to resume", flush=True)
                return
    print(f"done: {checkpoint_path}", flush=True)


def export(ema, args, config, step, action_low, action_high, checkpoint_path, image_hw, sample):
    """Writes the two ONNX files, provenance.json and test_io/: the first frame of the dataset
    and the chunk the Python pipeline samples from it for episode seed 1000 (the C++ test)."""
    import onnx
    folder = Path(args.export)
    folder.mkdir(parents=True, exist_ok=True)
    ema.eval()
    state = torch.zeros(1, ema.encoder.state_low.numel())
    image = torch.rand(1, 3, *image_hw)
    image_key = f"observation.{args.camera}" if args.camera == "image" else \
        f"observation.images.{args.camera}"
    torch.onnx.export(ema.encoder, (state, image), str(folder / "encoder.onnx"), dynamo=False,
                      opset_version=17, input_names=["observation.state", image_key],
                      output_names=["global_cond"],
                      dynamic_axes={"observation.state": {0: "batch"}, image_key: {0: "batch"},
                                    "global_cond": {0: "batch"}})
    action_dim = len(action_low)
    noisy = torch.zeros(1, args.horizon, action_dim)
    denoiser_path = folder / "denoiser.onnx"
    torch.onnx.export(ema.denoiser, (noisy, torch.tensor([5]), torch.zeros(1, 128)),
                      str(denoiser_path), dynamo=False, opset_version=17,
                      input_names=["noisy_action", "timestep", "global_cond"],
                      output_names=["prediction"],
                      dynamic_axes={"noisy_action": {0: "batch"}, "timestep": {0: "batch"},
                                    "global_cond": {0: "batch"}, "prediction": {0: "batch"}})
    scale = (np.maximum(action_high - action_low, 1e-3)) / 2
    offset = action_low + scale
    provenance = {"policy": "diffusion", "checkpoint_step": step,
                  "checkpoint_sha256": hashlib.sha256(checkpoint_path.read_bytes()).hexdigest(),
                  "training_config": config, "dataset_sha256": config["data_sha256"],
                  "torch": torch.__version__}
    proto = onnx.load(str(denoiser_path))
    dims = proto.graph.output[0].type.tensor_type.shape.dim
    dims[1].Clear()
    dims[1].dim_value = args.horizon
    dims[2].Clear()
    dims[2].dim_value = action_dim
    metadata = {"rsim.diffusion.train_steps": str(args.train_steps),
                "rsim.diffusion.beta_schedule": "squaredcos_cap_v2",
                "rsim.diffusion.prediction": "epsilon", "rsim.diffusion.sampler": "ddim",
                "rsim.diffusion.inference_steps": str(args.inference_steps),
                "rsim.diffusion.clip_sample": "1.0", "rsim.diffusion.set_alpha_to_one": "1",
                "rsim.action_scale": ",".join(f"{v:.6g}" for v in scale),
                "rsim.action_offset": ",".join(f"{v:.6g}" for v in offset),
                "rsim.provenance": json.dumps(provenance, sort_keys=True)}
    for key, value in metadata.items():
        entry = proto.metadata_props.add()
        entry.key, entry.value = key, value
    onnx.checker.check_model(proto)
    onnx.save(proto, str(denoiser_path))
    for name in ("encoder.onnx", "denoiser.onnx"):
        provenance[f"{name}_sha256"] = hashlib.sha256((folder / name).read_bytes()).hexdigest()
    (folder / "provenance.json").write_text(json.dumps(provenance, indent=2) + "\n")

    test_io = folder / "test_io"
    test_io.mkdir(exist_ok=True)
    state_np, image_np = sample
    state = torch.from_numpy(state_np).unsqueeze(0)
    image = torch.from_numpy(image_np).permute(2, 0, 1).unsqueeze(0).float() / 255.0
    chunk = ddim_chunk(ema.encoder, ema.denoiser, state, image, 1000, (args.horizon, action_dim),
                       args.train_steps, args.inference_steps)
    np.save(test_io / "observation.state.npy", state.numpy())
    np.save(test_io / f"{image_key}.npy", image_np)
    np.save(test_io / "action_seed1000.npy", (chunk * scale + offset).astype(np.float32))
    print(f"exported step {step} to {folder}")


if __name__ == "__main__":
    main()
