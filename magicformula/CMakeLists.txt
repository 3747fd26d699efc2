# magicformula/: property-file readers, steady-state MF (stages over one state struct,
# one point or blocks of points), transient contact point, the MF tyre on a rig.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SLEEF REQUIRED IMPORTED_TARGET sleef)  # vector elementary functions
add_library(bt_magicformula STATIC
  mf_params.cpp
  mf_tir_reader.cpp
  pacejka2006_file.cpp
  mf_property_file.cpp
  mf_model.cpp
  mf_stages_slip.cpp
  mf_stages_moments.cpp
  mf_vertical.cpp
  mf_diagnose.cpp
  mf_input_grid.cpp
  mf_lane_math.cpp
  mf_lane_math_avx2.cpp
  transient.cpp
  mf_tyre.cpp
)
target_link_libraries(bt_magicformula PUBLIC bt_options Eigen3::Eigen bt_integrators bt_contact
                      bt_terrain
                      PRIVATE PkgConfig::SLEEF)
# The AVX2 elementary functions, called only where the CPU has AVX2 and FMA.
set_source_files_properties(mf_lane_math_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
# The evaluation never reads errno: let the compiler inline sqrt and friends.
target_compile_options(bt_magicformula PRIVATE -fno-math-errno)
# `beamtire mf-fit`: the coefficient fit (Ceres) and the .tir writer.
add_library(bt_mf_fit STATIC
  mf_fit.cpp
  mf_tir_writer.cpp
)
target_link_libraries(bt_mf_fit PUBLIC bt_magicformula Ceres::ceres)
