#!/usr/bin/env bash
# Plans one scene over many seeds and reports the success rate (solved and passing verify),
# the median and worst plan time and the median frame count.
#   [JOBS=2] [CLAMBER=path] bench/plan_seeds.sh [SCENE.json] [SEEDS] [TIME_LIMIT_S]
# defaults: meshes/course2d/scene.json, 20 seeds, the scene's own time limit, this tree's
# build/tools/clamber (CLAMBER: another binary, e.g. a baseline to compare with).
set -uo pipefail
cd "$(dirname "$0")/.."
scene=${1:-meshes/course2d/scene.json}
seeds=${2:-20}
limit=${3:-}
clamber=${CLAMBER:-build/tools/clamber}
[ -x "$clamber" ] || { echo "build first: tools/test or cmake --build build" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run_seed() {
  seed=$1
  args=(plan "$scene" -o "$out/$seed" --seed "$seed" --quiet)
  [ -n "$limit" ] && args+=(--time-limit "$limit")
  start=$(date +%s%N)
  "$clamber" "${args[@]}" >/dev/null 2>&1
  status=$?
  end=$(date +%s%N)
  verified=0
  [ $status -eq 0 ] && "$clamber" verify "$scene" "$out/$seed/motion.json" --quiet >/dev/null 2>&1 && verified=1
  frames=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1])).get('frames', 0))" "$out/$seed/report.json" 2>/dev/null || echo 0)
  echo "$seed $status $verified $(( (end - start) / 1000000 ))e-3 $frames"
}
export -f run_seed
export scene limit clamber out
# JOBS=2 runs two seeds at a time (each run is single-threaded).
seq 1 "$seeds" | xargs -P "${JOBS:-1}" -I{} bash -c 'run_seed {}' | sort -n | python3 -c '
import sys, statistics
rows = [line.split() for line in sys.stdin if line.strip()]
ok = [r for r in rows if r[1] == "0" and r[2] == "1"]
times = sorted(float(r[3]) for r in rows)
for r in rows: print("seed %3s  exit %s  verified %s  %7.2f s  %6s frames" % (r[0], r[1], r[2], float(r[3]), r[4]))
print("solved and verified: %d of %d (%.0f %%)" % (len(ok), len(rows), 100.0 * len(ok) / max(1, len(rows))))
if ok:
    t = sorted(float(r[3]) for r in ok)
    print("plan time of solved runs: median %.2f s, worst %.2f s; median frames %d" % (statistics.median(t), t[-1], statistics.median(int(r[4]) for r in ok)))
print("wall time of all runs: median %.2f s, worst %.2f s" % (statistics.median(times), times[-1]))
'
