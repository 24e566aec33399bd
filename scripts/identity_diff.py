#!/usr/bin/env python3
"""Compares two output trees of scripts/identity.sh (BEFORE and AFTER a refactoring) byte for
byte, except for the output changes issue 18 documents, which are compared by value:
  - summary.json: the plug-in's summary is nested under "guidance" (it was merged at the top
    level); every other key must be equal;
  - cuboids.json: written by nlohmann (shortest round-trip numbers) instead of `<<` at 17
    digits; the parsed documents must be equal (every number exactly).
Usage: scripts/identity_diff.py BEFORE AFTER   (exit 0: identical; 1: differences, listed)
"""
import json
import os
import sys

KERNEL_KEYS = {"status", "time_to_goal_s", "sim_time_s", "wall_time_s", "realtime_factor",
               "min_clearance_m", "clearance_violation_s", "collisions", "max_speed_mps",
               "max_climb_rate_mps", "max_accel_mps2", "seed", "version", "scenario_sha256",
               "vehicle", "base_step_s", "ticks", "clearance_box_m", "error", "lidar"}


def files(root):
    out = set()
    for d, _, fs in os.walk(root):
        for f in fs:
            out.add(os.path.relpath(os.path.join(d, f), root))
    return out


def nest_old_summary(s):
    """The old flat summary with the plug-in's keys (every key the kernel did not write, a
    plug-in's own "guidance" key included) moved under "guidance"."""
    g = {k: v for k, v in s.items() if k not in KERNEL_KEYS}
    out = {k: v for k, v in s.items() if k in KERNEL_KEYS}
    out["guidance"] = g
    return out


def main():
    a, b = sys.argv[1], sys.argv[2]
    fa, fb = files(a), files(b)
    bad = []
    for f in sorted(fa ^ fb):
        bad.append(f"only in {'BEFORE' if f in fa else 'AFTER'}: {f}")
    same = 0
    for f in sorted(fa & fb):
        pa, pb = os.path.join(a, f), os.path.join(b, f)
        da, db = open(pa, "rb").read(), open(pb, "rb").read()
        if da == db:
            same += 1
            continue
        name = os.path.basename(f)
        if name == "summary.json" and nest_old_summary(json.loads(da)) == json.loads(db):
            same += 1
            continue
        if name == "cuboids.json" and json.loads(da) == json.loads(db):
            same += 1
            continue
        bad.append(f"differs: {f}")
    for line in bad:
        print(line)
    print(f"identity: {same} of {len(fa | fb)} files equal ({len(bad)} differ)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
