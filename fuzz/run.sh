#!/usr/bin/env bash
# fuzz/run.sh BUILD_DIR TARGET SECONDS [CORPUS_DIR]: runs one fuzz target for SECONDS on its
# seed corpus (fuzz/make_seeds.py) plus CORPUS_DIR (kept between runs when given; default a
# temporary folder). Exit 0 when libFuzzer found nothing; a crash, a sanitizer report, an
# input taking more than 5 s or more than 2 GiB fails the run and keeps the input under
# BUILD_DIR/findings/TARGET/. The last lines of libFuzzer's log (execs, cov, ft) are printed.
# FUZZ_RUNS=N (environment) also stops the run after N executions, whichever comes first;
# FUZZ_SEED=S fixes libFuzzer's random seed (with FUZZ_RUNS: the same inputs every run).
set -euo pipefail
build=$1 target=$2 seconds=$3 corpus=${4:-}
root="$(cd "$(dirname "$0")/.." && pwd)"
seeds="$build/seeds"
[ -d "$seeds/$target" ] || python3 "$root/fuzz/make_seeds.py" "$seeds"
if [ -z "$corpus" ]; then
  corpus=$(mktemp -d)
  trap 'rm -rf "$corpus"' EXIT
fi
mkdir -p "$corpus" "$build/findings/$target"
log="$build/findings/$target.log"
export ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=0:allocator_may_return_null=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
runs=()
[ -n "${FUZZ_RUNS:-}" ] && runs=(-runs="$FUZZ_RUNS")
[ -n "${FUZZ_SEED:-}" ] && runs+=(-seed="$FUZZ_SEED")
status=0
"$build/$target" "${runs[@]}" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$build/findings/$target/" "$corpus" "$seeds/$target" \
  >"$log" 2>&1 || status=$?
stats=$(grep -E '^#[0-9]+.*(DONE|pulse|NEW|REDUCE|INITED)' "$log" | tail -1 || true)
execs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}' || true)
echo "$target: ${execs:-?} executions; last: ${stats:-none}"
if [ "$status" -ne 0 ]; then
  echo "$target: FAILED (exit $status); log $log:" >&2
  grep -E 'ERROR|SUMMARY|Test unit written|timeout|out-of-memory' "$log" | head -5 >&2 || true
  exit 1
fi
