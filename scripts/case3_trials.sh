#!/usr/bin/env bash
# Benchmark case 3 "as flown" (issue 8 item 5; thesis Fig. 81, §6.3): the 200 ft x 66 ft wall
# with a 0.2 s LIDAR delay, the field-of-view saturation logic off and on, ten back-and-forth
# trials each, with the flight test's 200 ft range and the pre-flight simulation's 800 ft range.
#
# A trial is one run of scenes/benchmark/run_case3.yaml (the full stack, a fresh map each
# time). Trials alternate direction (odd: start -> goal, even: goal -> start; the wall is at
# mid-course, so both legs see the same geometry) and each has its own seed with LIDAR range
# noise sigma = NOISE (default 5 cm), so that the ten trials differ the way repeated passes do.
# Independent runs rather than one multi-leg mission: after a first pass the map already holds
# the wall, so later legs of one mission would not test the first sight of it.
#
# Each trial is classified from the flown path where it crosses the wall's plane (x = 165 ft):
# |y| > 100 ft (the wall's half-width) -> around; otherwise height > 66 ft (its top) -> over;
# otherwise "through" (should come with a collision). Never crossed -> "none".
#
# Usage: scripts/case3_trials.sh [OUT_DIR]   (env: OFNSIM, JOBS (<= 2), TRIALS, NOISE)
set -euo pipefail
cd "$(dirname "$0")/.."
# The sweep scripts' shared lookup of the binary (OFNSIM overrides; default build/ofnsim).
source scripts/sweeps/common.sh
OFNSIM=$ofnsim
OUT=${1:-out/case3_trials}
JOBS=${JOBS:-2}
TRIALS=${TRIALS:-10}
NOISE=${NOISE:-0.05}
mkdir -p "$OUT"

jobs_file="$OUT/jobs.txt"
: >"$jobs_file"
for range in 200 800; do
  for sat in false true; do
    for i in $(seq 1 "$TRIALS"); do
      if ((i % 2 == 1)); then
        dir="fwd"
        start="[0 ft, 0 ft, 33 ft]"
        goal="[[330 ft, 0 ft, 33 ft]]"
      else
        dir="rev"
        start="[330 ft, 0 ft, 33 ft]"
        goal="[[0 ft, 0 ft, 33 ft]]"
      fi
      name="r${range}_sat_${sat}_t$(printf %02d "$i")_${dir}"
      printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$range" "$sat" "$i" "$start" "$goal" >>"$jobs_file"
    done
  done
done

run_one() {
  IFS=$'\t' read -r name range sat seed start goal <<<"$1"
  "$OFNSIM" run scenes/benchmark/run_case3.yaml --out "$OUT/$name" \
    --set run.seed="$seed" \
    --set sensors.lidar.max_range="$range ft" \
    --set guidance.intoptoa.waypoints.sensor_range="$range ft" \
    --set sensors.lidar.latency=0.2s \
    --set sensors.lidar.faults.range_noise_sigma="$NOISE" \
    --set guidance.perception.saturation.enabled="$sat" \
    --set "mission.start=$start" \
    --set "mission.waypoints=$goal" >"$OUT/$name.log" 2>&1 || echo "run $name exited $?" >>"$OUT/$name.log"
  tail -n 1 "$OUT/$name.log"
}
export -f run_one
export OFNSIM OUT NOISE
tr '\n' '\0' <"$jobs_file" | xargs -0 -P "$JOBS" -I{} bash -c 'run_one "$@"' _ {}

/usr/bin/python3 - "$OUT" <<'EOF'
import csv, json, os, sys
from collections import defaultdict

out = sys.argv[1]
FT = 0.3048
WALL_X, HALF_W, TOP = 165 * FT, 100 * FT, 66 * FT


def classify(path):
    rows = list(csv.DictReader(open(os.path.join(path, "timeseries.csv"))))
    xs = [float(r["x_m"]) for r in rows]
    ys = [float(r["y_m"]) for r in rows]
    zs = [float(r["z_m"]) for r in rows]
    kind = "none"
    for k in range(1, len(rows)):
        if (xs[k - 1] - WALL_X) * (xs[k] - WALL_X) <= 0 and xs[k - 1] != xs[k]:
            if abs(ys[k]) > HALF_W:
                kind = "around"
            elif zs[k] > TOP:
                kind = "over"
            else:
                kind = "through"
            break
    return kind, max(zs) / FT, max(abs(y) for y in ys) / FT


runs = []
for name in sorted(os.listdir(out)):
    p = os.path.join(out, name)
    if not os.path.isfile(os.path.join(p, "summary.json")):
        continue
    s = json.load(open(os.path.join(p, "summary.json")))
    kind, zmax, ymax = classify(p)
    rng, sat = name.split("_")[0][1:], name.split("_")[2]
    runs.append(dict(name=name, range=rng, sat=sat, kind=kind, zmax=zmax, ymax=ymax,
                     status=s["status"], t=s.get("time_to_goal_s"), coll=s["collisions"],
                     clr=s["min_clearance_m"] / FT, box=s["clearance_violation_s"],
                     fb=s.get("guidance", {}).get("intoptoa", {}).get("fallbacks", 0)))

print("| trial | status | path | time [s] | max height [ft] | max abs(y) [ft] | min clearance [ft] | in box [s] | collisions | fallbacks |")
print("|---|---|---|---|---|---|---|---|---|---|")
for r in runs:
    t = "-" if r["t"] is None else f"{r['t']:.1f}"
    print(f"| {r['name']} | {r['status']} | {r['kind']} | {t} | {r['zmax']:.1f} | {r['ymax']:.1f} "
          f"| {r['clr']:.1f} | {r['box']:.2f} | {r['coll']} | {r['fb']} |")
print()
print("| range | saturation logic | trials | over | around | other | arrived | collisions | time over [s] mean (min-max) | time around [s] mean (min-max) |")
print("|---|---|---|---|---|---|---|---|---|---|")
groups = defaultdict(list)
for r in runs:
    groups[(int(r["range"]), r["sat"])].append(r)


def stat(ts):
    return "-" if not ts else f"{sum(ts) / len(ts):.1f} ({min(ts):.1f}-{max(ts):.1f})"


for (rng, sat), g in sorted(groups.items()):
    n_over = sum(r["kind"] == "over" for r in g)
    n_around = sum(r["kind"] == "around" for r in g)
    arrived = sum(r["status"] == "arrived" for r in g)
    t_over = [r["t"] for r in g if r["kind"] == "over" and r["t"] is not None]
    t_around = [r["t"] for r in g if r["kind"] == "around" and r["t"] is not None]
    print(f"| {rng} ft | {'on' if sat == 'true' else 'off'} | {len(g)} | {n_over} | {n_around} "
          f"| {len(g) - n_over - n_around} | {arrived} | {sum(r['coll'] for r in g)} "
          f"| {stat(t_over)} | {stat(t_around)} |")
EOF
