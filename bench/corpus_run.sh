#!/usr/bin/env bash
# Plans every scene of the real-mesh corpus (bench/corpus/make_corpus.py, docs/corpus.md) over
# several seeds, verifies each solved motion, and prints per scene solved/verified, then the
# success rate over all runs and the median and worst plan time of the verified runs.
#   [JOBS=2] [SEEDS=3] [LIMIT=60] [ONLY=name,name] [CORPUS=3d] [CLAMBER=path] bench/corpus_run.sh
# CLAMBER: another binary than build/tools/clamber (e.g. a baseline to compare with).
# Runs at nice 10 (the machine is shared). Outputs stay in CACHE/runs/SCENE/SEED/ (motion,
# report, preview, stderr) for a look at the failures; CACHE as in make_corpus.py.
# CORPUS=3d runs the 3D corpus instead (bench/corpus3d/make_corpus3d.py, CACHE/scenes3d/ and
# CACHE/runs3d/; bench/corpus3d_run.sh, docs/corpus3d.md).
set -uo pipefail
cd "$(dirname "$0")/.."
clamber=${CLAMBER:-$PWD/build/tools/clamber}  # CLAMBER=/path/to/binary: another build (a reference)
[ -x "$clamber" ] || { echo "build first: tools/test or cmake --build build" >&2; exit 2; }
cache=${CLAMBER_CORPUS_CACHE:-$HOME/.cache/clamber-corpus}
export CLAMBER_CORPUS_CACHE=$cache
if [ "${CORPUS:-2d}" = 3d ]; then
  make=bench/corpus3d/make_corpus3d.py scenes=$cache/scenes3d runs=$cache/runs3d
else
  make=bench/corpus/make_corpus.py scenes=$cache/scenes runs=$cache/runs
fi
python3 "$make" ${ONLY:+--only "$ONLY"} >/dev/null || echo "corpus_run: some scenes were skipped (above)" >&2
seeds=${SEEDS:-3}
limit=${LIMIT:-60}
mkdir -p "$runs"

run_one() {
  name=$1 seed=$2
  scene=$scenes/$name/scene.json
  out=$runs/$name/$seed
  rm -rf "$out" && mkdir -p "$out"
  start=$(date +%s%N)
  nice -n 10 "$clamber" plan "$scene" -o "$out" --seed "$seed" --time-limit "$limit" --quiet >/dev/null 2>"$out/stderr.txt"
  status=$?
  end=$(date +%s%N)
  verified=0
  [ $status -eq 0 ] && nice -n 10 "$clamber" verify "$scene" "$out/motion.json" --quiet >/dev/null 2>>"$out/stderr.txt" && verified=1
  reason=$(head -c 300 "$out/stderr.txt" | head -n 1 | tr '\t' ' ')
  printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$seed" "$status" "$verified" "$(( (end - start) / 1000000 ))e-3" "$reason"
}
export -f run_one
export scenes runs limit clamber

names=$(awk -F'\t' 'NR > 1 {print $1}' "$scenes/index.tsv")
if [ -n "${ONLY:-}" ]; then names=$(echo "$names" | grep -xF "$(echo "$ONLY" | tr ',' '\n')"); fi
for name in $names; do for seed in $(seq 1 "$seeds"); do echo "$name $seed"; done; done |
  xargs -P "${JOBS:-1}" -L 1 bash -c 'run_one "$0" "$1"' > "$runs/summary.tsv"

python3 - "$runs/summary.tsv" "$scenes/index.tsv" <<'PY'
import csv, statistics, sys
rows = [r for r in csv.reader(open(sys.argv[1]), delimiter="\t") if r]
covers = {r[0]: r[1] for r in csv.reader(open(sys.argv[2]), delimiter="\t")}
order = list(dict.fromkeys(r[0] for r in sorted(rows, key=lambda r: list(covers).index(r[0]) if r[0] in covers else 0)))
ok_times = []
for name in order:
    mine = sorted((r for r in rows if r[0] == name), key=lambda r: int(r[1]))
    solved = sum(r[2] == "0" for r in mine)
    verified = [r for r in mine if r[2] == "0" and r[3] == "1"]
    ok_times += [float(r[4]) for r in verified]
    detail = "; ".join("seed %s: exit %s%s" % (r[1], r[2], (" " + r[5][:110]) if r[2] != "0" and r[5] else "") for r in mine if r[3] != "1")
    print("%-20s solved %d/%d  verified %d/%d  %s%s" % (name, solved, len(mine), len(verified), len(mine),
          " ".join("%.1fs" % float(r[4]) for r in mine), ("  [" + detail + "]") if detail else ""))
total = len(rows)
good = len(ok_times)
print("corpus: %d of %d runs solved and verified (%.0f %%) over %d scenes" % (good, total, 100.0 * good / max(1, total), len(order)))
if ok_times:
    print("plan time of verified runs: median %.2f s, worst %.2f s" % (statistics.median(ok_times), max(ok_times)))
PY
