#!/usr/bin/env bash
# make bench: runs the benchmarks of bench/targets.json in each bench program, one JSON file per
# program (<out>/<program>.json), then rewrites BENCHMARKS.md from them (scripts/bench_table.py).
# Usage: scripts/bench.sh [BUILD_DIR] [OUT_DIR]
# Environment: BENCH_REPETITIONS (default 5), BENCH_PROGRAMS (default: all programs in the file).
# The FEM programs take minutes to hours; BENCH_PROGRAMS="bench_trajectory ..." runs a subset.
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-build}
out=${2:-$build/bench-results}
repetitions=${BENCH_REPETITIONS:-5}
table="$src/scripts/bench_table.py"
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo 2>/dev/null | head -n 1)
mkdir -p "$out"
for program in ${BENCH_PROGRAMS:-$(python3 "$table" --programs)}; do
  echo "bench: $program" >&2
  "$build/bench/$program" --benchmark_filter="$(python3 "$table" --filter "$program")" \
    --benchmark_repetitions="$repetitions" --benchmark_report_aggregates_only=true \
    --benchmark_context=cpu_model="${cpu:-unknown}" \
    --benchmark_out="$out/$program.json" --benchmark_out_format=json
done
python3 "$table" --results "$out" --write "$src/BENCHMARKS.md"
echo "bench: BENCHMARKS.md rewritten from $out" >&2
