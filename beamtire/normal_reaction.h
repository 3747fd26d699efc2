// The normal reaction of a contact element on rigid ground (docs/beam-tyre.md): the radial
// solve gives the element's radial force f_r <= 0 along its ray e_r; a frictionless ground
// pushes along its normal n, so the reaction is N n with N = -f_r / |n . e_r| (its radial
// component balances the net).
#pragma once

#include <algorithm>
#include <cmath>

namespace bt::beamtire {

// Floor of |n . e_r|: a ray meeting the surface at more than about 78 degrees from its
// normal (grazing) is taken as meeting it at that angle, so that N stays bounded.
inline constexpr double kGrazingCosFloor = 0.2;

// |n . e_r| with the grazing floor applied.
inline double ray_normal_cos(double n_dot_er) {
  return std::max(kGrazingCosFloor, std::abs(n_dot_er));
}

// N >= 0 (N) from the element's radial force f_r (N, <= 0 in contact) and n . e_r.
inline double normal_reaction(double f_r_N, double n_dot_er) {
  return -f_r_N / ray_normal_cos(n_dot_er);
}

}  // namespace bt::beamtire
