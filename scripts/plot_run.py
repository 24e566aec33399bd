#!/usr/bin/python3
"""Trajectory figures of one ofnsim run, like the thesis's Fig. 67-72 and 85-92.

    scripts/plot_run.py RUN_DIR [--out DIR] [--outline FILE] [--clearance-h M] [--clearance-v M]

Reads RUN_DIR/timeseries.csv (columns by name; t_s, x_m, y_m, z_m required) and, when present,
the scene outline JSON that `ofnsim render` writes (RUN_DIR/scene_outline.json or
RUN_DIR/render/scene_outline.json), lidar_hits.csv and guidance/global_path.csv. Writes into
DIR (default RUN_DIR/plots):

  top.png      top projection (x right, y up): obstacles, clearance boxes, path, waypoints
  side.png     side projections x-z and y-z with the same
  history.png  time histories: altitude, speed, acceleration, climb rate (with the current limit
               column when present) and clearance

Optional columns used when present: vx_mps, vy_mps, vz_mps (else differences of position),
ax_mps2, ay_mps2, az_mps2 (else differences of velocity), speed_mps, climb_limit_mps or any
column ending in it such as guidance_climb_limit_mps (the climb-limit detector's current limit),
clearance_m (distance to the nearest obstacle).
Exit code 0 on success, 2 on bad input (the message names the file and column).
Needs Debian's python3-matplotlib and python3-numpy; runs headless (Agg backend).
"""

import argparse
import csv
import json
import math
import os
import sys
import tempfile

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon, Rectangle
    import numpy as np
except ImportError as e:  # pragma: no cover - environment problem
    sys.exit(
        f"plot_run.py: {e}. Install Debian's python3-matplotlib and python3-numpy "
        "(apt-get install python3-matplotlib python3-numpy) and run with /usr/bin/python3."
    )


class InputError(Exception):
    """Bad or missing input; the message names the file and the column."""


def read_csv(path):
    """Returns {column name: list of text values} of a CSV with a header row."""
    try:
        with open(path, newline="") as f:
            rows = [r for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
    except OSError as e:
        raise InputError(f"{path}: cannot read ({e.strerror})")
    if not rows:
        raise InputError(f"{path}: no header row")
    names = [n.strip() for n in rows[0]]
    cols = {n: [] for n in names}
    for i, r in enumerate(rows[1:], start=2):
        if len(r) != len(names):
            raise InputError(f"{path}:{i}: {len(r)} fields, the header has {len(names)}")
        for n, v in zip(names, r):
            cols[n].append(v.strip())
    return cols


def numeric(cols, name, path, required=True):
    """A numeric column as a numpy array; None if absent and not required."""
    if name not in cols:
        if required:
            raise InputError(f"{path}: missing column '{name}' (columns: {', '.join(cols)})")
        return None
    try:
        a = np.array([float(v) for v in cols[name]], dtype=float)
    except ValueError as e:
        raise InputError(f"{path}: column '{name}': {e}")
    if not np.all(np.isfinite(a)):
        raise InputError(f"{path}: column '{name}' has a non-finite value")
    return a


def derivative(t, y):
    """Central differences (one-sided at the ends); zero where the time step is zero."""
    if len(t) < 2:
        return np.zeros_like(y)
    with np.errstate(divide="ignore", invalid="ignore"):
        d = np.gradient(y, t)
    d[~np.isfinite(d)] = 0.0
    return d


def convex_hull(points):
    pts = sorted(set((float(x), float(y)) for x, y in points))
    if len(pts) < 3:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def inflate(footprint, r, n=24):
    """Footprint grown by r in every horizontal direction (Minkowski sum with a disc): the
    clearance box as a vertical cylinder around the vehicle, seen from the obstacle's side."""
    pts = []
    for x, y in footprint:
        for k in range(n):
            a = 2 * math.pi * k / n
            pts.append((x + r * math.cos(a), y + r * math.sin(a)))
    return convex_hull(pts)


def find_outline(run_dir, explicit):
    if explicit:
        return explicit
    for p in (os.path.join(run_dir, "scene_outline.json"),
              os.path.join(run_dir, "render", "scene_outline.json")):
        if os.path.exists(p):
            return p
    return None


def load_outline(path):
    try:
        with open(path) as f:
            j = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        raise InputError(f"{path}: {e}")
    if j.get("format") != "ofnsim-scene-outline":
        raise InputError(f"{path}: not an ofnsim scene outline (format key)")
    return j


def save(fig, path):
    """Writes a figure atomically (temporary file in the same folder, then rename)."""
    d = os.path.dirname(path) or "."
    fd, tmp = tempfile.mkstemp(prefix=".plot_", suffix=".png", dir=d)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    try:
        fig.savefig(tmp, dpi=110, format="png")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--out", help="output folder (default RUN_DIR/plots)")
    ap.add_argument("--outline", help="scene outline JSON (default: found in RUN_DIR)")
    ap.add_argument("--clearance-h", type=float, help="clearance box half width [m]")
    ap.add_argument("--clearance-v", type=float, help="clearance box half height [m]")
    ap.add_argument("--title", help="figure title (default: the run folder's name)")
    a = ap.parse_args(argv)

    run = a.run_dir
    ts_path = os.path.join(run, "timeseries.csv")
    cols = read_csv(ts_path)
    t = numeric(cols, "t_s", ts_path)
    x, y, z = (numeric(cols, n, ts_path) for n in ("x_m", "y_m", "z_m"))
    if len(t) == 0:
        raise InputError(f"{ts_path}: no rows")
    vx, vy, vz = (numeric(cols, n, ts_path, False) for n in ("vx_mps", "vy_mps", "vz_mps"))
    if vx is None or vy is None or vz is None:
        vx, vy, vz = derivative(t, x), derivative(t, y), derivative(t, z)
    ax_, ay_, az_ = (numeric(cols, n, ts_path, False) for n in ("ax_mps2", "ay_mps2", "az_mps2"))
    if ax_ is None or ay_ is None or az_ is None:
        ax_, ay_, az_ = derivative(t, vx), derivative(t, vy), derivative(t, vz)
    speed = numeric(cols, "speed_mps", ts_path, False)
    if speed is None:
        speed = np.sqrt(vx ** 2 + vy ** 2 + vz ** 2)
    # The climb-limit detector's current limit: `climb_limit_mps`, or a guidance column ending
    # in it (the kernel prefixes guidance columns with "guidance_").
    limit_col = next((n for n in cols if n == "climb_limit_mps"), None) or next(
        (n for n in cols if n.endswith("climb_limit_mps")), None)
    climb_limit = numeric(cols, limit_col, ts_path) if limit_col else None
    clearance = numeric(cols, "clearance_m", ts_path, False)

    outline_path = find_outline(run, a.outline)
    outline = load_outline(outline_path) if outline_path else None
    ch = a.clearance_h if a.clearance_h is not None else (outline or {}).get("clearance_horizontal_m")
    cv = a.clearance_v if a.clearance_v is not None else (outline or {}).get("clearance_vertical_m")

    hits = None
    hp = os.path.join(run, "lidar_hits.csv")
    if os.path.exists(hp):
        hc = read_csv(hp)
        hits = tuple(numeric(hc, n, hp) for n in ("x_m", "y_m", "z_m"))
    gpath = None
    gp = os.path.join(run, "guidance", "global_path.csv")
    if os.path.exists(gp):
        gc = read_csv(gp)
        if all(n in gc for n in ("plan", "x_m", "y_m", "z_m")):
            plan = numeric(gc, "plan", gp)
            last = plan == plan.max() if len(plan) else plan
            gpath = tuple(numeric(gc, n, gp)[last] for n in ("x_m", "y_m", "z_m"))

    out = a.out or os.path.join(run, "plots")
    os.makedirs(out, exist_ok=True)
    title = a.title or os.path.basename(os.path.normpath(run))
    objects = (outline or {}).get("objects", [])
    notes = []
    if outline is None:
        notes.append("no scene outline: obstacles not drawn (run `ofnsim render RUN_DIR` first)")

    def markers(axis, i, j):
        for key, style, label in (("start_m", "go", "start"), ("goal_m", "r*", "goal")):
            if outline and key in outline:
                p = outline[key]
                axis.plot(p[i], p[j], style, ms=9, label=label, zorder=5)
        for w in (outline or {}).get("waypoints_m", []):
            axis.plot(w[i], w[j], "mD", ms=5, zorder=5)

    # Top projection.
    fig, axis = plt.subplots(figsize=(9, 7))
    for o in objects:
        fp = o["footprint_m"]
        if len(fp) >= 3:
            axis.add_patch(Polygon(fp, closed=True, fc="0.55", ec="0.2", lw=1, zorder=2))
            if ch:
                axis.add_patch(Polygon(inflate(fp, ch), closed=True, fill=False, ec="tab:red",
                                       ls="--", lw=1, zorder=2))
    if hits is not None and len(hits[0]):
        axis.plot(hits[0], hits[1], ".", color="tab:orange", ms=1.5, alpha=0.5, label="LIDAR hits",
                  zorder=3)
    if gpath is not None:
        axis.plot(gpath[0], gpath[1], "-", color="m", lw=1, label="global path", zorder=3)
    axis.plot(x, y, "-", color="tab:blue", lw=2, label="trajectory", zorder=4)
    markers(axis, 0, 1)
    axis.set_aspect("equal", adjustable="datalim")
    axis.set_xlabel("x [m]")
    axis.set_ylabel("y [m]")
    axis.set_title(f"{title}: top projection" + (f" (clearance {ch:.2f} m dashed)" if ch else ""))
    axis.grid(True, alpha=0.3)
    axis.legend(loc="best", fontsize=8)
    save(fig, os.path.join(out, "top.png"))

    # Side projections (x-z and y-z).
    fig, axes = plt.subplots(2, 1, figsize=(10, 8))
    for k, (idx, name, data) in enumerate(((0, "x", x), (1, "y", y))):
        axis = axes[k]
        for o in objects:
            fp = np.array(o["footprint_m"])
            if len(fp) == 0:
                continue
            lo, hi = fp[:, idx].min(), fp[:, idx].max()
            z0, z1 = o["z_min_m"], o["z_max_m"]
            axis.add_patch(Rectangle((lo, z0), hi - lo, z1 - z0, fc="0.55", ec="0.2", zorder=2))
            if ch and cv:
                axis.add_patch(Rectangle((lo - ch, z0), hi - lo + 2 * ch, z1 - z0 + cv, fill=False,
                                         ec="tab:red", ls="--", lw=1, zorder=2))
        if gpath is not None:
            axis.plot(gpath[idx], gpath[2], "-", color="m", lw=1, label="global path", zorder=3)
        axis.plot(data, z, "-", color="tab:blue", lw=2, label="trajectory", zorder=4)
        markers(axis, idx, 2)
        axis.set_xlabel(f"{name} [m]")
        axis.set_ylabel("z [m]")
        axis.set_aspect("equal", adjustable="datalim")
        axis.grid(True, alpha=0.3)
        axis.legend(loc="best", fontsize=8)
    axes[0].set_title(f"{title}: side projections")
    fig.tight_layout()
    save(fig, os.path.join(out, "side.png"))

    # Time histories.
    panels = 5
    fig, axes = plt.subplots(panels, 1, figsize=(10, 12), sharex=True)
    axes[0].plot(t, z, color="tab:blue")
    axes[0].set_ylabel("altitude z [m]")
    axes[1].plot(t, speed, color="tab:blue", label="total")
    axes[1].plot(t, np.hypot(vx, vy), color="tab:green", ls="--", label="horizontal")
    axes[1].set_ylabel("speed [m/s]")
    axes[1].legend(loc="best", fontsize=8)
    axes[2].plot(t, np.sqrt(ax_ ** 2 + ay_ ** 2 + az_ ** 2), color="k", label="|a|")
    axes[2].plot(t, ax_, lw=0.8, label="a_x")
    axes[2].plot(t, ay_, lw=0.8, label="a_y")
    axes[2].plot(t, az_, lw=0.8, label="a_z")
    axes[2].set_ylabel("acceleration [m/s²]")
    axes[2].legend(loc="best", fontsize=8, ncol=4)
    axes[3].plot(t, vz, color="tab:blue", label="climb rate")
    if climb_limit is not None:
        axes[3].plot(t, climb_limit, color="tab:red", ls="--", label="current limit")
    else:
        notes.append("no climb_limit_mps column: climb limit not drawn")
    axes[3].set_ylabel("climb rate [m/s]")
    axes[3].legend(loc="best", fontsize=8)
    if clearance is not None:
        axes[4].plot(t, clearance, color="tab:purple", label="clearance")
        if ch:
            axes[4].axhline(ch, color="tab:red", ls="--", lw=1, label=f"{ch:.2f} m")
        axes[4].legend(loc="best", fontsize=8)
    else:
        axes[4].text(0.5, 0.5, "no clearance_m column in timeseries.csv", ha="center",
                     va="center", transform=axes[4].transAxes)
        notes.append("no clearance_m column: clearance panel empty")
    axes[4].set_ylabel("clearance [m]")
    axes[-1].set_xlabel("t [s]")
    for axis in axes:
        axis.grid(True, alpha=0.3)
    axes[0].set_title(f"{title}: time histories")
    fig.tight_layout()
    save(fig, os.path.join(out, "history.png"))

    for n in notes:
        print(f"plot_run.py: note: {n}", file=sys.stderr)
    print(f"plot_run.py: wrote top.png, side.png, history.png to {out}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except InputError as e:
        print(f"plot_run.py: error: {e}", file=sys.stderr)
        sys.exit(2)
