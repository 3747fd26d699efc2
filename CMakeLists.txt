cmake_minimum_required(VERSION 3.20)
project(beamtire VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BT_WERROR "Treat warnings as errors" ON)
option(BT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(BT_BUILD_PYTHON "Build the Python module beamtire (pybind11, NumPy)" ON)
option(BT_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BT_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl 0.7 REQUIRED)           # imported target `fcl` (see docs/contact.md)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # reads run.json back (sweep summaries, tests)
# MPI for `beamtire sweep` across ranks: optional, on by default when found.
find_package(MPI COMPONENTS CXX)
option(BEAMTIRE_MPI "Build the MPI form of `beamtire sweep` (Open MPI)" ${MPI_CXX_FOUND})
if(BEAMTIRE_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "BEAMTIRE_MPI=ON but no MPI C++ found: install libopenmpi-dev openmpi-bin")
endif()
find_package(Ceres REQUIRED)         # Ceres::ceres: least squares for `beamtire mf-fit`
find_package(GDAL CONFIG REQUIRED)   # GDAL::GDAL: GeoTIFF and other rasters as terrain (terrain/)

# Common compile options for every target of the project.
add_library(bt_options INTERFACE)
# Warnings and definitions apply to this build only, not to projects using the installed
# package (engine/package/).
set(BT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wconversion
    -Wno-sign-conversion)
if(BT_WERROR)
  list(APPEND BT_WARNINGS -Werror)
endif()
# Sanitizer and fuzz build (preset `asan`, run by scripts/test-all.sh; see docs/testing.md):
# one tree holds the ASan + UBSan suite and the fuzz targets. Every report aborts.
if(BT_SANITIZE)
  target_compile_options(bt_options INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(bt_options INTERFACE -fsanitize=address,undefined)
endif()
if(BT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BT_FUZZ=ON needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Coverage feedback for the fuzzer in every library; the targets add -fsanitize=fuzzer.
  target_compile_options(bt_options INTERFACE -fsanitize=fuzzer-no-link)
endif()
target_compile_options(bt_options INTERFACE "$<BUILD_INTERFACE:${BT_WARNINGS}>")
target_include_directories(bt_options INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:include>)
# The source path is defined only where it is used (the program's scripts folder, the
# tests), so that the libraries compile to the same command line in any checkout.
target_compile_definitions(bt_options INTERFACE
  "$<BUILD_INTERFACE:BT_VERSION=\"${PROJECT_VERSION}\">")

# Dependency direction (arrows point down only):
#   engine -> beamtire, magicformula -> contact, terrain -> integrators
add_subdirectory(integrators)
add_subdirectory(terrain)
add_subdirectory(contact)
add_subdirectory(beamtire)
add_subdirectory(magicformula)
add_subdirectory(engine)
if(BT_BUILD_PYTHON)
  add_subdirectory(engine/python)    # the Python module `beamtire`
endif()
add_subdirectory(engine/package)     # `cmake --install`: beamtireConfig.cmake, headers, program

if(BT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(BT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
