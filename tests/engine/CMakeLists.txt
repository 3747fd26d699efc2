find_package(nlohmann_json 3 REQUIRED)  # reads run.json back in the round-trip test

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

# What users get in OUT/: element forces against the hub, VTK, plots (issue 11).
bt_add_test(engine_output_test
  SOURCES output_force_sum_test.cpp
  LIBS bt_engine)
