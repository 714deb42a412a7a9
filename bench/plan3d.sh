#!/usr/bin/env bash
# Issue 10's figures for the bundled 3D scenes: 10 seeds each within 120 s, solved and
# verified, median and worst plan time (bench/plan_seeds.sh per scene).
#   [JOBS=1] bench/plan3d.sh [SEEDS] [TIME_LIMIT_S]
set -uo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-10}
limit=${2:-120}
for scene in rooms3d stairs3d spiral3d crawl3d risers3d slope3d; do
  echo "== $scene ($seeds seeds, $limit s)"
  bench/plan_seeds.sh "meshes/$scene/scene.json" "$seeds" "$limit"
done
