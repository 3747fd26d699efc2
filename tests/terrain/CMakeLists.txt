# raster_io_test writes and reads rasters with GDAL itself (tests/gdal_test_support.h).
bt_add_test(terrain_test
  SOURCES height_grid_test.cpp grid_io_test.cpp soil_grid_test.cpp text_io_test.cpp
          raster_io_test.cpp memory_budget_test.cpp
  LIBS bt_terrain GDAL::GDAL)
