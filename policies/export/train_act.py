"""Trains rsim's ACT-style policy (act_model.py) on demonstrations from `rsim collect`.

    python policies/export/train_act.py --data data/aloha_transfer_cube_128x96 \
        --out policies/export/runs/act_aloha --steps 6000

The run folder holds config.json, log.jsonl (one line per logged step) and checkpoint.pt, written
atomically every --checkpoint-every steps; started again with the same --out, training resumes
from the checkpoint (model, optimiser, schedule, random state), so a run can span sessions. The
configuration of a resumed run must equal the checkpoint's, else the script refuses.
"""

import argparse
import hashlib
import json
import math
import os
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from act_model import ActPolicy  # noqa: E402

CONFIG_KEYS = ("data", "chunk", "batch", "lr", "steps", "seed", "dim", "camera", "weight_decay")


def load_dataset(folder: Path, camera: str):
    """Every episode's state, action and camera frames, with the dataset's sha256 digest."""
    meta = json.loads((folder / "dataset.json").read_text())
    digest = hashlib.sha256()
    states, actions, images = [], [], []
    for episode in meta["episodes"]:
        path = folder / episode["file"]
        digest.update(path.read_bytes())
        with h5py.File(path, "r") as f:
            states.append(np.asarray(f["observations/qpos"], dtype=np.float32))
            actions.append(np.asarray(f["action"], dtype=np.float32))
            images.append(np.asarray(f[f"observations/images/{camera}"], dtype=np.uint8))
    if not states:
        raise SystemExit(f"{folder}/dataset.json lists no episodes")
    return meta, digest.hexdigest(), states, actions, images


class Batches:
    """Random (episode, step) samples: the state and frame at the step, the next `chunk` actions
    (padded with the last one past the episode's end) and a mask of the real ones."""

    def __init__(self, states, actions, images, chunk, rng):
        self.states, self.actions, self.images, self.chunk, self.rng = (
            states, actions, images, chunk, rng)
        self.lengths = np.array([len(s) for s in states])

    def sample(self, size):
        episodes = self.rng.integers(0, len(self.states), size)
        steps = (self.rng.random(size) * self.lengths[episodes]).astype(np.int64)
        n_dof = self.actions[0].shape[1]
        state = np.empty((size, n_dof), np.float32)
        image = np.empty((size,) + self.images[0].shape[1:], np.uint8)
        target = np.empty((size, self.chunk, n_dof), np.float32)
        mask = np.zeros((size, self.chunk), np.float32)
        for i, (e, t) in enumerate(zip(episodes, steps)):
            state[i] = self.states[e][t]
            image[i] = self.images[e][t]
            future = self.actions[e][t:t + self.chunk]
            target[i, :len(future)] = future
            target[i, len(future):] = future[-1]
            mask[i, :len(future)] = 1.0
        image_t = torch.from_numpy(image).permute(0, 3, 1, 2).float().div_(255.0)
        return (torch.from_numpy(state), image_t, torch.from_numpy(target),
                torch.from_numpy(mask))


def learning_rate(step, total, peak, warmup=200):
    if step < warmup:
        return peak * (step + 1) / warmup
    progress = (step - warmup) / max(1, total - warmup)
    return peak * (0.05 + 0.95 * 0.5 * (1 + math.cos(math.pi * min(1.0, progress))))


def save_atomically(obj, path: Path):
    tmp = path.with_suffix(path.suffix + ".tmp")
    torch.save(obj, tmp)
    with open(tmp, "rb") as f:
        os.fsync(f.fileno())
    os.replace(tmp, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", required=True, help="dataset folder written by rsim collect")
    parser.add_argument("--out", required=True, help="run folder (resumed if it has a checkpoint)")
    parser.add_argument("--camera", default="top")
    parser.add_argument("--chunk", type=int, default=50)
    parser.add_argument("--batch", type=int, default=32)
    parser.add_argument("--lr", type=float, default=3e-4)
    parser.add_argument("--weight-decay", type=float, default=1e-4)
    parser.add_argument("--dim", type=int, default=128)
    parser.add_argument("--steps", type=int, default=6000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--log-every", type=int, default=50)
    parser.add_argument("--checkpoint-every", type=int, default=250)
    parser.add_argument("--stop-after", type=int, default=0,
                        help="stop (with a checkpoint) after this many steps in this invocation")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    config = {k: getattr(args, k) for k in CONFIG_KEYS}
    config["data"] = str(Path(args.data))
    meta, data_sha256, states, actions, images = load_dataset(Path(args.data), args.camera)
    config["data_sha256"] = data_sha256
    n_dof = actions[0].shape[1]
    image_hw = images[0].shape[1:3]
    all_states, all_actions = np.concatenate(states), np.concatenate(actions)
    model = ActPolicy(n_dof, image_hw, args.chunk, dim=args.dim)
    # A floor on the deviation keeps near-constant joints (a gripper that never moves) finite.
    model.set_stats(all_states.mean(0), np.maximum(all_states.std(0), 1e-2),
                    all_actions.mean(0), np.maximum(all_actions.std(0), 1e-2))
    optimizer = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    rng = np.random.default_rng(args.seed)
    torch.manual_seed(args.seed)
    step = 0

    checkpoint_path = out / "checkpoint.pt"
    if checkpoint_path.exists():
        checkpoint = torch.load(checkpoint_path, weights_only=False)
        if checkpoint["config"] != config:
            differing = sorted(k for k in config if checkpoint["config"].get(k) != config[k])
            raise SystemExit(f"{checkpoint_path}: the run was started with another configuration "
                             f"(differs in {', '.join(differing)}); use another --out")
        model.load_state_dict(checkpoint["model"])
        optimizer.load_state_dict(checkpoint["optimizer"])
        rng.bit_generator.state = checkpoint["numpy_rng"]
        torch.set_rng_state(checkpoint["torch_rng"])
        step = checkpoint["step"]
        print(f"resuming {out} at step {step}/{args.steps}", flush=True)
    else:
        (out / "config.json").write_text(json.dumps(
            {**config, "dataset": {"episodes": len(states), "frames": int(len(all_states)),
                                   "seeds": [e["seed"] for e in meta["episodes"]],
                                   "image_hw": list(image_hw), "n_dof": int(n_dof)},
             "parameters": sum(p.numel() for p in model.parameters())}, indent=2))
        print(f"training {out}: {len(states)} episodes, {len(all_states)} frames, "
              f"{sum(p.numel() for p in model.parameters()) / 1e6:.2f} M parameters", flush=True)

    def checkpoint_now():
        save_atomically({"config": config, "step": step, "model": model.state_dict(),
                         "optimizer": optimizer.state_dict(),
                         "numpy_rng": rng.bit_generator.state,
                         "torch_rng": torch.get_rng_state(),
                         "n_dof": int(n_dof), "image_hw": list(image_hw)}, checkpoint_path)

    batches = Batches(states, actions, images, args.chunk, rng)
    model.train()
    started, first_step, loss_sum, loss_count = time.time(), step, 0.0, 0
    with open(out / "log.jsonl", "a") as log:
        while step < args.steps:
            for group in optimizer.param_groups:
                group["lr"] = learning_rate(step, args.steps, args.lr)
            state, image, target, mask = batches.sample(args.batch)
            predicted = model.normalized(state, image)
            target_n = (target - model.action_mean) / model.action_std
            loss = ((predicted - target_n).abs().mean(-1) * mask).sum() / mask.sum()
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 10.0)
            optimizer.step()
            step += 1
            loss_sum, loss_count = loss_sum + loss.item(), loss_count + 1
            if step % args.log_every == 0 or step == args.steps:
                rate = (step - first_step) / (time.time() - started)
                line = {"step": step, "l1": loss_sum / loss_count,
                        "lr": optimizer.param_groups[0]["lr"], "steps_per_s": rate}
                log.write(json.dumps(line) + "\n")
                log.flush()
                eta = (args.steps - step) / max(rate, 1e-9)
                print(f"step {step}/{args.steps}  l1 {line['l1']:.4f}  {rate:.2f} steps/s  "
                      f"eta {eta / 60:.0f} min", flush=True)
                loss_sum, loss_count = 0.0, 0
            if step % args.checkpoint_every == 0 or step == args.steps:
                checkpoint_now()
            if args.stop_after and step - first_step >= args.stop_after:
                checkpoint_now()
                print(f"stopping at step {step} (--stop-after); run again to resume", flush=True)
                return
    print(f"done: {checkpoint_path}", flush=True)


if __name__ == "__main__":
    main()
