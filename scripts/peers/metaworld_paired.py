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
    parser.add_argument("--rsim", type=Path, required=True, help="a folder of eval records")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    reference = json.loads(args.metaworld.read_text())
    out = {"metaworld_versions": reference["versions"], "tasks": {}}
    for record in sorted(args.rsim.glob("metaworld_*.json")):
        rsim = json.loads(record.read_text())
        task = record.stem[len("metaworld_"):]
        theirs = reference["tasks"][task]["per_episode"]
        ours = {e["seed"]: bool(e["success"]) for e in rsim["episodes"]}
        pairs = [(seed, ours[seed], theirs[seed - 1000]) for seed in sorted(ours)]
        b = sum(1 for _, o, t in pairs if o and not t)
        c = sum(1 for _, o, t in pairs if t and not o)
        out["tasks"][task] = {
            "episodes": len(pairs),
            "rsim_successes": sum(o for _, o, _ in pairs),
            "metaworld_successes": sum(t for _, _, t in pairs),
            "discordant": {"rsim_only": b, "metaworld_only": c},
            "mcnemar_exact_p": mcnemar_exact(b, c),
            "rsim_record": str(record),
        }
        print(f"{task}: rsim {out['tasks'][task]['rsim_successes']}/{len(pairs)}, Meta-World "
              f"{out['tasks'][task]['metaworld_successes']}/{len(pairs)}, discordant {b}+{c}, "
              f"McNemar p = {mcnemar_exact(b, c):.3g}")
    args.out.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
