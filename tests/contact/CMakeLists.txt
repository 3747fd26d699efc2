bt_add_test(contact_test
  SOURCES mesh_io_test.cpp ray_cast_test.cpp heightfield_ground_test.cpp
          scene_ground_test.cpp scene_ground_threads_test.cpp
  LIBS bt_contact bt_terrain OpenMP::OpenMP_CXX)
# [ground] parsing and the drop on heightfield vs plane need the engine.
bt_add_test(ground_factory_test SOURCES ground_factory_test.cpp LIBS bt_engine bt_contact)
