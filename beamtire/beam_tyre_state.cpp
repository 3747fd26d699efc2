#include "beamtire/beam_tyre_state.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bt::beamtire {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}  // namespace

TyreLayout::TyreLayout(const BeamTyreParams& p) : n(static_cast<int>(p.element_count())) {
  const auto nc = static_cast<std::size_t>(p.n_circ);
  for (int d = 0; d < 3; ++d) {
    s[d] = direction(p.k, static_cast<Dir>(d));
    halo[d] = halo_columns(s[d], p.green_tol, p.n_circ);
  }
  cos0.resize(nc);
  sin0.resize(nc);
  for (std::size_t i = 0; i < nc; ++i) {
    const double a = kTwoPi * static_cast<double>(i) / p.n_circ;
    cos0[i] = std::cos(a);
    sin0[i] = std::sin(a);
  }
  zlat.resize(static_cast<std::size_t>(p.n_lat));
  for (int j = 0; j < p.n_lat; ++j)
    zlat[static_cast<std::size_t>(j)] = -0.5 * p.width_m + (j + 0.5) * p.h_lat_m();
}

ElementFields::ElementFields(std::size_t n) {
  for (int d = 0; d < 3; ++d) {
    u[d].assign(n, 0.0);
    f[d].assign(n, 0.0);
    u_commit[d].assign(n, 0.0);
  }
  bound.assign(n, 0.0);
  rhs_r.assign(n, 0.0);
  type_r.assign(n, NodeType::free);
  active_r.assign(n, 0);
  contact.assign(n, 0);
  type_t.assign(n, NodeType::free);
  value_t.assign(n, 0.0);
  rhs_t.assign(n, 0.0);
}

CandidateSet::CandidateSet(std::size_t n) {
  of.assign(n, -1);
  elem.reserve(n);
  t_m.reserve(n);
  normal_W.reserve(n);
  // Ray batch: an eighth of the net (the patch rarely exceeds it), 64 to 32768 rays.
  const std::size_t batch = std::clamp<std::size_t>(n / 8, 64, kRayBatch);
  rays.reserve(batch);
  hits.resize(batch);
  ray_e.reserve(batch);
  cols.reserve(batch);
  sector_stack.reserve(256);
}

SolveWindows::SolveWindows(const BeamTyreParams& p, const TyreLayout& lay)
    : k0_eff(lay.s[2].k_0), halo_eff(lay.halo[2]) {
  const auto nc = static_cast<std::size_t>(p.n_circ);
  for (int d = 0; d < 3; ++d) {
    stamp[d].assign(nc, 0u);
    now[d].reset(p.n_circ);
    old[d].reset(p.n_circ);
  }
  for (int d = 0; d < 2; ++d) tcommit_cols[d].reserve(nc);
  seeds.reserve(2 * nc);
  live_cols.reserve(nc);
}

}  // namespace bt::beamtire
