#!/usr/bin/env bash
# The closed course over the village (issue 8 item 6; thesis §6.5): scenes/village_course.yaml
# (full stack, 60 ft minimum altitude, 50 ft minimum distance) at 15 and 25 ft/s, LIDAR faults
# off (village_course.yaml) and on (village_course_faults.yaml: trees seen only from 100 ft,
# false hits along the line to the sun). Prints completion, minimum distance, time.
#
# Usage: scripts/village_course.sh [OUT_DIR]   (env: OFNSIM, JOBS (<= 2))
set -euo pipefail
cd "$(dirname "$0")/.."
# The sweep scripts' shared lookup of the binary (OFNSIM overrides; default build/ofnsim).
source scripts/sweeps/common.sh
OFNSIM=$ofnsim
OUT=${1:-out/village_course}
JOBS=${JOBS:-2}
mkdir -p "$OUT"

jobs_file="$OUT/jobs.txt"
: >"$jobs_file"
for v in 15 25; do
  for f in off on; do
    printf '%s\t%s\n' "$v" "$f" >>"$jobs_file"
  done
done

run_one() {
  IFS=$'\t' read -r v f <<<"$1"
  local file=scenes/village_course.yaml
  [[ $f == on ]] && file=scenes/village_course_faults.yaml
  # speed_max: the horizontal bound combined with the 5 ft/s vertical one.
  local smax
  smax=$(/usr/bin/python3 -c "print(round(($v**2 + 25) ** 0.5, 2))")
  local name="v${v}_faults_${f}"
  "$OFNSIM" run "$file" --out "$OUT/$name" \
    --set guidance.intoptoa.horizon.u_max="$v ft/s" \
    --set guidance.intoptoa.horizon.v_min="-$v ft/s" \
    --set guidance.intoptoa.horizon.v_max="$v ft/s" \
    --set guidance.intoptoa.horizon.speed_max_horizontal="$v ft/s" \
    --set guidance.intoptoa.horizon.speed_max="$smax ft/s" \
    --set guidance.intoptoa.path_speed="$v ft/s" \
    --set guidance.perception.global_path.speed="$v ft/s" \
    >"$OUT/$name.log" 2>&1 || echo "run $name exited $?" >>"$OUT/$name.log"
  tail -n 1 "$OUT/$name.log"
}
export -f run_one
export OFNSIM OUT
tr '\n' '\0' <"$jobs_file" | xargs -0 -P "$JOBS" -I{} bash -c 'run_one "$@"' _ {}

/usr/bin/python3 - "$OUT" <<'EOF'
import csv, json, os, sys
from collections import Counter

out = sys.argv[1]
FT = 0.3048
# The two avoidance targets (scenes/village.yaml): the 50 ft primary tree (crown radius 30 ft)
# and the four trees of the secondary group (22-28 ft, crowns 8-12 ft).
PRIMARY = (-250 * FT, -300 * FT)
GROUP = [(400 * FT, 180 * FT), (385 * FT, 210 * FT), (420 * FT, 225 * FT), (395 * FT, 245 * FT)]


def nearest(rows, trunks):
    """Horizontal distance [ft] to the nearest trunk axis and the height [ft] there."""
    best = None
    for r in rows:
        x, y = float(r["x_m"]), float(r["y_m"])
        d = min(((x - a) ** 2 + (y - b) ** 2) ** 0.5 for a, b in trunks)
        if best is None or d < best[0]:
            best = (d, float(r["z_m"]))
    return f"{best[0] / FT:.0f} ft, {best[1] / FT:.0f} ft"


print("| run | status | legs done | time [s] | min distance [ft] | in 50 ft box [s] | min height over ground [ft] | max horiz. speed [ft/s] | primary tree: nearest axis, height | group: nearest axis, height | collisions | solver fallbacks / failures | events |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for name in sorted(os.listdir(out)):
    p = os.path.join(out, name)
    if not os.path.isfile(os.path.join(p, "summary.json")):
        continue
    s = json.load(open(os.path.join(p, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(p, "timeseries.csv"))))
    agl = min(float(r["z_m"]) - float(r["ground_height_m"]) for r in rows) / FT
    hs = max(float(r["hspeed_mps"]) for r in rows) / FT
    legs = max(int(float(r["guidance_intoptoa_leg"])) for r in rows)
    legs = 4 if s["status"] == "arrived" else legs
    ev = Counter()
    ep = os.path.join(p, "events.jsonl")
    if os.path.isfile(ep):
        for line in open(ep):
            try:
                ev[json.loads(line).get("type", json.loads(line).get("event", "?"))] += 1
            except json.JSONDecodeError:
                ev["?"] += 1
    t = s.get("time_to_goal_s")
    t = f"{t:.1f}" if t is not None else f"- ({s['sim_time_s']:.0f} flown)"
    g = s.get("guidance", {})
    sol = g.get("solver", {})
    print(f"| {name} | {s['status']} | {legs}/4 | {t} | {s['min_clearance_m'] / FT:.1f} "
          f"| {s['clearance_violation_s']:.2f} | {agl:.1f} | {hs:.1f} "
          f"| {nearest(rows, [PRIMARY])} | {nearest(rows, GROUP)} | {s['collisions']} "
          f"| {g.get('intoptoa', {}).get('fallbacks', 0)} / {sol.get('failures', 0)} "
          f"| {', '.join(f'{k}: {n}' for k, n in sorted(ev.items()))} |")
EOF
