#!/usr/bin/python3
"""Figure of one metric against one parameter of an `ofnsim sweep` (matplotlib, Agg backend).

Usage:
  scripts/plot_sweep.py SWEEP_DIR --x PARAM_COLUMN --y METRIC_COLUMN [--group COLUMN]
                        [--out FILE.png] [--title TEXT]

Reads SWEEP_DIR/runs.csv (or a runs.csv given directly). Only runs whose state is `done` and
whose metric is a number are plotted; every run is one marker. Where several runs share an x
value (seeds, Monte Carlo samples) the line goes through their mean and a band spans their
minimum to maximum. --group draws one line per value of another column (for example the second
parameter of a grid). Column names carry their units (`guidance.cruise_speed_mps`,
`time_to_goal_s`); the axis labels show them. Default output: SWEEP_DIR/plot_<y>_vs_<x>.png.
Exit status 2 on a missing column or nothing to plot."""
import argparse
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep", help="sweep output folder (or its runs.csv)")
    ap.add_argument("--x", required=True, help="parameter column, e.g. guidance.cruise_speed_mps")
    ap.add_argument("--y", required=True, help="metric column, e.g. time_to_goal_s")
    ap.add_argument("--group", help="one line per value of this column")
    ap.add_argument("--out", help="output PNG")
    ap.add_argument("--title", help="figure title (default: the sweep folder)")
    a = ap.parse_args(argv[1:])

    table = a.sweep if a.sweep.endswith(".csv") else os.path.join(a.sweep, "runs.csv")
    try:
        with open(table, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        print(f"plot_sweep: error: cannot read {table}: {e}", file=sys.stderr)
        return 2
    cols = rows[0].keys() if rows else []
    for c in [a.x, a.y] + ([a.group] if a.group else []):
        if c not in cols:
            print(f"plot_sweep: error: no column '{c}' in {table}; columns: {', '.join(cols)}",
                  file=sys.stderr)
            return 2

    series = defaultdict(lambda: defaultdict(list))
    skipped = 0
    for r in rows:
        x, y = number(r[a.x]), number(r[a.y])
        if r.get("state") != "done" or x is None or y is None:
            skipped += 1
            continue
        series[r[a.group] if a.group else ""][x].append(y)
    if not series:
        print(f"plot_sweep: error: no finished run with numeric {a.x} and {a.y}", file=sys.stderr)
        return 2

    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=120)
    for name in sorted(series, key=lambda s: (number(s) is None, number(s) or 0, s)):
        pts = series[name]
        xs = sorted(pts)
        label = f"{a.group} = {name}" if a.group else None
        line = ax.plot(xs, [sum(pts[x]) / len(pts[x]) for x in xs], "-", label=label)[0]
        colour = line.get_color()
        ax.scatter([x for x in xs for _ in pts[x]], [y for x in xs for y in pts[x]], s=14,
                   color=colour, alpha=0.7, zorder=3)
        if any(len(pts[x]) > 1 for x in xs):
            ax.fill_between(xs, [min(pts[x]) for x in xs], [max(pts[x]) for x in xs],
                            color=colour, alpha=0.15, linewidth=0)
    ax.set_xlabel(a.x)
    ax.set_ylabel(a.y)
    ax.grid(True, alpha=0.3)
    if a.group:
        ax.legend(fontsize=8)
    n = sum(len(v) for s in series.values() for v in s.values())
    ax.set_title(a.title or f"{os.path.basename(os.path.normpath(a.sweep))}: {n} runs"
                 + (f" ({skipped} not plotted)" if skipped else ""), fontsize=10)
    fig.tight_layout()
    out = a.out or os.path.join(os.path.dirname(table) or ".", f"plot_{a.y}_vs_{a.x}.png")
    fig.savefig(out)
    print(f"wrote {out} ({n} runs{', %d skipped' % skipped if skipped else ''})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
