#!/usr/bin/env python3
"""Compares two exg eval results files seed by seed (the same seeds, two systems).

usage: bench/paired_compare.py BASELINE.jsonl CHANGED.jsonl

Only seeds in both files count. Prints each file's success, the seeds each one alone
grasped (with McNemar's exact two-sided p for the difference), success by the box's
longer footprint edge, the pushes each lost to "blocked", and the median and 90th
percentile decision time. Decisions are bounded by counts, so the seeds compare
whatever the load was; the times do not: compare them only from runs made side by side.
"""
import json
import math
import sys


def load(path):
    out = {}
    for line in open(path):
        j = json.loads(line)
        if "provenance" in j or j.get("certification") == "graspable":
            continue
        out[j["seed"]] = j
    return out


def mcnemar_p(b, c):
    """Exact two-sided binomial test of b against c discordant pairs."""
    n = b + c
    if n == 0:
        return 1.0
    tail = sum(math.comb(n, i) for i in range(0, min(b, c) + 1)) / 2**n
    return min(1.0, 2 * tail)


def quantile(xs, q):
    if not xs:
        return float("nan")
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(math.ceil(q * (len(xs) - 1))))]


def describe(name, runs):
    k = sum(j["success"] for j in runs)
    steps = [a for j in runs for a in j.get("actions", [])]
    blocked = sum(a["outcome"] == "blocked" for a in steps)
    times = [a["decision_s"] for a in steps if "decision_s" in a]
    print(f"{name}: {k}/{len(runs)} = {100 * k / len(runs):.1f}%, {blocked} of {len(steps)} pushes blocked, "
          f"decision median {quantile(times, 0.5):.2f} s, p90 {quantile(times, 0.9):.2f} s")


def main(base_path, changed_path):
    base, changed = load(base_path), load(changed_path)
    seeds = sorted(set(base) & set(changed))
    if not seeds:
        sys.exit("no seed is in both files")
    print(f"{len(seeds)} seeds in both files")
    describe("baseline", [base[s] for s in seeds])
    describe("changed ", [changed[s] for s in seeds])
    gained = [s for s in seeds if changed[s]["success"] and not base[s]["success"]]
    lost = [s for s in seeds if base[s]["success"] and not changed[s]["success"]]
    print(f"gained {len(gained)}: {gained}")
    print(f"lost {len(lost)}: {lost}")
    print(f"McNemar exact p = {mcnemar_p(len(gained), len(lost)):.3f}")
    print("success by the box's longer footprint edge (baseline, changed):")
    for lo in (0.10, 0.15, 0.20, 0.25):
        hi = lo + 0.05
        here = [s for s in seeds if lo <= max(changed[s]["box_size"][:2]) < hi]
        if here:
            b = sum(base[s]["success"] for s in here)
            c = sum(changed[s]["success"] for s in here)
            print(f"  [{lo:.2f}, {hi:.2f})  {b}/{len(here)}  {c}/{len(here)}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
