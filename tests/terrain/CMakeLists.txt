bt_add_test(terrain_test
  SOURCES height_grid_test.cpp grid_io_test.cpp soil_grid_test.cpp text_io_test.cpp
          memory_budget_test.cpp
  LIBS bt_terrain)
