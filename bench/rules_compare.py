#!/usr/bin/env python3
"""Compares the evaluator's success rule with the one before it on the same episodes.

usage: bench/rules_compare.py RESULTS.jsonl

The rule before 2026-12-17 looked once, at the end: the box's centre at least 0.10 m
above its height at the reset and both pads on it; and it left episodes that failed
before certification out of the denominator. The rule now (tools/exg/results.hpp)
samples the whole hold: the lowest corner 5 cm above the floor and the pads on the
box through the last second, and counts those failures. Prints both figures and every
seed the two judge differently, with why.
"""
import json
import sys


def main(path):
    lines = [j for j in map(json.loads, open(path)) if "provenance" not in j]
    old_n = old_k = new_n = new_k = 0
    differ = []
    for j in lines:
        cert = j["certification"]
        if cert == "graspable":
            continue
        new_n += 1
        new_k += j["success"]
        if cert == "could_not_tell":  # the old summaries excluded these
            differ.append((j["seed"], "could not tell: left out before, a failure now: " + j["failure_reason"]))
            continue
        old = j["pads_at_end"] and j["centre_lift_m"] >= 0.10
        old_n += 1
        old_k += old
        if old != j["success"]:
            why = j.get("evaluator", "") or "held by the new rule"
            differ.append((j["seed"], f"old {'success' if old else 'failure'} (centre +{j['centre_lift_m']:.3f} m, "
                                      f"pads at the end {j['pads_at_end']}), now {'success' if j['success'] else 'failure'}: {why}"))
    print(f"{path}: {len(lines)} episodes")
    print(f"  rule now:    {new_k}/{new_n} = {100 * new_k / max(1, new_n):.1f}%")
    print(f"  rule before: {old_k}/{old_n} = {100 * old_k / max(1, old_n):.1f}%")
    print(f"  judged differently: {len(differ)}")
    for seed, why in sorted(differ):
        print(f"    seed {seed}: {why}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
