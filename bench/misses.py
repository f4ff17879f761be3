#!/usr/bin/env python3
"""What an exg eval results file's pushes did, for looking into the misses.

usage: bench/misses.py RESULTS.jsonl [--scene models/scene.xml]

Prints, from the evaluator's record of each episode (its true box after each push: an
analysis after the fact, never an input to a decision):
  - after how many of the misses' pushes the box's footprint was within 2 cm of one of
    the bin's inner walls (the walls from the scene file);
  - how the misses left the box after their last push: flat (tilted under 15 degrees),
    tilted, or stood up (over 60 degrees), each at a wall or in the open, with the seeds;
  - the pushes the arm gave up on ("blocked"), what it said, and the median joint error
    its goal_tolerance reports;
  - the seeds where a push was like an earlier one of the same episode (contact within
    2 cm and motion within 3 cm, mpc.hpp's `alike`): the only episodes reposer_mpc's
    skip_unmoved_repeat could change.
"""
import argparse
import collections
import json
import math
import os
import re
import statistics
import xml.etree.ElementTree as ET

NEAR_WALL_M = 0.02


def bin_inside(scene):
    """(x_min, x_max, y_min, y_max) of the bin's inside, from its wall geoms."""
    body = next(b for b in ET.parse(scene).iter("body") if b.get("name") == "bin")
    bx, by, _ = map(float, body.get("pos").split())
    walls = {g.get("name"): g for g in body.iter("geom") if g.get("name", "").startswith("bin_wall_")}

    def inner(name, axis, sign):
        g = walls[name]
        centre = float(g.get("pos").split()[axis])
        half = float(g.get("size").split()[axis])
        return (bx, by)[axis] + centre - sign * half

    return inner("bin_wall_nx", 0, -1), inner("bin_wall_px", 0, 1), inner("bin_wall_ny", 1, -1), inner("bin_wall_py", 1, 1)


def rotate(q, v):
    x, y, z, w = q
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    return [sum(r[i][k] * v[k] for k in range(3)) for i in range(3)]


def wall_gap(pose, size, inside):
    """The least distance from the box's corners to an inner wall (negative: past it)."""
    corners = [rotate(pose[3:], [sx * size[0] / 2, sy * size[1] / 2, sz * size[2] / 2])
               for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    xs = [pose[0] + c[0] for c in corners]
    ys = [pose[1] + c[1] for c in corners]
    x_min, x_max, y_min, y_max = inside
    return min(min(xs) - x_min, x_max - max(xs), min(ys) - y_min, y_max - max(ys))


def tilt_deg(pose):
    """The angle between the box's z axis and the world's, folded to 0-90 degrees."""
    x, y = pose[3], pose[4]
    return math.degrees(math.acos(min(1.0, abs(1 - 2 * (x * x + y * y)))))


def ending(pose, size, inside):
    t = tilt_deg(pose)
    how = "stood up" if t > 60 else "tilted" if t > 15 else "flat"
    return how + (" at a wall" if wall_gap(pose, size, inside) < NEAR_WALL_M else " in the open")


def alike(a, b):
    return math.dist(a["contact"], b["contact"]) < 0.02 and math.dist(a["motion"], b["motion"]) < 0.03


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("--scene", default=os.path.join(here, "..", "models", "scene.xml"))
    args = ap.parse_args()
    inside = bin_inside(args.scene)

    episodes = [j for j in map(json.loads, open(args.results)) if "seed" in j and j.get("certification") != "graspable"]
    misses = [e for e in episodes if not e["success"]]
    print(f"{len(episodes) - len(misses)}/{len(episodes)} grasped, {len(misses)} missed")

    near = after = 0
    for e in misses:
        for m in e["moments"]:
            if m["label"].startswith("push"):
                after += 1
                near += wall_gap(m["box_pose"], e["box_size"], inside) < NEAR_WALL_M
    print(f"misses: the box within {NEAR_WALL_M * 100:.0f} cm of a wall after {near} of their {after} pushes")
    ends = collections.defaultdict(list)
    for e in misses:
        last = [m for m in e["moments"] if m["label"].startswith("push")][-1:]
        ends[ending(last[0]["box_pose"], e["box_size"], inside) if last else "no push"].append(e["seed"])
    print("misses after their last push:")
    for how, seeds in sorted(ends.items(), key=lambda kv: -len(kv[1])):
        print(f"  {len(seeds):4d}  {how}: " + ",".join(str(s) for s in sorted(seeds)))

    def made(e):  # the pushes the arm was sent (not the steps where the reposer found none)
        return [a for a in e["actions"] if "contact" in a and a.get("outcome") != "no_action"]

    pushes = [a for e in episodes for a in made(e)]
    blocked = [a for a in pushes if a.get("outcome") == "blocked"]
    said = collections.Counter(re.sub(r"[\d.]+", "N", a.get("detail", "")) for a in blocked)
    errors = [float(m.group(1)) for a in blocked if (m := re.search(r"is ([\d.]+) rad", a.get("detail", "")))]
    print(f"blocked: {len(blocked)} of {len(pushes)} pushes" +
          (f", joint error median {statistics.median(errors):.2f} rad" if errors else ""))
    for text, n in said.most_common(5):
        print(f"  {n:4d}  {text}")

    repeats = []
    for e in episodes:
        acts = made(e)
        if any(alike(acts[k], acts[j]) for k in range(len(acts)) for j in range(k)):
            repeats.append((e["seed"], e["success"]))
    grasped = sum(s for _, s in repeats)
    print(f"a push like an earlier one of its episode: {len(repeats)} seeds ({grasped} grasped): " +
          ",".join(str(s) for s, _ in sorted(repeats)))


if __name__ == "__main__":
    main()
