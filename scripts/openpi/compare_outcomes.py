"""Pairs two rsim results of one suite episode by episode (task, index) and prints, as Markdown,
how often they agree: successes of each, the discordant pairs, McNemar's exact two-sided p, and
how many episodes are bit-identical (equal trace digests). For the equivalence check of
scripts/openpi/equivalence.sh; runs under any Python 3 (standard library only).

Usage: python3 scripts/openpi/compare_outcomes.py A/result.json B/result.json [--names A B]
"""

import argparse
import json
import math
import sys


def episodes(path):
    with open(path) as f:
        result = json.load(f)
    return result, {(e["task"], e["index"]): e for e in result["episodes"]}


def mcnemar_exact_two_sided(b, c):
    """P(a split at least as uneven as b:c) under Binomial(b + c, 1/2), two-sided."""
    n = b + c
    if n == 0:
        return 1.0
    tail = sum(math.comb(n, k) for k in range(min(b, c) + 1)) / 2.0**n
    return min(1.0, 2.0 * tail)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("--names", nargs=2, default=["A", "B"])
    args = parser.parse_args()
    result_a, a = episodes(args.a)
    result_b, b = episodes(args.b)
    if a.keys() != b.keys():
        sys.exit(f"the two results hold different episodes: {sorted(a.keys() ^ b.keys())[:5]}")
    name_a, name_b = args.names
    only_a = [k for k in a if a[k]["success"] and not b[k]["success"]]
    only_b = [k for k in a if b[k]["success"] and not a[k]["success"]]
    identical = sum(a[k]["digest"] == b[k]["digest"] for k in a)
    outcomes_differ = [k for k in a if a[k]["outcome"] != b[k]["outcome"]]
    print(f"| | {name_a} | {name_b} |")
    print("|---|---|---|")
    print(f"| successes | {sum(e['success'] for e in a.values())}/{len(a)} "
          f"| {sum(e['success'] for e in b.values())}/{len(b)} |")
    print(f"| outcomes | {result_a['summary']['outcomes']} | {result_b['summary']['outcomes']} |")
    print(f"| policy ms per step | {result_a['summary']['step_ms']['policy']:.2f} "
          f"| {result_b['summary']['step_ms']['policy']:.2f} |")
    print()
    print(f"- discordant pairs: {len(only_a)} succeed only under {name_a}, "
          f"{len(only_b)} only under {name_b}")
    print(f"- McNemar exact two-sided p = {mcnemar_exact_two_sided(len(only_a), len(only_b)):.4g}")
    print(f"- bit-identical episodes (equal trace digests): {identical}/{len(a)}")
    if outcomes_differ:
        print(f"- outcomes differ in {len(outcomes_differ)} episodes: "
              + ", ".join(f"{t}#{i} {a[(t, i)]['outcome']} vs {b[(t, i)]['outcome']}"
                          for t, i in outcomes_differ[:5]))


if __name__ == "__main__":
    main()
