# contact/: ground geometry and element-ground queries. The only folder that includes FCL.
add_library(bt_contact
  plane_ground.cpp
  display_mesh.cpp
  mesh_io.cpp
  heightfield_mesh.cpp
  heightfield_ground.cpp
  scene_build.cpp
  scene_ray.cpp
  scene_ground.cpp
)
target_link_libraries(bt_contact PUBLIC bt_options Eigen3::Eigen bt_terrain
                      PRIVATE fcl OpenMP::OpenMP_CXX)
