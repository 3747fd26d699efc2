#!/usr/bin/env bash
# README command (a): install what the program needs, build only the program
# `beamtire` (target beamtire_cli) and the libraries it links, run the built-in default
# scenario into ./out and print its summary and how long the set-up took.
set -euo pipefail
cd "$(dirname "$0")/.."
start_s=$SECONDS
bash scripts/install-deps.sh run
if [ ! -f build/CMakeCache.txt ]; then
  # A first configure without the suite, benchmarks and Python module, whose packages
  # command (a) does not install; command (b) switches them on in the same tree.
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBT_BUILD_TESTS=OFF \
    -DBT_BUILD_BENCHMARKS=OFF -DBT_BUILD_PYTHON=OFF >/dev/null
fi
cmake --build build -j"$(nproc)" --target beamtire_cli
echo "run-default: set-up (install and build) took $((SECONDS - start_s)) s" >&2
./build/bin/beamtire run --out out "$@"
