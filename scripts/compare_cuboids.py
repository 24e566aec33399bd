#!/usr/bin/python3
"""Compares a run's final cuboid database (RUN/guidance/cuboids.json) with the scene's true
objects (from RUN/scenario.resolved.yaml, i.e. the geometry that was flown): for each true
object whose footprint a cuboid overlaps, the cuboid's top error and the growth of each footprint
side (cuboid edge minus true edge, outward positive), in the cuboid's own frame; cuboids on no
object are listed too. Usage: compare_cuboids.py RUN_DIR [T_S]: with T_S, the database logged in
RUN/guidance/cuboids.csv at the last update at or before T_S instead of the final one."""
import json, math, re, sys
import yaml

FT = 0.3048
def num(v):
    if isinstance(v, (int, float)): return float(v)
    m = re.match(r"^\s*([-+0-9.eE]+)\s*(ft|m)?\s*$", str(v))
    return float(m.group(1)) * (FT if m.group(2) == "ft" else 1.0)
def vec(v): return [num(x) for x in v]

def true_objects(scene):
    out = []
    for o in scene.get("objects", []):
        s = o["shape"]; yaw = math.radians(num(o.get("yaw_deg", 0)))
        if o.get("class") in ("road",): continue
        if s == "box":
            sz = vec(o["size"])
            if "base" in o: b = vec(o["base"]); c = [b[0], b[1], b[2] + sz[2] / 2]
            else: c = vec(o["center"])
            out.append((o["name"], c[0], c[1], sz[0] / 2, sz[1] / 2, yaw, c[2] + sz[2] / 2))
        elif s == "wall":
            f, t = vec(o["from"]), vec(o["to"]); th = num(o["thickness"]); h = num(o["height"])
            L = math.hypot(t[0] - f[0], t[1] - f[1]); a = math.atan2(t[1] - f[1], t[0] - f[0])
            out.append((o["name"], (f[0] + t[0]) / 2, (f[1] + t[1]) / 2, L / 2, th / 2, a, f[2] + h))
        elif s == "cylinder" and o.get("class") != "wire" and "pitch_deg" not in o:
            b = vec(o.get("base", o.get("center"))); r = num(o["radius"]); h = num(o["height"])
            out.append((o["name"], b[0], b[1], r, r, 0.0, b[2] + h))
        elif s == "tree":
            b = vec(o["base"]); r = num(o["crown_radius"]); h = num(o["height"])
            out.append((o["name"], b[0], b[1], r, r, 0.0, b[2] + h))
    return out

def corners(cx, cy, hx, hy, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return [(cx + c * u - s * v, cy + s * u + c * v) for u, v in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))]

def extent_in(frame, pts):
    cx, cy, yaw = frame; c, s = math.cos(yaw), math.sin(yaw)
    us = [c * (x - cx) + s * (y - cy) for x, y in pts]; vs = [-s * (x - cx) + c * (y - cy) for x, y in pts]
    return min(us), max(us), min(vs), max(vs)

def main():
    run = sys.argv[1]
    scene = yaml.safe_load(open(run + "/scenario.resolved.yaml"))["scene"]
    if isinstance(scene, str):  # a scene file path (relative to the run folder or absolute)
        import os
        scene = yaml.safe_load(open(os.path.join(run, scene)))
    if len(sys.argv) > 2:
        rows = [l.strip().split(",") for l in open(run + "/guidance/cuboids.csv")][1:]
        t = max(float(r[0]) for r in rows if float(r[0]) <= float(sys.argv[2]) + 1e-9)
        cub = [{"id": int(r[1]), "center_m": [float(r[2]), float(r[3])],
                "half_size_m": [float(r[4]), float(r[5])], "yaw_rad": float(r[6]),
                "z_min_m": float(r[7]), "z_max_m": float(r[8]), "extends_up": r[9] == "1",
                "extends_lateral": r[10] == "1"} for r in rows if float(r[0]) == t]
        print(f"database at t = {t:.1f} s")
    else:
        cub = json.load(open(run + "/guidance/cuboids.json"))["cuboids"]
    objs = true_objects(scene)
    print("| object | cuboid | top true / logged [m] | top err [m] | side growth -x,+x,-y,+y (cuboid frame) [m] | flags |")
    print("|---|---|---|---|---|---|")
    matched = set()
    for (name, cx, cy, hx, hy, yaw, top) in objs:
        tp = corners(cx, cy, hx, hy, yaw)
        best = None
        for c in cub:
            hxc, hyc = c["half_size_m"]; ccx, ccy = c["center_m"]; cy_ = c.get("yaw_rad", 0)
            u0, u1, v0, v1 = extent_in((ccx, ccy, cy_), tp)
            ov = max(0, min(u1, hxc) - max(u0, -hxc)) * max(0, min(v1, hyc) - max(v0, -hyc))
            if ov > 0 and (best is None or ov > best[0]): best = (ov, c, (u0, u1, v0, v1))
        if not best: continue
        _, c, (u0, u1, v0, v1) = best; matched.add(c["id"])
        hxc, hyc = c["half_size_m"]
        g = (u0 - (-hxc), hxc - u1, v0 - (-hyc), hyc - v1)
        fl = ("up " if c.get("extends_up") else "") + ("lat" if c.get("extends_lateral") else "")
        print(f"| {name} | {c['id']} | {top:.2f} / {c['z_max_m']:.2f} | {c['z_max_m'] - top:+.2f} | "
              + ", ".join(f"{x:+.2f}" for x in g) + f" | {fl} |")
    for c in cub:
        if c["id"] not in matched:
            print(f"| (none) | {c['id']} | - / {c['z_max_m']:.2f} | | centre {c['center_m'][0]:.1f},{c['center_m'][1]:.1f} half {c['half_size_m'][0]:.1f},{c['half_size_m'][1]:.1f} | |")

main()
