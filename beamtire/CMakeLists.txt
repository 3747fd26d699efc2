# beamtire/: tread net, equilibrium solver, friction laws, per-element results.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)  # DCTs of the lateral modes
add_library(bt_beamtire STATIC
  beam_params.cpp
  lateral_modes.cpp
  tread_net.cpp
  tread_net_team.cpp
  tread_net_coloured.cpp
  parallel.cpp
  beam_tyre.cpp
  beam_tyre_state.cpp
  beam_tyre_candidates.cpp
  beam_tyre_tangential.cpp
  beam_tyre_jacobian.cpp
  beam_tyre_memory.cpp
  soil_contact.cpp
  soil_contact_span.cpp
  soil_patch_solve.cpp
  element_csv.cpp
  # friction laws
  friction_params.cpp
  friction_slip.cpp
  friction_patch.cpp
  friction_kinematic.cpp
  friction_stick_slip.cpp
)
target_link_libraries(bt_beamtire PUBLIC bt_options Eigen3::Eigen bt_contact bt_terrain
                      OpenMP::OpenMP_CXX PkgConfig::FFTW3)
