"""Trains rsim's ACT-style policy (act_model.py) on demonstrations from `rsim collect`.

    python policies/export/train_act.py --data data/aloha_transfer_cube_128x96 \
        --out policies/export/runs/act_aloha_plan --steps 4000

(the shipped rskills/act-aloha: the defaults below, 4,000 steps, 20 minutes on two CPU cores)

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

CONFIG_KEYS = ("data", "chunk", "batch", "lr", "steps", "seed", "dim", "camera", "weight_decay",
               "keypoints", "aux_steps", "aux_weight", "early_steps", "early_fraction",
               "keypoint_lr_scale")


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
    (padded with the last one past the episode's end), a mask of the real ones, and the episode's
    actions at `aux_steps` (the auxiliary head's target). A fraction `early_fraction` of the
    steps is drawn from the first `early_steps` of the episode, where the state says nothing yet
    about where the cube is."""

    def __init__(self, states, actions, images, chunk, rng, aux_steps=(), early_steps=0,
                 early_fraction=0.0):
        self.states, self.actions, self.images, self.chunk, self.rng = (
            states, actions, images, chunk, rng)
        self.lengths = np.array([len(s) for s in states])
        self.aux = np.stack([a[[min(t, len(a) - 1) for t in aux_steps]].reshape(-1)
                             for a in actions]) if aux_steps else None
        self.early_steps, self.early_fraction = early_steps, early_fraction

    def sample(self, size):
        episodes = self.rng.integers(0, len(self.states), size)
        spans = self.lengths[episodes].copy()
        if self.early_steps:
            early = self.rng.random(size) < self.early_fraction
            spans[early] = np.minimum(spans[early], self.early_steps)
        steps = (self.rng.random(size) * spans).astype(np.int64)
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
        aux = torch.from_numpy(self.aux[episodes]) if self.aux is not None else None
        return (torch.from_numpy(state), image_t, torch.from_numpy(target),
                torch.from_numpy(mask), aux)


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
    parser.add_argument("--keypoints", type=int, default=16,
                        help="spatial-softmax keypoint tokens from the stride-4 features (0: none)")
    parser.add_argument("--aux-steps", default="90,120",
                        help="episode steps whose actions the keypoint-only auxiliary head "
                             "predicts (comma-separated; empty: no auxiliary loss)")
    parser.add_argument("--aux-weight", type=float, default=1.0)
    parser.add_argument("--keypoint-lr-scale", type=float, default=10.0)
    parser.add_argument("--early-steps", type=int, default=120)
    parser.add_argument("--early-fraction", type=float, default=0.5,
                        help="share of samples drawn from the first --early-steps steps")
    parser.add_argument("--steps", type=int, default=6000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--log-every", type=int, default=50)
    parser.add_argument("--checkpoint-every", type=int, default=250)
    parser.add_argument("--stop-after", type=int, default=0,
                        help="stop (with a checkpoint) after this many steps in this invocation")
    args = parser.parse_args()
    args.aux_steps = [int(t) for t in args.aux_steps.split(",") if t.strip()]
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
    model = ActPolicy(n_dof, image_hw, args.chunk, dim=args.dim, keypoints=args.keypoints,
                      aux_outputs=len(args.aux_steps) * n_dof)
    # A floor on the deviation keeps near-constant joints (a gripper that never moves) finite.
    # Image statistics from every 10th frame are plenty for three channel means.
    frames = np.concatenate([i[::10] for i in images]).reshape(-1, 3) / 255.0
    model.set_stats(all_states.mean(0), np.maximum(all_states.std(0), 1e-2),
                    all_actions.mean(0), np.maximum(all_actions.std(0), 1e-2),
                    frames.mean(0), np.maximum(frames.std(0), 1e-2))
    # The keypoint heat maps and the auxiliary head learn at --keypoint-lr-scale times the rate
    # (few weights, and at the base rate the maps were still flat when the policy had learned to
    # do without them).
    keypoint_params = [p for part in (model.keypoints, model.aux) if part is not None
                       for p in part.parameters()]
    keypoint_ids = {id(p) for p in keypoint_params}
    groups = [{"params": [p for p in model.parameters() if id(p) not in keypoint_ids],
               "lr_scale": 1.0}]
    if keypoint_params:
        groups.append({"params": keypoint_params, "lr_scale": args.keypoint_lr_scale,
                       "weight_decay": 0.0})
    optimizer = torch.optim.AdamW(groups, lr=args.lr, weight_decay=args.weight_decay)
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

    batches = Batches(states, actions, images, args.chunk, rng, args.aux_steps,
                      args.early_steps, args.early_fraction)
    model.train()
    started, first_step, loss_sum, loss_count, aux_sum = time.time(), step, 0.0, 0, 0.0
    with open(out / "log.jsonl", "a") as log:
        while step < args.steps:
            for group in optimizer.param_groups:
                group["lr"] = learning_rate(step, args.steps, args.lr) * group["lr_scale"]
            state, image, target, mask, aux = batches.sample(args.batch)
            predicted = model.normalized(state, image)
            target_n = (target - model.action_mean) / model.action_std
            loss = ((predicted - target_n).abs().mean(-1) * mask).sum() / mask.sum()
            if aux is not None:
                aux_n = (aux.reshape(len(aux), -1, n_dof) - model.action_mean) / model.action_std
                aux_loss = (model.auxiliary(image) - aux_n.reshape(len(aux), -1)).abs().mean()
                policy_loss, loss = loss, loss + args.aux_weight * aux_loss
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 10.0)
            optimizer.step()
            step += 1
            reported = policy_loss if aux is not None else loss
            loss_sum, loss_count = loss_sum + reported.item(), loss_count + 1
            aux_sum = aux_sum + (aux_loss.item() if aux is not None else 0.0)
            if step % args.log_every == 0 or step == args.steps:
                rate = (step - first_step) / (time.time() - started)
                line = {"step": step, "l1": loss_sum / loss_count, "aux_l1": aux_sum / loss_count,
                        "lr": optimizer.param_groups[0]["lr"], "steps_per_s": rate}
                log.write(json.dumps(line) + "\n")
                log.flush()
                eta = (args.steps - step) / max(rate, 1e-9)
                print(f"step {step}/{args.steps}  l1 {line['l1']:.4f}  aux {line['aux_l1']:.4f}  "
                      f"{rate:.2f} steps/s  eta {eta / 60:.0f} min", flush=True)
                loss_sum, loss_count, aux_sum = 0.0, 0, 0.0
            if step % args.checkpoint_every == 0 or step == args.steps:
                checkpoint_now()
            if args.stop_after and step - first_step >= args.stop_after:
                checkpoint_now()
                print(f"stopping at step {step} (--stop-after); run again to resume", flush=True)
                return
    print(f"done: {checkpoint_path}", flush=True)


if __name__ == "__main__":
    main()
