#include "beamtire/beam_tyre_tangential.h"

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

void BeamTyre::Tangential::prepare(const RimPose& pose, double dt_s) {
  pose_ = &pose;
  dt_ = dt_s;
  const Eigen::Vector3d y_C = pose.R_WC.col(1);
  const long n = static_cast<long>(t_.last_.contact_list.size());
  elems_.resize(static_cast<std::size_t>(n));
  // Independent per element: parallel in blocks of a sum chunk. Each element is written
  // in place (no temporary copy), from invariants read once.
  const int nl = t_.p_.n_lat;
  const int nc = t_.p_.n_circ;
  const double r_ref = t_.p_.r_ref_m;
  const long blocks = (n + parallel::kSumChunk - 1) / parallel::kSumChunk;
  parallel::for_each(
      n, parallel::use_team(t_.big(), blocks), parallel::Region::friction, [&](long k) {
        const auto kk = static_cast<std::size_t>(k);
        const int e = t_.last_.contact_list[kk];
        const auto ee = static_cast<std::size_t>(e);
        ContactElement& c = elems_[kk];
        c.element = e;
        c.i = e / nl;
        c.j = e - c.i * nl;
        c.normal_N = t_.cf_.normal_N[kk];
        c.psi_rad = kTwoPi * c.i / nc + pose.phi_rad;
        c.e_r_W = t_.cf_.e_r[kk];
        c.e_theta_W = t_.cf_.e_theta[kk];
        c.e_z_W = y_C;
        const double r = r_ref + t_.el_.u[2][ee];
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
      });
  for (int d = 0; d < 2; ++d) {
    force_[d].assign(elems_.size(), 0.0);
    disp_[d].assign(elems_.size(), 0.0);
    solved_[d] = false;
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

void BeamTyre::Tangential::solve(Dir dir, const TangentialMode* mode, const double* value,
                                 double* force_out, double* disp_out) {
  const StageTimes::Clock::time_point t0 = StageTimes::Clock::now();
  const int d = static_cast<int>(dir);
  BeamTyre& t = t_;
  // The per-element loops write distinct elements: in blocks over a team on large nets.
  const std::size_t n = elems_.size();
  const long blocks = (static_cast<long>(n) + parallel::kSumChunk - 1) / parallel::kSumChunk;
  const bool par = parallel::use_team(t.big(), blocks);
  t.win_.seeds.resize(n);
  auto& type = t.el_.type_t;
  auto& val = t.el_.value_t;
  auto& rhs = t.el_.rhs_t;
  // The window's seeds and the node conditions in one pass (the conditions do not touch
  // the u and f that clear_stale resets).
  parallel::for_each(static_cast<long>(n), par, parallel::Region::friction, [&](long kl) {
    const auto k = static_cast<std::size_t>(kl);
    t.win_.seeds[k] = elems_[k].i;
    const auto e = static_cast<std::size_t>(elems_[k].element);
    if (mode[k] == TangentialMode::displacement) {
      type[e] = NodeType::fixed;
      val[e] = value[k];
    } else {
      rhs[e] = value[k];
    }
  });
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
                     std::abs(last_U_[d]) > 1e4 * t.p_.solve_tol_m &&
                     last_set_[d] == t.last_.contact_list;
  // Scaling: the window is the one built for that set (its columns are the seeds), kept
  // since (a solve on another set, or none, clears last_U_).
  if (reuse && t.p_.keep_windows) {
    ++t.last_.res.windows_kept;
  } else {
    t.win_.old[d] = t.win_.now[d];
    t.win_.now[d].build(t.win_.seeds, t.lay_.halo[d]);
    t.clear_stale(t.win_.old[d], t.win_.now[d], d);
  }
  NodeSpec spec{type.data(), val.data(), rhs.data(), nullptr};
  if (reuse) {
    scale_last_solution(d, U / last_U_[d], U);
    st.converged = true;
    ++t.last_.res.tangential_reused;
  } else {
    st = t.net_.solve(t.lay_.s[d], t.win_.now[d], spec, t.el_.u[d].data(), t.el_.f[d].data(),
                      t.p_.solve_tol_m, t.p_.max_sweeps);
  }
  if (st.converged && U != 0.0 && std::abs(U) > 1e4 * t.p_.solve_tol_m) {
    last_U_[d] = U;
    if (!reuse) last_set_[d] = t.last_.contact_list;
  } else {
    last_U_[d] = 0.0;
  }
  if (!st.converged) {
    std::ostringstream m;
    m << "beam tyre: tangential solve (" << (d == 0 ? "theta" : "z") << ") did not converge in "
      << st.sweeps << " sweeps (last change " << st.last_change_m << " m)";
    throw std::runtime_error(m.str());
  }
  parallel::for_each(static_cast<long>(n), par, parallel::Region::friction, [&](long kl) {
    const auto k = static_cast<std::size_t>(kl);
    const auto e = static_cast<std::size_t>(elems_[k].element);
    if (mode[k] == TangentialMode::force) t.el_.f[d][e] = value[k];
    force_[d][k] = t.el_.f[d][e];
    disp_[d][k] = t.el_.u[d][e];
    if (force_out) force_out[k] = force_[d][k];
    if (disp_out) disp_out[k] = disp_[d][k];
    type[e] = NodeType::free;
    val[e] = 0.0;
    rhs[e] = 0.0;
  });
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

void BeamTyre::Tangential::scale_last_solution(int d, double c, double U) {
  BeamTyre& t = t_;
  const int nlat = t.p_.n_lat;
  const ColumnWindow& w = t.win_.now[d];
  const long cols = w.columns(), n = static_cast<long>(elems_.size());
  // Per column independent: the window's columns split over a team on large nets, then
  // (after a barrier) the contact set.
  const bool par = parallel::use_team(t.big(), cols / kScaleColumnBlock);
  if (!par) {
    // Serially: the window's contiguous ranges of elements, the same products.
    double* const u = t.el_.u[d].data();
    double* const f = t.el_.f[d].data();
    w.for_each_range([&](int i0, int count) {
      const auto e0 = static_cast<std::size_t>(i0) * static_cast<std::size_t>(nlat);
      const auto e1 = e0 + static_cast<std::size_t>(count) * static_cast<std::size_t>(nlat);
      for (std::size_t e = e0; e < e1; ++e) {
        u[e] *= c;
        f[e] *= c;
      }
    });
    for (const ContactElement& ce : elems_) u[static_cast<std::size_t>(ce.element)] = U;
    return;
  }
  parallel::team(par, parallel::Region::net_solve, [&](const parallel::Team& tm) {
    w.for_columns(tm.lo(cols), tm.hi(cols), [&](int i) {
      const auto base = static_cast<std::size_t>(i) * static_cast<std::size_t>(nlat);
      for (std::size_t j = 0; j < static_cast<std::size_t>(nlat); ++j) {
        t.el_.u[d][base + j] *= c;
        t.el_.f[d][base + j] *= c;
      }
    });
    tm.barrier();
    // Exact on the contact set itself.
    for (long k = tm.lo(n); k < tm.hi(n); ++k)
      t.el_.u[d][static_cast<std::size_t>(elems_[static_cast<std::size_t>(k)].element)] = U;
  });
}

}  // namespace bt::beamtire
