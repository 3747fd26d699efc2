#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time:  scripts/fuzz.sh TARGET SECONDS [ARGS...]
# (ARGS go to libFuzzer, e.g. -jobs=2 -workers=2). TARGET is a name of
# tests/fuzz/fuzz_targets.inc (scenario, tir, mesh_obj, ...); `scripts/fuzz.sh list`
# names them. Needs the sanitizer + fuzz tree (BT_FUZZ_BUILD, default build-asan:
# `cmake --preset asan && cmake --build build-asan`).
#
# The working corpus is BT_FUZZ_BUILD/fuzz/corpus/TARGET, seeded from the target's seed
# list (examples/ files and tests/fuzz/seeds/TARGET) and kept between runs, so long
# campaigns resume. A crash, leak, sanitizer report, timeout (> 10 s for one input) or
# out-of-memory (> 2 GB) input is written to BT_FUZZ_BUILD/fuzz/findings/TARGET/ and the
# script exits non-zero; fix it and keep the input in tests/fuzz/regressions/TARGET/
# (replayed by the tests fuzz_replay_TARGET of both builds).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BT_FUZZ_BUILD:-$root/build-asan}"
if [ "${1:-}" = "list" ]; then
  sed -n 's/^BT_FUZZ_TARGET(\(.*\))$/\1/p' "$root/tests/fuzz/fuzz_targets.inc"
  exit 0
fi
if [ $# -lt 2 ]; then
  echo "usage: scripts/fuzz.sh TARGET SECONDS [libFuzzer args...] | scripts/fuzz.sh list" >&2
  exit 2
fi
target="$1"
seconds="$2"
shift 2
bin="$build/bin/fuzz/fuzz_$target"
if [ ! -x "$bin" ]; then
  echo "fuzz.sh: $bin not built (cmake --preset asan && cmake --build build-asan)" >&2
  exit 2
fi
corpus="$build/fuzz/corpus/$target"
findings="$build/fuzz/findings/$target"
mkdir -p "$corpus" "$findings"
if [ -f "$build/fuzz/$target.seeds" ]; then
  while IFS= read -r seed; do
    [ -n "$seed" ] && [ -f "$seed" ] && cp -n "$seed" "$corpus/" 2>/dev/null || true
  done <"$build/fuzz/$target.seeds"
fi
log="$build/fuzz/$target.log"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/tests/fuzz/lsan.supp}"
status=0
"$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
  -print_final_stats=1 -artifact_prefix="$findings/" "$@" "$corpus" >"$log" 2>&1 || status=$?
execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
echo "fuzz $target: ${execs:-?} executions in ${seconds} s, corpus $(ls "$corpus" | wc -l) inputs"
if [ "$status" -ne 0 ]; then
  echo "fuzz $target: FAILED (exit $status); input in $findings/, log $log:" >&2
  grep -E "ERROR|SUMMARY|runtime error|Test unit written" "$log" | head -20 >&2 || true
  exit 1
fi
