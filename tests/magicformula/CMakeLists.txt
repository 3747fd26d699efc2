# Steady-state Magic Formula and .tir reader (mf_*), transient model and thesis .tire
# file (transient_*, pacejka2006_file_*).
bt_add_test(mf_test
  SOURCES mf_tir_reader_test.cpp mf_model_test.cpp mf_reference_test.cpp mf_use_mode_test.cpp
          mf_batch_test.cpp mf_input_grid_test.cpp
  LIBS bt_magicformula)
# mf-fit at library level: Ceres fit of generated data, .tir writer round trip.
bt_add_test(mf_fit_test
  SOURCES mf_fit_test.cpp
  LIBS bt_mf_fit)
# Transient single contact point model and the thesis .tire reader (library level).
bt_add_test(mf_transient_test
  SOURCES transient_model_test.cpp pacejka2006_file_test.cpp
  LIBS bt_magicformula)
# The MF tyre on the rig (engine adapter engine/tyre_mf.h).
bt_add_test(mf_rig_test
  SOURCES transient_rig_test.cpp
  LIBS bt_engine)
# The CLI end to end: runs the beamtire program.
bt_add_test(mf_cli_test
  SOURCES mf_cli_test.cpp
  LIBS bt_magicformula)
add_dependencies(mf_cli_test beamtire_cli)
target_compile_definitions(mf_cli_test PRIVATE BT_BEAMTIRE_EXE="$<TARGET_FILE:beamtire_cli>")
# mf-fit end to end (the program): column maps, bad rows, report, refusals.
bt_add_test(mf_fit_cli_test
  SOURCES mf_fit_cli_test.cpp
  LIBS bt_magicformula)
add_dependencies(mf_fit_cli_test beamtire_cli)
target_compile_definitions(mf_fit_cli_test PRIVATE BT_BEAMTIRE_EXE="$<TARGET_FILE:beamtire_cli>")
