#!/usr/bin/env bash
# Plans every bundled scene (meshes/*/scene.json) once and verifies it: the state of the
# bundled scenes in one table (exit status, verify, wall time, frames, modes used).
#   [JOBS=1] [SEED=1] [LIMIT=<scene's own>] bench/bundled_run.sh [NAME_FILTER]
# NAME_FILTER is a grep pattern on the scene folder's name (e.g. 3d). Outputs go to a
# temporary folder (kept when KEEP=1; its path is printed).
set -uo pipefail
cd "$(dirname "$0")/.."
clamber=build/tools/clamber
[ -x "$clamber" ] || { echo "build first: tools/test or cmake --build build" >&2; exit 2; }
filter=${1:-.}
out=$(mktemp -d)
[ "${KEEP:-0}" = 1 ] && echo "outputs in $out" || trap 'rm -rf "$out"' EXIT
run_scene() {
  scene=$1
  name=$(basename "$(dirname "$scene")")
  args=(plan "$scene" -o "$out/$name" --seed "${SEED:-1}" --quiet)
  [ -n "${LIMIT:-}" ] && args+=(--time-limit "$LIMIT")
  start=$(date +%s%N)
  "$clamber" "${args[@]}" >/dev/null 2>"$out/$name.err"
  status=$?
  end=$(date +%s%N)
  verified=0
  [ $status -eq 0 ] && "$clamber" verify "$scene" "$out/$name/motion.json" --quiet >/dev/null 2>&1 && verified=1
  summary=$(python3 -c "
import json, sys
r = json.load(open(sys.argv[1]))
print(r.get('frames', 0), ','.join(r.get('modes_used', [])) or '-')" "$out/$name/report.json" 2>/dev/null || echo "0 -")
  printf '%-14s exit %s  verified %s  %7.2f s  %s\n' "$name" "$status" "$verified" \
    "$(awk -v ns=$((end - start)) 'BEGIN { print ns / 1e9 }')" "$summary"
}
export -f run_scene
export clamber out SEED LIMIT
ls meshes/*/scene.json | grep -E "$filter" | xargs -P "${JOBS:-1}" -I{} bash -c 'run_scene {}' | sort > "$out/table"
cat "$out/table"
awk '{ n++; if ($3 == 0 && $5 == 1) ok++ } END { printf "planned and verified: %d of %d\n", ok, n }' "$out/table"
