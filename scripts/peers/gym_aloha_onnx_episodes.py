"""An rSkill's ACT export, run closed-loop in gym-aloha itself: the other half of the live paired
comparison of a suite run in rsim (tests it as a drop-in for gym-aloha's own evaluation).

    .venv-peers/bin/python scripts/peers/gym_aloha_onnx_episodes.py \
        --skill rskills/act-aloha-gym --episodes 50 --seed 1000 --out gym_aloha_side.json

The environment is gym-aloha from PyPI as LeRobot's eval makes it (gym_aloha/AlohaTransferCube-v0,
obs_type pixels_agent_pos, 400 steps). gym-aloha's own observation renders the top camera at
640x480 whatever the env's observation size; the model takes the manifest's min_width x
min_height, so each step the top camera is rendered again at that size by the env's dm_control
physics (physics.render, the scene's own 4x MSAA and shadows), as rsim renders it at the model's
size rather than downscaling. The model runs in onnxruntime on the
observation LeRobot builds (the image as float32 [1, 3, H, W] in [0, 1], agent_pos as float32
[1, 14]), every step, and its chunks are blended as rsim blends them (ACT's temporal ensemble:
weights exp(-k i) over every stored chunk's prediction for the step, oldest first, k from the
manifest's policy_extras.temporal_ensemble_coeff). Episode i runs on seed `--seed` + i, as rsim's
suites do. Success is gym-aloha's: the reward reached 4 at some step (gym-aloha ends the episode
there). Writes one JSON file, again after every episode: the versions, the settings, and per seed
the success, the maximal reward and the box's initial pose.
"""

import argparse
import json
import math
import os
import time
from importlib import metadata
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym  # noqa: E402
import gym_aloha  # noqa: E402,F401  (registers the environments)
import numpy as np  # noqa: E402
import onnxruntime as ort  # noqa: E402
import yaml  # noqa: E402


def read_manifest(skill: Path):
    manifest = yaml.safe_load((skill / "rskill.yaml").read_text())
    weights = manifest["weights_uri"]
    if not weights.startswith("local://"):
        raise SystemExit(f"{skill}/rskill.yaml: weights_uri {weights} is not a local:// model")
    camera = next(s for s in manifest["sensors_required"] if s["modality"] == "rgb")
    return {"model": skill / weights[len("local://"):],
            "width": int(camera["min_width"]), "height": int(camera["min_height"]),
            "image_key": camera["vla_feature_key"],
            "chunk": int(manifest["chunk_size"]),
            "coefficient": float(manifest["policy_extras"]["temporal_ensemble_coeff"])}


class TemporalEnsemble:
    """Every stored chunk's prediction for the current step, weighted exp(-k i), oldest first."""

    def __init__(self, chunk: int, coefficient: float):
        self.chunk, self.coefficient, self.history = chunk, coefficient, []

    def __call__(self, step: int, chunk: np.ndarray) -> np.ndarray:
        self.history.append((step, chunk))
        self.history = self.history[-self.chunk:]
        total, weight_sum, i = np.zeros(chunk.shape[1], dtype=np.float64), 0.0, 0
        for start, values in self.history:
            row = step - start
            if 0 <= row < len(values):
                w = math.exp(-self.coefficient * i)
                i += 1
                total += w * values[row].astype(np.float64)
                weight_sum += w
        return (total / weight_sum).astype(np.float32)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skill", type=Path, required=True)
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--seed", type=int, default=1000)
    parser.add_argument("--steps", type=int, default=400)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()

    skill = read_manifest(args.skill)
    options = ort.SessionOptions()
    options.intra_op_num_threads = 1
    session = ort.InferenceSession(str(skill["model"]), options, providers=["CPUExecutionProvider"])
    env = gym.make("gym_aloha/AlohaTransferCube-v0", obs_type="pixels_agent_pos",
                   max_episode_steps=args.steps)
    versions = {name: metadata.version(name) for name in
                ("gym-aloha", "dm-control", "mujoco", "gymnasium", "numpy", "onnxruntime")}
    episodes = []

    def write():  # after every episode, so a long run stopped early keeps what it finished
        args.out.write_text(json.dumps({
            "written_by": "scripts/peers/gym_aloha_onnx_episodes.py",
            "versions": versions, "mujoco_gl": os.environ["MUJOCO_GL"], "skill": str(args.skill),
            "camera": {"name": "top", "width": skill["width"], "height": skill["height"]},
            "steps_per_episode": args.steps, "episodes": episodes}, indent=1) + "\n")

    for episode in range(args.episodes):
        seed = args.seed + episode
        start = time.perf_counter()
        observation, _ = env.reset(seed=seed)
        physics = env.unwrapped._env.physics
        box = physics.data.qpos[16:23].tolist()
        ensemble = TemporalEnsemble(skill["chunk"], skill["coefficient"])
        max_reward = 0.0
        for step in range(args.steps):
            image = physics.render(height=skill["height"], width=skill["width"], camera_id="top")
            feeds = {skill["image_key"]: np.ascontiguousarray(
                         image.transpose(2, 0, 1)[None].astype(np.float32) / 255.0),
                     "observation.state": observation["agent_pos"][None].astype(np.float32)}
            chunk = session.run(["action"], feeds)[0][0]
            observation, reward, terminated, truncated, _ = env.step(ensemble(step, chunk))
            max_reward = max(max_reward, float(reward))
            if terminated or truncated:
                break
        episodes.append({"seed": seed, "success": max_reward >= 4, "max_reward": max_reward,
                         "initial_box_qpos": box, "seconds": time.perf_counter() - start})
        write()
        print(f"seed {seed}: {'success' if max_reward >= 4 else 'failure'} "
              f"(max reward {max_reward:g})", flush=True)
    env.close()


if __name__ == "__main__":
    main()
