#!/usr/bin/env bash
# Baselines and flies a generated scene set (scripts/gen_scenes.py) with bench.yaml's settings and
# reports the distribution of the ratio to the offline baseline (issue 19 item 7).
# Usage: scripts/gen_scenes_bench.sh OUT_DIR [--count N] [--seed S] [-- EXTRA ofnsim run ARGS]
# env: OFNSIM (default build/ofnsim), JOBS (<= 2, default 2).
# Writes OUT_DIR/scenes/ (the generated files), OUT_DIR/NAME/{baseline,run}/ and
# OUT_DIR/gen_scenes.md (one row per scene, then the distribution). OUT_DIR must be new or empty.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ofnsim=${OFNSIM:-$root/build/ofnsim}
jobs=${JOBS:-2}
[[ $# -ge 1 ]] || { echo "usage: $0 OUT_DIR [--count N] [--seed S] [-- RUN ARGS]" >&2; exit 2; }
out=$1
shift
gen_args=()
while [[ $# -gt 0 && $1 != "--" ]]; do
  gen_args+=("$1")
  shift
done
[[ $# -gt 0 ]] && shift
run_args=("$@")
if [[ -e $out && -n $(ls -A "$out" 2>/dev/null) ]]; then
  echo "$0: $out exists and is not empty" >&2
  exit 2
fi
mkdir -p "$out"
python3 "$root/scripts/gen_scenes.py" "$out/scenes" "${gen_args[@]}"
one() {
  local scene=$1 name
  name=$(basename "$scene" .yaml)
  "$ofnsim" baseline "$scene" --out "$out/$name/baseline" >"$out/$name.baseline.log" 2>&1 || true
  "$ofnsim" run "$out/scenes/run_$name.yaml" --out "$out/$name/run" -q "${run_args[@]}" \
    >"$out/$name.run.log" 2>&1 || true
}
pids=()
for scene in "$out"/scenes/gen*.yaml; do
  one "$scene" &
  pids+=($!)
  if [[ ${#pids[@]} -ge $jobs ]]; then
    wait "${pids[0]}"
    pids=("${pids[@]:1}")
  fi
done
wait
python3 - "$out" <<'EOF'
import glob, json, os, statistics, sys
out = sys.argv[1]
rows, ratios = [], []
collisions = timeouts = failed_baselines = 0
for scene in sorted(glob.glob(os.path.join(out, "scenes", "gen*.yaml"))):
    name = os.path.basename(scene)[:-5]
    try:
        b = json.load(open(os.path.join(out, name, "baseline", "baseline.json")))
        base = b.get("time_s")
    except (OSError, ValueError):
        base = None
    try:
        s = json.load(open(os.path.join(out, name, "run", "summary.json")))
    except (OSError, ValueError):
        s = {}
    t = s.get("time_to_goal_s")
    status = s.get("status", "no run")
    col = s.get("collisions", 0) or 0
    collisions += col > 0
    timeouts += status == "timeout"
    if base is None:
        failed_baselines += 1
    ratio = t / base if (t is not None and base) else None
    if ratio is not None:
        ratios.append(ratio)
    rows.append("| %s | %s | %s | %s | %s | %.2f | %.2f | %d |" % (
        name, status, "%.1f" % t if t is not None else "-",
        "%.3f" % base if base else "-", "%.3f" % ratio if ratio else "-",
        s.get("min_clearance_m", float("nan")), s.get("clearance_violation_s", float("nan")), col))
md = ["| scene | status | time to goal [s] | offline baseline [s] | ratio | min clearance [m] | in box [s] | collisions |",
      "|---|---|---|---|---|---|---|---|"] + rows + [""]
if ratios:
    md.append("ratio over %d scenes: median %.3f, worst %.3f, best %.3f; collisions in %d, timeouts %d, "
              "baselines failed %d" % (len(ratios), statistics.median(ratios), max(ratios), min(ratios),
                                       collisions, timeouts, failed_baselines))
open(os.path.join(out, "gen_scenes.md"), "w").write("\n".join(md) + "\n")
print("\n".join(md))
EOF
