#!/usr/bin/env bash
# README command (b): install what is missing, then
#  1. the normal build (Release, gcc), the format check and the whole suite (CTest);
#  2. the sanitizer tree (preset `asan`: clang, ASan + UBSan, every report fatal) built
#     into build-asan, the suite again there (tests that cannot run under ASan are
#     excluded below), then every libFuzzer target for BT_FUZZ_SECONDS (10) seconds.
# BT_SKIP_SANITIZE=1 stops after step 1 (quick local check).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh all
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBT_BUILD_TESTS=ON -DBT_BUILD_BENCHMARKS=ON \
  -DBT_BUILD_PYTHON=ON >/dev/null
cmake --build build -j"$(nproc)"
bash scripts/check-format.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
if [ "${BT_SKIP_SANITIZE:-0}" = "1" ]; then exit 0; fi

cmake --preset asan >/dev/null
cmake --build build-asan -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan.supp
# Tests that do not run under ASan are listed, with the reason, in
# tests/fuzz/asan_excluded_tests.txt (one CTest name pattern a line).
excluded="$(grep -v -e '^#' -e '^$' tests/fuzz/asan_excluded_tests.txt | paste -sd'|' || true)"
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 900 -LE fuzz \
  ${excluded:+-E "$excluded"}
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -L fuzz
