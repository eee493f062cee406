"""The live paired comparison of a suite run in rsim with the same skill run in gym-aloha itself
(scripts/peers/gym_aloha_onnx_episodes.py): per seed, both sides' success; the pairs where they
disagree; McNemar's exact test on those discordant pairs (two-sided binomial, p = 0.5); and a
check that both sides started every episode from the same box pose.

    python3 scripts/peers/paired_comparison.py --rsim RUN/result.json --gym gym_aloha_side.json \
        --out results/parity/act_aloha_gym_paired.json

Standard library only, so it runs with the system python3.
"""

import argparse
import json
from math import comb
from pathlib import Path


def mcnemar_exact(b: int, c: int) -> float:
    """Two-sided exact McNemar p: the binomial(b + c, 1/2) tail of min(b, c), doubled, at most 1."""
    n = b + c
    if n == 0:
        return 1.0
    tail = sum(comb(n, k) for k in range(min(b, c) + 1)) / 2 ** n
    return min(1.0, 2 * tail)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rsim", type=Path, required=True, help="rsim eval's result.json")
    parser.add_argument("--gym", type=Path, nargs="+", required=True,
                        help="gym_aloha_onnx_episodes.py's output (several: seed ranges run apart)")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    rsim = json.loads(args.rsim.read_text())
    sides = [json.loads(f.read_text()) for f in args.gym]
    gym = sides[0]
    ours = {e["seed"]: e for e in rsim["episodes"]}
    theirs = {e["seed"]: e for side in sides for e in side["episodes"]}
    seeds = sorted(set(ours) & set(theirs))
    if not seeds:
        raise SystemExit(f"{args.rsim} and {args.gym} share no seed")
    pairs, pose_mismatch = [], []
    for seed in seeds:
        a, b = ours[seed], theirs[seed]
        pairs.append({"seed": seed, "rsim": a["success"], "gym_aloha": b["success"]})
        drawn = a.get("reset_draws", {}).get("object_qpos")
        if drawn != b["initial_box_qpos"]:
            pose_mismatch.append({"seed": seed, "rsim": drawn, "gym_aloha": b["initial_box_qpos"]})
    only_rsim = sum(p["rsim"] and not p["gym_aloha"] for p in pairs)
    only_gym = sum(p["gym_aloha"] and not p["rsim"] for p in pairs)
    report = {
        "written_by": "scripts/peers/paired_comparison.py",
        "rsim_result": str(args.rsim), "gym_aloha_results": [str(f) for f in args.gym],
        "suite": rsim.get("suite"), "skill": rsim.get("skill"),
        "rsim_provenance": {k: rsim["provenance"].get(k) for k in
                            ("git_revision", "mujoco_version", "reference", "gl_renderer")},
        "gym_aloha_versions": gym["versions"],
        "episodes": len(pairs),
        "rsim_successes": sum(p["rsim"] for p in pairs),
        "gym_aloha_successes": sum(p["gym_aloha"] for p in pairs),
        "discordant": {"rsim_only": only_rsim, "gym_aloha_only": only_gym},
        "mcnemar_exact_p": mcnemar_exact(only_rsim, only_gym),
        "same_initial_box_pose": not pose_mismatch, "pose_mismatches": pose_mismatch,
        "pairs": pairs,
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(report, indent=1) + "\n")
    print(f"{len(pairs)} paired episodes: rsim {report['rsim_successes']}, gym-aloha "
          f"{report['gym_aloha_successes']}; discordant {only_rsim} rsim-only, {only_gym} "
          f"gym-aloha-only; McNemar exact p = {report['mcnemar_exact_p']:.3g}; initial box poses "
          f"{'identical' if not pose_mismatch else 'DIFFER on ' + str(len(pose_mismatch))}")


if __name__ == "__main__":
    main()
