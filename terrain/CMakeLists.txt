# terrain/: heightfield grids and deformable soil (no FCL here; GDAL only here).
add_library(bt_terrain
  height_grid.cpp
  text_io.cpp
  grid_io.cpp
  raster_io.cpp
  soil_params.cpp
  soil_presets.cpp
  soil_grid.cpp
  soil_bulldozing.cpp
  memory_budget.cpp
)
target_link_libraries(bt_terrain PUBLIC bt_options Eigen3::Eigen)
# GDAL reads and writes the rasters (raster_io.cpp); its headers stay out of ours.
target_link_libraries(bt_terrain PRIVATE GDAL::GDAL)
