#!/usr/bin/env python3
"""Writes a set of benchmark-like scenes from seeds (issue 19 item 7): scenes the guidance was
never tuned on, to check results beyond the six benchmark cases.

Usage: scripts/gen_scenes.py OUT_DIR [--count N] [--seed S] [--kind KIND] [--trees N]

For scene i (seed S + i) the kind is i mod 5:
  0 bench   a benchmark case (2-6) turned by a random heading and moved by a random offset
  1 boxes   3-6 random boxes (20-70 ft) near the line
  2 trees   6-12 trees (22-50 ft) scattered along the line
  3 wall    a 66 ft wall across the line with an opening (40-60 ft) off the line
  4 mesh    the gable house mesh (scenes/meshes/gable_house.obj) on the line, random size/yaw
--kind KIND makes every scene of that kind. --trees N (kind trees) places exactly N trees over
a wider band (c within +-(50 + 2.5 N) ft): `--kind trees --trees 40 --count 1` is the
40-obstacle forest of `ofnsim baseline`'s speed target (issue 19 item 9).
Every scene is a 330 ft course at 33 ft (the benchmark's start/goal, turned and moved with the
scene) with the benchmark's 25 ft x 19.8 ft clearance box. Beside each SCENE.yaml the script
writes run_SCENE.yaml, bench.yaml's settings over that scene (`extends:` the repository's
scenes/benchmark/bench.yaml). OUT_DIR must be new or empty: nothing is overwritten.
The same seed gives the same files (Python's random.Random, no clock).
"""
import argparse
import math
import os
import random
import sys

FT = 0.3048
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The benchmark cases 2-6 in the course frame (s along the line from the start, c to the left),
# feet: (shape, dict) as in scenes/benchmark/caseN.yaml.
BENCH = {
    2: [("cylinder", dict(s=165, c=0, radius=1.5, height=66))],
    3: [("wall", dict(s=165, c0=-100, c1=100, height=66, thickness=3))],
    4: [("box", dict(s=120, c=0, lx=66, ly=66, lz=66))],
    5: [("wall", dict(s=110, c0=-60, c1=100, height=66, thickness=3)),
        ("wall", dict(s=220, c0=-100, c1=60, height=66, thickness=3))],
    6: [("box", dict(s=110, c=-35, lx=50, ly=50, lz=50)),
        ("box", dict(s=220, c=35, lx=50, ly=50, lz=50))],
}


def fmt(v):
    return "%.2f ft" % v


class Course:
    """The course frame: origin (x0, y0) ft, heading psi (rad)."""

    def __init__(self, x0, y0, psi):
        self.x0, self.y0, self.psi = x0, y0, psi

    def w(self, s, c):
        cp, sp = math.cos(self.psi), math.sin(self.psi)
        return self.x0 + s * cp - c * sp, self.y0 + s * sp + c * cp


def obj_lines(course, i, shape, d):
    name = "o%d" % i
    yaw = math.degrees(course.psi)
    if shape == "box":
        x, y = course.w(d["s"], d["c"])
        return ("  - {name: %s, shape: box, class: building, base: [%s, %s, 0 ft], "
                "size: [%s, %s, %s], yaw_deg: %.3f}" %
                (name, fmt(x), fmt(y), fmt(d["lx"]), fmt(d["ly"]), fmt(d["lz"]), yaw))
    if shape == "cylinder":
        x, y = course.w(d["s"], d["c"])
        return ("  - {name: %s, shape: cylinder, class: pole, base: [%s, %s, 0 ft], "
                "radius: %s, height: %s}" % (name, fmt(x), fmt(y), fmt(d["radius"]),
                                             fmt(d["height"])))
    if shape == "wall":
        xa, ya = course.w(d["s"], d["c0"])
        xb, yb = course.w(d["s"], d["c1"])
        return ("  - {name: %s, shape: wall, class: wall, from: [%s, %s, 0 ft], "
                "to: [%s, %s, 0 ft], height: %s, thickness: %s}" %
                (name, fmt(xa), fmt(ya), fmt(xb), fmt(yb), fmt(d["height"]),
                 fmt(d["thickness"])))
    if shape == "tree":
        x, y = course.w(d["s"], d["c"])
        return ("  - {name: %s, shape: tree, base: [%s, %s, 0 ft], height: %s, "
                "crown_radius: %s, trunk_radius: %s}" %
                (name, fmt(x), fmt(y), fmt(d["height"]), fmt(d["crown"]), fmt(1.5)))
    if shape == "mesh":
        x, y = course.w(d["s"], d["c"])
        rel = os.path.relpath(os.path.join(ROOT, "scenes", "meshes", "gable_house.obj"),
                              d["out_dir"])
        return ("  - {name: %s, shape: mesh, class: building, file: %s, position: [%s, %s, 0 ft], "
                "yaw_deg: %.3f, scale: [%s, %s, %s], up: z}" %
                (name, rel, fmt(x), fmt(y), yaw + d["yaw"], fmt(d["lx"]), fmt(d["ly"]),
                 fmt(d["lz"])))
    raise ValueError(shape)


def make(kind, rng, out_dir, trees=0):
    objs = []
    if kind == 0:
        case = rng.choice(sorted(BENCH))
        objs = [(s, dict(d)) for s, d in BENCH[case]]
        what = "benchmark case %d turned and moved" % case
    elif kind == 1:
        for _ in range(rng.randint(3, 6)):
            objs.append(("box", dict(s=rng.uniform(60, 280), c=rng.uniform(-60, 60),
                                     lx=rng.uniform(20, 60), ly=rng.uniform(20, 70),
                                     lz=rng.uniform(25, 70))))
        what = "%d random boxes" % len(objs)
    elif kind == 2:
        band = 50 + 2.5 * trees if trees else 50
        for _ in range(trees if trees else rng.randint(6, 12)):
            objs.append(("tree", dict(s=rng.uniform(50, 290), c=rng.uniform(-band, band),
                                      height=rng.uniform(22, 50), crown=rng.uniform(6, 15))))
        what = "%d trees" % len(objs)
    elif kind == 3:
        s = rng.uniform(120, 220)
        width = rng.uniform(40, 60)
        centre = rng.choice([-1, 1]) * rng.uniform(30, 80)  # the opening, off the line
        objs.append(("wall", dict(s=s, c0=-200, c1=centre - width / 2, height=66, thickness=3)))
        objs.append(("wall", dict(s=s, c0=centre + width / 2, c1=200, height=66, thickness=3)))
        what = "a wall with a %.0f ft opening at %.0f ft off the line" % (width, centre)
    else:
        objs.append(("mesh", dict(s=rng.uniform(120, 210), c=rng.uniform(-15, 15),
                                  yaw=rng.uniform(0, 90), lx=rng.uniform(40, 70),
                                  ly=rng.uniform(30, 50), lz=rng.uniform(20, 40),
                                  out_dir=out_dir)))
        what = "the gable house mesh"
    course = Course(rng.uniform(-500, 500), rng.uniform(-500, 500), rng.uniform(-math.pi, math.pi))
    return what, course, objs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out_dir")
    ap.add_argument("--count", type=int, default=25)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--kind", choices=["bench", "boxes", "trees", "wall", "mesh"])
    ap.add_argument("--trees", type=int, default=0)
    a = ap.parse_args()
    if a.trees < 0 or a.trees > 500 or (a.trees and a.kind != "trees"):
        sys.exit("gen_scenes.py: --trees must be in [1, 500] and needs --kind trees")
    if a.count < 1 or a.count > 1000:
        sys.exit("gen_scenes.py: --count must be in [1, 1000]")
    out = os.path.abspath(a.out_dir)
    if os.path.exists(out) and (not os.path.isdir(out) or os.listdir(out)):
        sys.exit("gen_scenes.py: %s exists and is not an empty folder" % out)
    os.makedirs(out, exist_ok=True)
    bench = os.path.relpath(os.path.join(ROOT, "scenes", "benchmark", "bench.yaml"), out)
    kinds = ["bench", "boxes", "trees", "wall", "mesh"]
    for i in range(a.count):
        seed = a.seed + i
        rng = random.Random(seed)
        kind = kinds.index(a.kind) if a.kind else i % 5
        what, course, objs = make(kind, rng, out, a.trees)
        name = "gen%02d_%s" % (i, kinds[kind])
        sx, sy = course.w(0, 0)
        gx, gy = course.w(330, 0)
        lines = ["# Generated by scripts/gen_scenes.py --seed %d (scene %d, seed %d): %s." %
                 (a.seed, i, seed, what),
                 "name: %s" % name,
                 "description: %s" % what,
                 "ground: {height: 0 m}",
                 "objects:"]
        lines += [obj_lines(course, k, s, d) for k, (s, d) in enumerate(objs)]
        lines += ["benchmark:",
                  "  start: [%s, %s, 33 ft]" % (fmt(sx), fmt(sy)),
                  "  goal: [%s, %s, 33 ft]" % (fmt(gx), fmt(gy)),
                  "  clearance_horizontal: 25 ft",
                  "  clearance_vertical: 19.8 ft", ""]
        for fn, text in ((name + ".yaml", "\n".join(lines)),
                         ("run_" + name + ".yaml",
                          "# bench.yaml's settings over %s.yaml\nextends: %s\nscene: %s.yaml\n" %
                          (name, bench, name))):
            with open(os.path.join(out, fn), "x") as f:  # never overwrite
                f.write(text)
    print("wrote %d scenes to %s" % (a.count, out))


if __name__ == "__main__":
    main()
