#!/usr/bin/env bash
# Soak run: the village's closed course (scenes/village.yaml, 800 ft x 600 ft at 70 ft, flown at
# 15 ft/s like thesis §6.5) repeated for 30 minutes of simulated time with the LIDAR fitted and
# logged, to show that memory stays flat. The same flight is run for 300, 900 and 1800 s of
# simulated time and each run's peak resident set (GNU time's "Maximum resident set size") is
# printed; the job fails if the 1800-s peak exceeds the 300-s peak by more than 16 MiB (memory
# that grows with flight time). Not a unit test: it takes minutes (about 1800 s x 3 simulated).
#
#   scripts/soak.sh [--build DIR] [--out DIR] [--laps N] [-- EXTRA OFNSIM RUN ARGS...]
#   e.g. scripts/soak.sh -- --set guidance.plugin=builtin:intoptoa
# Defaults: --build build (the Release build of scripts/build.sh), --out soak-out, --laps 12.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build
out=$root/soak-out
laps=12
extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --laps) laps=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "soak: unknown argument $1" >&2; exit 2 ;;
  esac
done
bin=$build/ofnsim
[[ -x "$bin" ]] || { echo "soak: $bin not built (scripts/build.sh $build)" >&2; exit 1; }
[[ -x /usr/bin/time ]] || { echo "soak: needs GNU time (/usr/bin/time, Debian package time)" >&2; exit 1; }

# The course after its first corner (the start), closed, `laps` times.
lap="[400 ft, -300 ft, 70 ft], [400 ft, 300 ft, 70 ft], [-400 ft, 300 ft, 70 ft], [-400 ft, -300 ft, 70 ft]"
wps=$lap
for ((i = 1; i < laps; ++i)); do wps="$wps, $lap"; done

mkdir -p "$out"
declare -A peak
printf '%-8s %-10s %10s %10s %12s %s\n' sim_s status sim_time_s wall_s peak_rss_kb rows
for d in 300 900 1800; do
  dir=$out/t$d
  /usr/bin/time -v -o "$out/time_$d.txt" "$bin" run "$root/scenes/village.yaml" --out "$dir" \
    --quiet --set "run.duration=$d s" --set run.stop_on_arrival=false \
    --set "mission.start=[-400 ft, -300 ft, 70 ft]" --set "mission.waypoints=[$wps]" \
    --set "guidance.cruise_speed=15 ft/s" \
    --set 'sensors.lidar={}' "${extra[@]}"
  peak[$d]=$(sed -n 's/.*Maximum resident set size (kbytes): *//p' "$out/time_$d.txt")
  wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): *//p' "$out/time_$d.txt")
  status=$(python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(s['status'], s['sim_time_s'])" "$dir/summary.json")
  rows=$(($(wc -l <"$dir/timeseries.csv") - 1))
  printf '%-8s %-10s %10s %10s %12s %s\n' "$d" ${status% *} ${status#* } "$wall" "${peak[$d]}" "$rows"
done
growth=$((peak[1800] - peak[300]))
echo "soak: peak RSS ${peak[1800]} kB after 1800 s simulated, ${peak[300]} kB after 300 s (growth ${growth} kB)"
if ((growth > 16384)); then
  echo "soak: memory grows with flight time (more than 16 MiB from 300 s to 1800 s)" >&2
  exit 1
fi
echo "soak: memory flat"
