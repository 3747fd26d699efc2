# magicformula/: .tir reader, steady-state MF, transient contact point.
add_library(bt_magicformula STATIC
  mf_params.cpp
  mf_tir_reader.cpp
  mf_model.cpp
  transient.cpp
  tire_file.cpp
)
target_link_libraries(bt_magicformula PUBLIC bt_options Eigen3::Eigen bt_integrators bt_terrain)
# The evaluation never reads errno: let the compiler inline sqrt and friends.
target_compile_options(bt_magicformula PRIVATE -fno-math-errno)
# `beamtire mf-fit`: the coefficient fit (Ceres) and the .tir writer.
add_library(bt_mf_fit STATIC
  mf_fit.cpp
  mf_tir_writer.cpp
)
target_link_libraries(bt_mf_fit PUBLIC bt_magicformula Ceres::ceres)
