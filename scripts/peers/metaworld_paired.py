"""The live paired comparison for the Meta-World suites: per task and seed, Meta-World's own
scripted policy on Meta-World (make_metaworld_ledger.py's --success file) against rsim's expert on
rsim (the suite's recorded result); the discordant pairs and McNemar's exact p
(paired_comparison.mcnemar_exact).

    python3 scripts/peers/metaworld_paired.py \
        --metaworld results/parity/2026-12-24_metaworld_policies_on_metaworld.json \
        --rsim rskills/scripted-sawyer-metaworld/eval --out results/parity/METAWORLD_PAIRED.json

Standard library only.
"""

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from paired_comparison import mcnemar_exact  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--metaworld", type=Path, required=True)
    parser.add_argument("--rsim", type=Path, required=True,
                        help="a folder of per-task eval records (metaworld_<task>.json), or one "
                             "result.json (e.g. of metaworld_mt10)")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    reference = json.loads(args.metaworld.read_text())
    records = ([args.rsim] if args.rsim.is_file() else
               [r for r in sorted(args.rsim.glob("metaworld_*.json")) if r.stem != "metaworld_mt10"])
    ours: dict[str, dict[int, bool]] = {}
    source: dict[str, str] = {}
    for record in records:
        for e in json.loads(record.read_text())["episodes"]:
            task = e["task"].removesuffix("_metaworld")
            ours.setdefault(task, {})[e["seed"]] = bool(e["success"])
            source[task] = str(record)
    out = {"metaworld_versions": reference["versions"], "tasks": {}}
    for task in sorted(ours):
        theirs = reference["tasks"][task]["per_episode"]
        pairs = [(seed, ours[task][seed], theirs[seed - 1000]) for seed in sorted(ours[task])]
        b = sum(1 for _, o, t in pairs if o and not t)
        c = sum(1 for _, o, t in pairs if t and not o)
        out["tasks"][task] = {
            "episodes": len(pairs),
            "rsim_successes": sum(o for _, o, _ in pairs),
            "metaworld_successes": sum(t for _, _, t in pairs),
            "discordant": {"rsim_only": b, "metaworld_only": c},
            "mcnemar_exact_p": mcnemar_exact(b, c),
            "rsim_record": source[task],
        }
        print(f"{task}: rsim {out['tasks'][task]['rsim_successes']}/{len(pairs)}, Meta-World "
              f"{out['tasks'][task]['metaworld_successes']}/{len(pairs)}, discordant {b}+{c}, "
              f"McNemar p = {mcnemar_exact(b, c):.3g}")
    args.out.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
