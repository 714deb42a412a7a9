#!/usr/bin/env bash
# Plans every scene of the 3D real-mesh corpus (bench/corpus3d/make_corpus3d.py,
# docs/corpus3d.md) over several seeds, verifies each, and summarises: bench/corpus_run.sh
# with CORPUS=3d (the same options: JOBS, SEEDS=3, LIMIT, ONLY; LIMIT defaults to 120 here).
#   [JOBS=1] [SEEDS=3] [LIMIT=120] [ONLY=name,name] bench/corpus3d_run.sh
LIMIT=${LIMIT:-120} CORPUS=3d exec "$(dirname "$0")/corpus_run.sh"
