#!/usr/bin/env bash
# Installs the Debian packages the engine builds against. Idempotent: installs only
# what is missing, so both README commands can call it on every run.
set -euo pipefail
pkgs=(build-essential cmake pkg-config libeigen3-dev libfcl-dev libccd-dev
      libtomlplusplus-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
      clang-format nlohmann-json3-dev
      libceres-dev                        # `beamtire mf-fit`
      openmpi-bin libopenmpi-dev          # `mpirun ... beamtire sweep` (BEAMTIRE_MPI)
      # Outputs: `beamtire plot` (matplotlib) and the VTK read-back tests (VTK's
      # readers). python3-vtk9 pulls openmpi-bin without headers, and CMake's FindMPI
      # then fails unless libopenmpi-dev is installed too.
      python3-matplotlib python3-numpy python3-vtk9
      libsleef-dev                        # vector elementary functions (MF batch path)
      # The Python module `beamtire` (pybind11 against Debian's python3) and its tests.
      pybind11-dev python3-dev python3-pytest
      # The sanitizer + fuzz tree (CMake preset `asan`): clang with libFuzzer and the
      # sanitizer runtimes, and clang's OpenMP runtime.
      clang-14 libclang-rt-14-dev libomp-14-dev)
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
