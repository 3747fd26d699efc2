bt_add_test(beamtire_tests
  SOURCES tread_net_test.cpp lateral_modes_test.cpp beam_tyre_test.cpp element_csv_test.cpp
          drop_test.cpp evaluation_reuse_test.cpp
  LIBS bt_beamtire bt_contact bt_integrators)

# Friction laws.
bt_add_test(beamtire_friction_tests
  SOURCES friction_law_test.cpp
  LIBS bt_beamtire bt_contact)
# The thesis pull / spin-up scenarios with the friction laws, through the engine.
bt_add_test(beamtire_friction_scenario_tests
  SOURCES friction_scenario_test.cpp
  LIBS bt_engine)

# The beam tyre's example scenarios through the engine.
bt_add_test(beamtire_scenario_tests
  SOURCES beam_scenario_test.cpp
  LIBS bt_engine)

# The beam tyre on deformable soil, and its soil stages on 1, 2 and 4 threads.
bt_add_test(beamtire_soil_tests
  SOURCES soil_contact_test.cpp soil_footprint_test.cpp soil_patch_solve_test.cpp
          soil_parallel_test.cpp
  LIBS bt_beamtire bt_contact bt_terrain)

# The parallel path: 1, 2 and 4 threads bit-identical on a 69k-element net with every
# stage's region checked to run, tyres inside an outer team as one after another, parallel
# vs serial net solve at the same equilibrium.
bt_add_test(beamtire_parallel_tests
  SOURCES parallel_test.cpp
  LIBS bt_beamtire bt_contact)
