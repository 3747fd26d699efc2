#include "beamtire/beam_tyre_tangential.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "beamtire/parallel.h"

namespace bt::beamtire {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}  // namespace

BeamTyre::Tangential::Tangential(BeamTyre& t) : t_(t) {
  const auto n = static_cast<std::size_t>(t.lay_.n);
  elems_.reserve(n);
  for (auto& v : force_) v.reserve(n);
  for (auto& v : disp_) v.reserve(n);
}

void BeamTyre::Tangential::describe(long k, const RimPose& pose, ContactSums& chunk) {
  const auto kk = static_cast<std::size_t>(k);
  const int e = t_.last_.contact_list[kk];
  const auto ee = static_cast<std::size_t>(e);
  const Eigen::Vector3d y_C = pose.R_WC.col(1);
  const int nl = t_.p_.n_lat;
  ContactElement& c = elems_[kk];
  c.element = e;
  c.i = e / nl;
  c.j = e - c.i * nl;
  c.normal_N = t_.cf_.normal_N[kk];
  c.psi_rad = kTwoPi * c.i / t_.p_.n_circ + pose.phi_rad;
  c.e_r_W = t_.cf_.e_r[kk];
  c.e_theta_W = t_.cf_.e_theta[kk];
  c.e_z_W = y_C;
  const double r = t_.p_.r_ref_m + t_.el_.u[2][ee];
  const Eigen::Vector3d arm = t_.lay_.zlat[static_cast<std::size_t>(c.j)] * y_C + r * c.e_r_W;
  c.p_W = pose.p_W + arm;
  c.normal_W = t_.cand_.normal_W[static_cast<std::size_t>(t_.cand_.of[ee])];
  c.v_W = pose.v_W + pose.omega_radps * y_C.cross(arm);
  c.shear_limit_N = -1.0;
  c.shear_dlimit_dN = c.shear_dlimit_dj = c.normal_k_Npm = 0.0;
  c.dN_dq.setZero();
  c.du_r_dq.setZero();
  c.dN_dv.setZero();
  if (t_.soil_) soil_terms(e, c);
  chunk.n_W += c.normal_N * c.normal_W;
  chunk.p_W += c.normal_N * c.p_W;
  chunk.w_N += c.normal_N;
}

void BeamTyre::Tangential::prepare(const RimPose& pose, double dt_s) {
  pose_ = &pose;
  dt_ = dt_s;
  const std::vector<int>& list = t_.last_.contact_list;
  const long n = static_cast<long>(list.size());
  const auto nn = static_cast<std::size_t>(n);
  const bool resized = list_.size() != nn;
  elems_.resize(nn);
  list_.resize(nn);
  for (int d = 0; d < 2; ++d) {
    force_[d].resize(nn);
    disp_[d].resize(nn);
    solved_[d] = false;
    same_[d] = last_U_[d] != 0.0 && last_set_[d].size() == nn;
  }
  // Independent per element: each thread describes its chunks of the contact set (the
  // split of every later contact-set stage), sums them per chunk as patch_frame does,
  // compares the list with the last one and with the directions' last sets, and zeroes
  // the results. Each element is written in place (no temporary copy).
  const long chunks = (n + parallel::kSumChunk - 1) / parallel::kSumChunk;
  par_ = parallel::use_team(t_.big(), chunks);
  chunk_sums_.assign(static_cast<std::size_t>(chunks), ContactSums{});
  changed_.assign(static_cast<std::size_t>(par_ ? parallel::team_threads() : 1), 0);
  parallel::team(par_, parallel::Region::friction, [&](const parallel::Team& tm) {
    std::uint8_t changed = 0;  // bit 0: the list; bit 1 + d: not last_set_[d]
    for (long q = tm.lo(chunks); q < tm.hi(chunks); ++q) {
      ContactSums& sq = chunk_sums_[static_cast<std::size_t>(q)];
      const long k1 = std::min<long>(n, (q + 1) * parallel::kSumChunk);
      for (long k = q * parallel::kSumChunk; k < k1; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        describe(k, pose, sq);
        const int e = list[kk];
        if (list_[kk] != e) {
          changed |= 1;
          list_[kk] = e;
        }
        for (int d = 0; d < 2; ++d) {
          if (same_[d] && last_set_[d][kk] != e) changed |= static_cast<std::uint8_t>(2 << d);
          force_[d][kk] = disp_[d][kk] = 0.0;
        }
      }
    }
    changed_[static_cast<std::size_t>(tm.id)] = changed;
  });
  std::uint8_t changed = resized ? 1 : 0;
  for (std::uint8_t c : changed_) changed |= c;
  if (changed & 1) ++set_;
  for (int d = 0; d < 2; ++d)
    if (changed & (2 << d)) same_[d] = false;
  sums_ = ContactSums{};
  for (const ContactSums& sq : chunk_sums_) {
    sums_.n_W += sq.n_W;
    sums_.p_W += sq.p_W;
    sums_.w_N += sq.w_N;
  }
}

void BeamTyre::Tangential::soil_terms(int e, ContactElement& c) const {
  const SoilContact::ElementState& st = t_.soil_state_[static_cast<std::size_t>(e)];
  c.shear_limit_N = st.shear_limit_N;
  c.shear_dlimit_dN = st.shear_dlimit_dN;
  c.shear_dlimit_dj = st.shear_dlimit_dj;
  const double erz = t_.soil_->e_rz(e);
  const double ks = erz * t_.soil_->dH_du(e) * st.dN_ds_self, k0 = t_.win_.k0_eff;
  c.normal_k_Npm = ks > 0.0 ? k0 * ks / (k0 + ks) : 0.0;
}

void BeamTyre::Tangential::set_up(const TangentialMode* mode, const double* value, bool seeds,
                                  bool conditions) {
  BeamTyre& t = t_;
  const long n = static_cast<long>(elems_.size());
  if (seeds) t.win_.seeds.resize(static_cast<std::size_t>(n));
  NodeType* const type = t.el_.type_t.data();
  double* const val = t.el_.value_t.data();
  double* const rhs = t.el_.rhs_t.data();
  // The conditions do not touch the u and f that clear_stale resets.
  parallel::for_each_chunked(n, par_, parallel::Region::tangential, [&](long kl) {
    const auto k = static_cast<std::size_t>(kl);
    if (seeds) t.win_.seeds[k] = elems_[k].i;
    if (!conditions) return;
    const auto e = static_cast<std::size_t>(elems_[k].element);
    if (mode[k] == TangentialMode::displacement) {
      type[e] = NodeType::fixed;
      val[e] = value[k];
    } else {
      rhs[e] = value[k];
    }
  });
}

void BeamTyre::Tangential::read_back(int d, const TangentialMode* mode, const double* value,
                                     double* force_out, double* disp_out, bool keep_set) {
  BeamTyre& t = t_;
  const long n = static_cast<long>(elems_.size());
  if (keep_set) last_set_[d].resize(static_cast<std::size_t>(n));
  NodeType* const type = t.el_.type_t.data();
  double* const val = t.el_.value_t.data();
  double* const rhs = t.el_.rhs_t.data();
  double* const u = t.el_.u[d].data();
  double* const f = t.el_.f[d].data();
  parallel::for_each_chunked(n, par_, parallel::Region::tangential, [&](long kl) {
    const auto k = static_cast<std::size_t>(kl);
    const auto e = static_cast<std::size_t>(elems_[k].element);
    if (mode[k] == TangentialMode::force) f[e] = value[k];
    force_[d][k] = f[e];
    disp_[d][k] = u[e];
    if (force_out) force_out[k] = force_[d][k];
    if (disp_out) disp_out[k] = disp_[d][k];
    type[e] = NodeType::free;
    val[e] = 0.0;
    rhs[e] = 0.0;
    if (keep_set) last_set_[d][k] = elems_[k].element;
  });
}

void BeamTyre::Tangential::solve(Dir dir, const TangentialMode* mode, const double* value,
                                 double* force_out, double* disp_out) {
  const StageTimes::Clock::time_point t0 = StageTimes::Clock::now();
  const int d = static_cast<int>(dir);
  BeamTyre& t = t_;
  // One displacement U prescribed on the whole contact set: the net is linear, so
  // the solution is U times the set's unit response. While the set (and so the
  // window) is the one of the last solve of this direction, the last solution
  // scaled by U / U_last is that solution (to the solver tolerance times the ratio,
  // kept small): no sweeps. This is the kinematic law's case within a step's Newton
  // iterations and between steps until the patch moves by a column.
  const double U = uniform_displacement(mode, value);
  ++t.last_.res.tangential_solves;
  SolveStats st;
  const bool reuse = U != 0.0 && last_U_[d] != 0.0 && std::abs(U) <= 10.0 * std::abs(last_U_[d]) &&
                     std::abs(last_U_[d]) > 1e4 * t.p_.solve_tol_m && same_[d];
  // The window depends only on the contact set's columns and the direction's halo: the
  // one built for this set is kept (a direction left unsolved clears it, forget()).
  const bool kept = t.p_.keep_windows && window_set_[d] == set_;
  // A scaled solve needs no node conditions; a kept window no seeds.
  if (!reuse || !kept) set_up(mode, value, !kept, !reuse);
  if (kept) {
    ++t.last_.res.windows_kept;
  } else {
    t.win_.old[d] = t.win_.now[d];
    t.win_.now[d].build(t.win_.seeds, t.lay_.halo[d]);
    t.clear_stale(t.win_.old[d], t.win_.now[d], d);
    window_set_[d] = set_;
  }
  if (reuse) {
    scale_last_solution(d, U / last_U_[d], U, force_out, disp_out);
    st.converged = true;
    ++t.last_.res.tangential_reused;
  } else {
    NodeSpec spec{t.el_.type_t.data(), t.el_.value_t.data(), t.el_.rhs_t.data(), nullptr};
    st = t.net_.solve(t.lay_.s[d], t.win_.now[d], spec, t.el_.u[d].data(), t.el_.f[d].data(),
                      t.p_.solve_tol_m, t.p_.max_sweeps);
  }
  t.last_.res.clean_skipped += st.skipped;
  const bool keep_U = st.converged && U != 0.0 && std::abs(U) > 1e4 * t.p_.solve_tol_m;
  last_U_[d] = keep_U ? U : 0.0;
  if (!st.converged) {
    std::ostringstream m;
    m << "beam tyre: tangential solve (" << (d == 0 ? "theta" : "z") << ") did not converge in "
      << st.sweeps << " sweeps (last change " << st.last_change_m << " m)";
    throw std::runtime_error(m.str());
  }
  if (!reuse) {
    read_back(d, mode, value, force_out, disp_out, keep_U);
    if (keep_U) same_[d] = true;
  }
  solved_[d] = true;
  t.stages_[Stage::tangential] +=
      std::chrono::duration<double>(StageTimes::Clock::now() - t0).count();
}

double BeamTyre::Tangential::uniform_displacement(const TangentialMode* mode,
                                                  const double* value) const {
  const std::size_t n = elems_.size();
  if (n == 0) return 0.0;
  for (std::size_t k = 0; k < n; ++k)
    if (mode[k] != TangentialMode::displacement || value[k] != value[0]) return 0.0;
  return value[0];
}

void BeamTyre::Tangential::scale_last_solution(int d, double c, double U, double* force_out,
                                               double* disp_out) {
  BeamTyre& t = t_;
  const int nlat = t.p_.n_lat;
  const ColumnWindow& w = t.win_.now[d];
  const long cols = w.columns(), n = static_cast<long>(elems_.size());
  double* const u = t.el_.u[d].data();
  double* const f = t.el_.f[d].data();
  // The contact element k: exact U, and its results read back.
  auto element = [&](long kl) {
    const auto k = static_cast<std::size_t>(kl);
    const auto e = static_cast<std::size_t>(elems_[k].element);
    u[e] = U;
    force_[d][k] = f[e];
    disp_[d][k] = U;
    if (force_out) force_out[k] = f[e];
    if (disp_out) disp_out[k] = U;
  };
  // Per column independent: the window's columns split over a team on large nets, then
  // (after a barrier) each thread's chunks of the contact set.
  const bool par = par_ || parallel::use_team(t.big(), cols / kScaleColumnBlock);
  if (!par) {
    // Serially: the window's contiguous ranges of elements, the same products.
    w.for_each_range([&](int i0, int count) {
      const auto e0 = static_cast<std::size_t>(i0) * static_cast<std::size_t>(nlat);
      const auto e1 = e0 + static_cast<std::size_t>(count) * static_cast<std::size_t>(nlat);
      for (std::size_t e = e0; e < e1; ++e) {
        u[e] *= c;
        f[e] *= c;
      }
    });
    for (long k = 0; k < n; ++k) element(k);
    return;
  }
  parallel::team(par, parallel::Region::tangential, [&](const parallel::Team& tm) {
    w.for_columns(tm.lo(cols), tm.hi(cols), [&](int i) {
      const auto base = static_cast<std::size_t>(i) * static_cast<std::size_t>(nlat);
      for (std::size_t j = 0; j < static_cast<std::size_t>(nlat); ++j) {
        u[base + j] *= c;
        f[base + j] *= c;
      }
    });
    tm.barrier();
    const long k1 = tm.chunk_hi(n, parallel::kSumChunk);
    for (long k = tm.chunk_lo(n, parallel::kSumChunk); k < k1; ++k) element(k);
  });
}

}  // namespace bt::beamtire
