#!/usr/bin/env bash
# Installs the Debian packages the engine builds against. Idempotent: installs only
# what is missing, so both README commands can call it on every run.
#   install-deps.sh run   what the program `beamtire` needs to build and run (command a)
#   install-deps.sh all   that plus the test suite, benchmarks, Python module, sanitizer
#                         and fuzz tree (command b; the default)
set -euo pipefail
profile="${1:-all}"
run_pkgs=(build-essential cmake pkg-config libeigen3-dev libfcl-dev libccd-dev
      libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
      libceres-dev                        # `beamtire mf-fit`
      openmpi-bin libopenmpi-dev          # `mpirun ... beamtire sweep` (BEAMTIRE_MPI)
      libsleef-dev                        # vector elementary functions (MF batch path)
      libfftw3-dev                        # DCTs of the beam net's lateral modes
      libgdal-dev                         # GeoTIFF and other rasters as terrain
      python3-matplotlib python3-numpy)   # `beamtire plot`
test_pkgs=(libgtest-dev libgmock-dev libbenchmark-dev clang-format
      # The VTK read-back tests (VTK's readers). python3-vtk9 pulls openmpi-bin without
      # headers, and CMake's FindMPI then fails unless libopenmpi-dev is installed too.
      python3-vtk9
      # The Python module `beamtire` (pybind11 against Debian's python3) and its tests.
      pybind11-dev python3-dev python3-pytest
      # The sanitizer + fuzz tree (CMake preset `asan`): clang with libFuzzer and the
      # sanitizer runtimes, and clang's OpenMP runtime.
      clang-14 libclang-rt-14-dev libomp-14-dev)
case "$profile" in
  run) pkgs=("${run_pkgs[@]}") ;;
  all) pkgs=("${run_pkgs[@]}" "${test_pkgs[@]}") ;;
  *) echo "install-deps.sh: unknown profile '$profile' (run or all)" >&2; exit 2 ;;
esac
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
