bt_add_test(engine_test
  SOURCES scenario_reader_test.cpp tyre_spring_test.cpp rig_test.cpp run_test.cpp
          tree_format_test.cpp
  LIBS bt_engine nlohmann_json::nlohmann_json)

# End to end through the program itself.
bt_add_test(engine_cli_test RUNS_PROGRAM
  SOURCES cli_run_test.cpp
  LIBS bt_engine)

# GeoTIFF terrain through the program, against the same grids as ESRI ASCII (the test
# writes and reads the rasters with GDAL itself).
bt_add_test(engine_geotiff_test RUNS_PROGRAM
  SOURCES geotiff_scenario_test.cpp
  LIBS bt_engine GDAL::GDAL)

# Sizes refused before anything is allocated (children under ulimit -v).
bt_add_test(engine_memory_budget_test RUNS_PROGRAM
  SOURCES memory_budget_test.cpp
  LIBS bt_engine)

# Deformable soil scenarios through the engine.
bt_add_test(engine_soil_test
  SOURCES soil_factory_test.cpp
  LIBS bt_engine)

# `beamtire sweep` end to end, with mpirun when the MPI form is built.
bt_add_test(engine_sweep_test RUNS_PROGRAM
  SOURCES sweep_run_test.cpp
  LIBS bt_engine)
if(BEAMTIRE_MPI)
  target_compile_definitions(engine_sweep_test PRIVATE BT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

# What users get in OUT/: element forces against the hub, VTK.
bt_add_test(engine_output_test
  SOURCES outputs_test.cpp vtk_writer_test.cpp
  LIBS bt_engine)

# VTK files read back by VTK's own XML readers (python3-vtk9). Debian's interpreter
# first: the packages live there, a python3 earlier on PATH (pyenv, venv) may lack them.
find_program(BT_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(BT_PYTHON3 NAMES python3)
add_test(NAME engine_vtk_readback
         COMMAND ${BT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/vtk_series_test.py
                 $<TARGET_FILE:beamtire_cli> ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:engine_output_test>)
# `beamtire plot` on real example outputs (python3-matplotlib).
add_test(NAME engine_plot
         COMMAND ${BT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cli_plot_test.py
                 $<TARGET_FILE:beamtire_cli> ${PROJECT_SOURCE_DIR})
