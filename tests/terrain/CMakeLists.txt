bt_add_test(test_terrain SOURCES test_height_grid.cpp test_grid_io.cpp test_soil.cpp LIBS bt_terrain)
