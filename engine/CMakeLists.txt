# engine/: scenario loading, the rig and run loop, outputs, tyre adapters and the
# `beamtire` program. Nothing depends on engine/ except the program and the tests.
add_library(bt_engine
  scenario_reader.cpp
  tyre_model.cpp
  cli_run.cpp
  cli_mf.cpp
  cli_plot.cpp
  python_scripts.cpp
  cli_mf_fit.cpp
  ground_factory.cpp
  soil_factory.cpp
  raster_keys.cpp
  tyre_factory.cpp
  friction_factory.cpp
  slip_sweep.cpp
  tyre_spring.cpp
  tyre_mf.cpp
  tyre_beam.cpp
  size_checks.cpp
  rig.cpp
  scenario.cpp
  simulation.cpp
  outputs.cpp
  vtk_writer.cpp
  vtk_series.cpp
  progress.cpp
  run.cpp
  default_scenario.cpp
  tree_format.cpp
  sweep_file.cpp
  sweep_case.cpp
  sweep_run.cpp
  cli_sweep.cpp
  interrupt.cpp
)
target_link_libraries(bt_engine PUBLIC bt_options bt_integrators bt_contact bt_terrain
                      bt_beamtire bt_magicformula bt_mf_fit tomlplusplus::tomlplusplus CLI11::CLI11
                      OpenMP::OpenMP_CXX)
# run.json is read back by `beamtire sweep --resume` and for its summary rows.
target_link_libraries(bt_engine PRIVATE nlohmann_json::nlohmann_json)

# `mpirun -n P beamtire sweep ...` (Open MPI); the sweep runs locally without it.
if(BEAMTIRE_MPI)
  target_sources(bt_engine PRIVATE sweep_mpi.cpp)
  target_link_libraries(bt_engine PUBLIC MPI::MPI_CXX)
  target_compile_definitions(bt_engine PUBLIC BT_HAVE_MPI=1)
endif()

# The Python helpers (`beamtire plot`, the mf-fit report) run with Debian's python3 (where
# python3-matplotlib installs) unless BEAMTIRE_PYTHON says otherwise.
find_program(BT_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(BT_PYTHON3 NAMES python3)
if(NOT BT_PYTHON3)
  set(BT_PYTHON3 python3)
endif()
set_source_files_properties(python_scripts.cpp PROPERTIES COMPILE_DEFINITIONS
  "BT_PYTHON3=\"${BT_PYTHON3}\";BT_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")

# The built-in default scenario is the text of examples/drop.toml, compiled in at build
# time; while that file does not exist, examples/spring_drop.toml stands in. Adding or
# editing either file re-runs CMake (the examples folder is a configure dependency).
set(BT_DEFAULT_SCENARIO ${PROJECT_SOURCE_DIR}/examples/drop.toml)
if(NOT EXISTS ${BT_DEFAULT_SCENARIO})
  set(BT_DEFAULT_SCENARIO ${PROJECT_SOURCE_DIR}/examples/spring_drop.toml)
endif()
file(READ ${BT_DEFAULT_SCENARIO} BT_DEFAULT_SCENARIO_TEXT)
file(RELATIVE_PATH BT_DEFAULT_SCENARIO_NAME ${PROJECT_SOURCE_DIR} ${BT_DEFAULT_SCENARIO})
configure_file(default_scenario_text.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/engine/default_scenario_text.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BT_DEFAULT_SCENARIO}
             ${PROJECT_SOURCE_DIR}/examples)
target_include_directories(bt_engine PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

add_executable(beamtire_cli main.cpp)
set_target_properties(beamtire_cli PROPERTIES OUTPUT_NAME beamtire
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(beamtire_cli PRIVATE bt_engine)
