#!/usr/bin/env python3
"""A run from Python against the same run from the ofnsim program: wall time, A/B interleaved.

For each scenario and repetition, in turn: (a) `ofnsim run SCENARIO --out DIR` as a child
process (its whole wall time: start, load, run, files), (b) ofnsim.run(SCENARIO, out=DIR) in
this interpreter, (c) ofnsim.run(SCENARIO) without out (also reading the results back as
arrays). Prints the medians and the ratios b/a and c/a. The issue's target: within 5 %.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/run_wall.py --reps 5
"""

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import ofnsim
from ofnsim import _paths

SCENARIOS = ["scenes/benchmark/run_case3.yaml", "scenes/benchmark/case1.yaml"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--scenario", action="append", help="scenario (default: run_case3, case1)")
    ap.add_argument("--exe", default=_paths.OFNSIM)
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="ofnsim-bench-")
    sets = ["run.record_wall_time=false"]
    try:
        for sc in args.scenario or SCENARIOS:
            t = {"cli": [], "py_out": [], "py_mem": []}
            for i in range(args.reps):
                out = os.path.join(tmp, f"cli{i}")
                t0 = time.perf_counter()
                subprocess.run([args.exe, "run", sc, "--set", sets[0], "--out", out, "-q"],
                               check=True)
                t["cli"].append(time.perf_counter() - t0)
                out = os.path.join(tmp, f"py{i}")
                t0 = time.perf_counter()
                ofnsim.run(sc, sets, out=out)
                t["py_out"].append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                ofnsim.run(sc, sets)
                t["py_mem"].append(time.perf_counter() - t0)
            med = {k: statistics.median(v) for k, v in t.items()}
            print(f"{sc}: {args.reps} reps, medians: ofnsim run {med['cli']:.3f} s, "
                  f"ofnsim.run(out=) {med['py_out']:.3f} s ({med['py_out'] / med['cli']:.3f}), "
                  f"ofnsim.run() {med['py_mem']:.3f} s ({med['py_mem'] / med['cli']:.3f})")
            for k, v in t.items():
                print(f"  {k:7s} " + " ".join(f"{x:.3f}" for x in v))
            sys.stdout.flush()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
