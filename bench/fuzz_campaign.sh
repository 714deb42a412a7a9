#!/usr/bin/env bash
# Long fuzzing campaign: every fuzz target for SECONDS each (default 600), JOBS targets at a
# time (default 1), at nice 10 (the machine is shared). Corpora grow in build-fuzz/corpus/
# and are kept between campaigns; findings stay in build-fuzz/findings/. Prints each target's
# executions and final coverage (libFuzzer's cov: edges, ft: features).
#   bench/fuzz_campaign.sh [SECONDS] [JOBS]
# FUZZ_RUNS=N stops each target after N executions (at most SECONDS still); the issue-8
# campaign was FUZZ_RUNS=1000000 bench/fuzz_campaign.sh 3000 2.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600} jobs=${2:-1}
build=build-fuzz
if [ ! -x "$build/fuzz_obj" ]; then
  cmake -S fuzz -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 >/dev/null
  cmake --build "$build"
fi
targets=$(sed -n 's/^clamber_fuzzer(\([a-z_]*\) .*/\1/p' fuzz/CMakeLists.txt)
printf '%s\n' $targets | xargs -P "$jobs" -I{} nice -n 10 fuzz/run.sh "$build" {} "$seconds" "$build/corpus/{}"
