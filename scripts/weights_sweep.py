#!/usr/bin/env python3
"""Flies the benchmark cases and a generated scene set under several guidance settings and
tabulates each setting's ratios to the offline baselines (issue 19 item 2: the §5.2 weights are
chosen by a documented sweep over the benchmark scenes *and* a generated set, the same for every
scene, never per case).

Usage:
  scripts/weights_sweep.py OUT_DIR --gen GEN_DIR [--cases 1,2,3,4,5,6] [--jobs N] [--resume]
      --setting NAME KEY=VALUE [KEY=VALUE ...] [--setting NAME ...]

GEN_DIR is a folder written by scripts/gen_scenes_bench.sh: its scenes/run_NAME.yaml are flown
and its NAME/baseline/baseline.json give the baselines (they do not depend on the guidance
settings, so they are not recomputed). The benchmark cases' baselines are the scene files'
`benchmark.offline_baseline`. A setting with no KEY=VALUE flies the committed bench.yaml.
Every run is `ofnsim run FILE --out OUT_DIR/NAME/SCENE -q --set run.record_wall_time=false
--set KEY=VALUE ...` (an argument vector; no shell), JOBS at a time (default 2).

Writes OUT_DIR/NAME/SCENE/ (each run's folder), then OUT_DIR/weights_sweep.json and
OUT_DIR/weights_sweep.md (one row per setting: the six cases' ratios and box times, the generated
set's median/worst ratio, timeouts and collisions), each through a temporary file created with
O_EXCL|O_NOFOLLOW and renamed. OUT_DIR must be new or empty: nothing is overwritten. --resume
goes on in an OUT_DIR this script wrote (it holds weights_sweep.started): a run whose
summary.json exists and does not say "interrupted" is not flown again (settings are named: give a changed setting a new name),
the others are flown again into their folders, and the report is written anew. Env:
OFNSIM (default build/ofnsim). Units: times in s, clearances in m, ratios dimensionless.
"""
import argparse
import concurrent.futures
import json
import os
import re
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fail(msg):
    print("weights_sweep.py: " + msg, file=sys.stderr)
    sys.exit(2)


def write_atomic(path, text):
    d, base = os.path.split(path)
    tmp = os.path.join(d, "." + base + ".tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o644)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.rename(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def case_baseline(n):
    scene = os.path.join(ROOT, "scenes", "benchmark", "case%d.yaml" % n)
    with open(scene, encoding="utf-8") as f:
        for line in f:
            m = re.match(r"\s*offline_baseline:\s*([0-9.]+)\s*s\s*$", line)
            if m:
                return float(m.group(1))
    fail("%s: no 'benchmark.offline_baseline: N s' line" % scene)


def finished(summary):
    """A run to keep on --resume: its summary exists and it was not interrupted (a sweep
    stopped with SIGINT/SIGTERM leaves its runs' summaries with status "interrupted")."""
    try:
        with open(summary, encoding="utf-8") as f:
            return json.load(f).get("status") != "interrupted"
    except (OSError, ValueError):
        return False


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("out")
    p.add_argument("--gen", required=True, help="a folder written by scripts/gen_scenes_bench.sh")
    p.add_argument("--cases", default="1,2,3,4,5,6")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--resume", action="store_true",
                   help="go on in an OUT_DIR this script wrote; finished runs are kept")
    p.add_argument("--setting", nargs="+", action="append", required=True,
                   metavar=("NAME", "KEY=VALUE"))
    a = p.parse_args(argv)
    if a.jobs < 1 or a.jobs > 64:
        fail("--jobs: expected 1..64, got %d" % a.jobs)
    try:
        a.cases = [int(c) for c in a.cases.split(",") if c]
    except ValueError:
        fail("--cases: expected comma-separated case numbers 1..6, got '%s'" % a.cases)
    if any(c < 1 or c > 6 for c in a.cases):
        fail("--cases: expected case numbers 1..6, got '%s'" % ",".join(map(str, a.cases)))
    names = set()
    for s in a.setting:
        if not re.fullmatch(r"[A-Za-z0-9_.+-]+", s[0]):
            fail("--setting: the name '%s' must be letters, digits, _ . + -" % s[0][:80])
        if s[0] in names:
            fail("--setting: the name '%s' is given twice" % s[0])
        names.add(s[0])
        for kv in s[1:]:
            if "=" not in kv or kv.startswith("="):
                fail("--setting %s: expected KEY=VALUE, got '%s'" % (s[0], kv[:80]))
    return a


def main(argv):
    a = parse_args(argv)
    ofnsim = os.environ.get("OFNSIM", os.path.join(ROOT, "build", "ofnsim"))
    marker = os.path.join(a.out, "weights_sweep.started")
    if a.resume:
        if os.path.islink(a.out) or not os.path.isfile(marker):
            fail("--resume: %s is not a folder this script wrote (no weights_sweep.started)" % a.out)
    elif os.path.lexists(a.out) and (not os.path.isdir(a.out) or os.listdir(a.out)):
        fail("%s exists and is not an empty folder" % a.out)
    if not os.path.isdir(os.path.join(a.gen, "scenes")):
        fail("--gen %s: expected a folder written by scripts/gen_scenes_bench.sh (no scenes/ in it)"
             % a.gen[:80])
    gen_scenes = sorted(f[len("run_"):-len(".yaml")]
                        for f in os.listdir(os.path.join(a.gen, "scenes"))
                        if f.startswith("run_") and f.endswith(".yaml"))
    scenes = []  # (scene name, run file, baseline [s], kind)
    for n in a.cases:
        scenes.append(("case%d" % n, os.path.join(ROOT, "scenes", "benchmark", "run_case%d.yaml" % n),
                       case_baseline(n), "case"))
    for g in gen_scenes:
        bj = os.path.join(a.gen, g, "baseline", "baseline.json")
        try:
            with open(bj, encoding="utf-8") as f:
                base = json.load(f).get("time_s")
        except (OSError, ValueError):
            base = None
        scenes.append((g, os.path.join(a.gen, "scenes", "run_%s.yaml" % g), base, "gen"))
    os.makedirs(a.out, exist_ok=True)
    if not a.resume:
        write_atomic(marker, "")
    jobs = []
    for s in a.setting:
        sdir = os.path.join(a.out, s[0])
        if not (a.resume and os.path.isdir(sdir) and not os.path.islink(sdir)):
            os.mkdir(sdir)
        for name, run_file, _, _ in scenes:
            if a.resume and finished(os.path.join(sdir, name, "summary.json")):
                continue
            cmd = [ofnsim, "run", run_file, "--out", os.path.join(a.out, s[0], name), "-q",
                   "--set", "run.record_wall_time=false"]
            for kv in s[1:]:
                cmd += ["--set", kv]
            jobs.append((s[0], name, cmd))

    def run(job):
        setting, name, cmd = job
        log = os.path.join(a.out, setting, name + ".log")
        flags = os.O_WRONLY | os.O_CREAT | os.O_NOFOLLOW | (os.O_TRUNC if a.resume else os.O_EXCL)
        fd = os.open(log, flags, 0o644)
        with os.fdopen(fd, "w") as f:
            rc = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT)
        print("%s %s: exit %d" % (setting, name, rc), flush=True)
        return rc

    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        list(ex.map(run, jobs))

    result = {"cases": a.cases, "gen": os.path.abspath(a.gen), "settings": []}
    for s in a.setting:
        rows = []
        for name, _, base, kind in scenes:
            try:
                with open(os.path.join(a.out, s[0], name, "summary.json"), encoding="utf-8") as f:
                    sm = json.load(f)
            except (OSError, ValueError):
                sm = {}
            t = sm.get("time_to_goal_s")
            rows.append({"scene": name, "kind": kind, "status": sm.get("status", "no run"),
                         "time_to_goal_s": t, "baseline_s": base,
                         "ratio": t / base if (t is not None and base) else None,
                         "in_box_s": sm.get("clearance_violation_s"),
                         "min_clearance_m": sm.get("min_clearance_m"),
                         "collisions": sm.get("collisions")})
        result["settings"].append({"name": s[0], "set": s[1:], "rows": rows})

    def stats(rows):
        r = [x["ratio"] for x in rows if x["ratio"] is not None]
        box = [x["in_box_s"] for x in rows if x["in_box_s"] is not None]
        return {"n": len(rows), "arrived": sum(x["status"] == "arrived" for x in rows),
                "timeouts": sum(x["status"] == "timeout" for x in rows),
                "collided": sum((x["collisions"] or 0) > 0 for x in rows),
                "median": statistics.median(r) if r else None, "worst": max(r) if r else None,
                "box_total_s": sum(box), "box_worst_s": max(box) if box else None}

    def f3(v):
        return "-" if v is None else "%.3f" % v

    def f2(v):
        return "-" if v is None else "%.2f" % v

    md = ["# Guidance settings swept over the benchmark cases and a generated set", "",
          "`scripts/weights_sweep.py " + " ".join(argv) + "`", "",
          "Ratio: time to goal / offline baseline; in box: s inside the clearance box.", "",
          "| setting | " + " | ".join("case %d" % c for c in a.cases) +
          " | cases worst | cases box total [s] | gen median | gen worst | gen box total [s] | "
          "timeouts | collided |",
          "|---|" + "---|" * (len(a.cases) + 7)]
    for st in result["settings"]:
        cases = [x for x in st["rows"] if x["kind"] == "case"]
        gen = [x for x in st["rows"] if x["kind"] == "gen"]
        sc, sg = stats(cases), stats(gen)
        st["cases"], st["gen_stats"] = sc, sg
        cells = ["%s (%s)" % (f3(x["ratio"]), f2(x["in_box_s"])) for x in cases]
        md.append("| %s | %s | %s | %.2f | %s | %s | %.2f | %d | %d |" % (
            st["name"], " | ".join(cells), f3(sc["worst"]), sc["box_total_s"], f3(sg["median"]),
            f3(sg["worst"]), sg["box_total_s"], sc["timeouts"] + sg["timeouts"],
            sc["collided"] + sg["collided"]))
    md += ["", "Settings:", ""]
    for st in result["settings"]:
        md.append("- %s: %s" % (st["name"], " ".join("`--set %s`" % kv for kv in st["set"]) or
                                "bench.yaml as committed"))
    md += ["", "Per scene (ratio, s in the box):", "",
           "| scene | baseline [s] | " + " | ".join(st["name"] for st in result["settings"]) + " |",
           "|---|---|" + "---|" * len(result["settings"])]
    for i, (name, _, base, _) in enumerate(scenes):
        cells = []
        for st in result["settings"]:
            x = st["rows"][i]
            cells.append(("%s (%s)" % (f3(x["ratio"]), f2(x["in_box_s"]))) if x["status"] == "arrived"
                         else "%s (%s)" % (x["status"], f2(x["in_box_s"])))
        md.append("| %s | %s | %s |" % (name, f3(base), " | ".join(cells)))
    for f, text in (("weights_sweep.json", json.dumps(result, indent=1) + "\n"),
                    ("weights_sweep.md", "\n".join(md) + "\n")):
        if a.resume and os.path.islink(os.path.join(a.out, f)):
            fail("%s is a symbolic link: not replaced" % os.path.join(a.out, f))
        write_atomic(os.path.join(a.out, f), text)
    print("\n".join(md[:8 + len(result["settings"])]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
