
bt_add_test(engine_test
  SOURCES scenario_reader_test.cpp spring_tyre_test.cpp rig_test.cpp rig_table_test.cpp run_test.cpp
          tree_format_test.cpp
  LIBS bt_engine nlohmann_json::nlohmann_json)

# End to end through the program itself.
bt_add_test(engine_cli_test
  SOURCES cli_test.cpp
  LIBS bt_engine)
target_compile_definitions(engine_cli_test PRIVATE
  BEAMTIRE_EXE="$<TARGET_FILE:beamtire_cli>")
add_dependencies(engine_cli_test beamtire_cli)

# Deformable soil scenarios through the engine.
bt_add_test(engine_soil_test
  SOURCES soil_scenario_test.cpp
  LIBS bt_engine)

# `beamtire sweep` end to end, with mpirun when the MPI form is built.
bt_add_test(engine_sweep_test
  SOURCES sweep_test.cpp
  LIBS bt_engine)
target_compile_definitions(engine_sweep_test PRIVATE
  BEAMTIRE_EXE="$<TARGET_FILE:beamtire_cli>")
if(BEAMTIRE_MPI)
  target_compile_definitions(engine_sweep_test PRIVATE BT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
add_dependencies(engine_sweep_test beamtire_cli)
