# A project of its own that uses an installed beamtire:
#   cmake --install build --prefix $HOME/beamtire
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=$HOME/beamtire
#   cmake --build consumer-build
#   consumer-build/wheel_on_rig examples/drop_damped.toml examples/tir/MagicFormula61_Parameters.tir
cmake_minimum_required(VERSION 3.20)
project(beamtire_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(beamtire 0.1 REQUIRED)

add_executable(wheel_on_rig wheel_on_rig.cpp)
target_link_libraries(wheel_on_rig PRIVATE beamtire::engine)
