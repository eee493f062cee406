"""Writes tests/testdata/gym_aloha/initial_poses.json with gym-aloha's own samplers and NumPy's own
RandomState, for rsim's bit-exact reproduction of them (core/numpy_random.h and the gym-aloha
tasks' resets). Every float is stored as float.hex(), so the test compares bits, not decimals.

For each seed: RandomState(seed).random_sample(4); gym_aloha.utils.sample_box_pose(seed) (the cube's
x, y, z) and sample_insertion_pose(seed) (the peg's, then the socket's). The seeds are lerobot-eval's
1000 + i for 50 episodes, and the edges of NumPy's seed range.

Run with the peers venv (bash scripts/peers/setup_venv.sh):
    .venv-peers/bin/python scripts/peers/make_gym_aloha_fixtures.py
"""

import argparse
import json
import pathlib
from importlib import metadata

import numpy as np
from gym_aloha.utils import sample_box_pose, sample_insertion_pose

SEEDS = [0, 1, 7, *range(1000, 1050), 2**31, 2**32 - 1]


def hexes(values):
    return [float(v).hex() for v in values]


def main():
    parser = argparse.ArgumentParser()
    root = pathlib.Path(__file__).resolve().parents[2]
    parser.add_argument("--out", default=root / "tests/testdata/gym_aloha/initial_poses.json")
    args = parser.parse_args()
    rows = []
    for seed in SEEDS:
        peg, socket = sample_insertion_pose(seed)
        rows.append({
            "seed": seed,
            "random_sample": hexes(np.random.RandomState(seed).random_sample(4)),
            "box_position": hexes(sample_box_pose(seed)[:3]),
            "peg_position": hexes(peg[:3]),
            "socket_position": hexes(socket[:3]),
        })
    fixture = {
        "written_by": "scripts/peers/make_gym_aloha_fixtures.py",
        "numpy": metadata.version("numpy"),
        "gym_aloha": metadata.version("gym-aloha"),
        "seeds": rows,
    }
    path = pathlib.Path(args.out)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(fixture, indent=1) + "\n")
    print(f"wrote {path}: {len(rows)} seeds")


if __name__ == "__main__":
    main()
