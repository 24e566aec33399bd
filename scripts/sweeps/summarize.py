#!/usr/bin/python3
"""One CSV row per run folder: the folder name and every summary.json number (nested keys
joined with '.'). Usage: scripts/sweeps/summarize.py OUT/*/ > table.csv

The example shell sweeps name each run folder after its parameter values (speed_15ftps, ...),
so the folder column identifies the run. `ofnsim sweep` writes a richer table itself
(runs.csv: parameters with units, state, failure message)."""
import csv
import json
import os
import sys


def flatten(d, prefix=""):
    out = {}
    for k, v in d.items():
        key = prefix + k
        if isinstance(v, dict):
            out.update(flatten(v, key + "."))
        else:
            out[key] = v
    return out


def main(argv):
    rows, cols = [], []
    for d in argv[1:]:
        path = os.path.join(d, "summary.json")
        row = {"folder": os.path.basename(os.path.normpath(d))}
        try:
            with open(path) as f:
                row.update(flatten(json.load(f)))
        except (OSError, ValueError):
            row["status"] = "missing"  # failed (see its log) or not run
        for k in row:
            if k not in cols:
                cols.append(k)
        rows.append(row)
    w = csv.DictWriter(sys.stdout, fieldnames=cols, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in cols})


if __name__ == "__main__":
    main(sys.argv)
