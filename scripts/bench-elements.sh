#!/usr/bin/env bash
# The element-count benchmark (docs/benchmarks.md): builds bench_elements (Release),
# runs drop and pull at N = 240 ... 1,105,920 elements on 1 and 2 threads, and writes
#   benchmarks/results/elements.json  the Google Benchmark output
#   benchmarks/results/elements.csv   one row per scenario, N and thread count
#   benchmarks/results/elements.md    the table (machine and date in its header)
#   benchmarks/results/elements.png   cost per step against N, log-log, 1 and 2 threads
# Takes a few minutes on 2 cores. Extra arguments go to the benchmark program, e.g.
#   scripts/bench-elements.sh --benchmark_filter='size:[0-3]/'
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build build -j2 --target bench_elements
mkdir -p benchmarks/results
# OMP_WAIT_POLICY is left as the caller sets it (the table records it). Unset (the
# runtime's default: spin a while, then sleep) or active suits an idle machine; passive
# makes every fork and barrier a wake-up of a sleeping thread, which costs 2-thread runs
# of 17k-69k elements 2-5x (docs/benchmarks.md#wait-policy).
./build/bin/bench_elements --benchmark_format=console --benchmark_counters_tabular=true \
  --benchmark_out=benchmarks/results/elements.json --benchmark_out_format=json "$@"
# Debian's python3 (python3-matplotlib), not a python3 earlier on PATH.
/usr/bin/python3 scripts/bench_elements_report.py benchmarks/results/elements.json benchmarks/results
