#include "beamtire/friction_kinematic.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "beamtire/parallel.h"

namespace bt::beamtire {

KinematicLaw::KinematicLaw(const FrictionParams& p, const BeamTyreParams& tyre, bool coulomb_cap)
    : p_(p),
      r_ref_m_(tyre.r_ref_m),
      k_r_axial_(tyre.k.r_axial_Npm),
      s_tol_m_(tyre.solve_tol_m),
      cap_(coulomb_cap),
      big_(tyre.element_count() >= tyre.parallel_min_elements),
      response_(tyre),
      w_(static_cast<std::size_t>(tyre.element_count())) {
  validate(p);
}

void KinematicLaw::solve_dir(TangentialSolve& s, int d) {
  s.solve(static_cast<Dir>(d), w_.mode[d].data(), w_.value[d].data(), w_.force[d].data(), nullptr);
  ++solves_;
}

int KinematicLaw::cap_pass(const TangentialSolve& s, double dth, double dz) {
  const int n = s.count();
  const long blocks = (n + parallel::kSumChunk - 1) / parallel::kSumChunk;
  const bool par = parallel::use_team(big_, blocks);
  added_.assign(static_cast<std::size_t>(par ? parallel::team_threads() : 1), 0);
  // Each element's test reads only its own forces: the threads' chunks of the contact
  // set, the counts summed after the team.
  parallel::team(par, parallel::Region::friction, [&](const parallel::Team& t) {
    int added = 0;
    const long k1 = t.chunk_hi(n, parallel::kSumChunk);
    for (long k = t.chunk_lo(n, parallel::kSumChunk); k < k1; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      if (!w_.stuck[kk]) continue;
      const ContactElement& ce = s.element(static_cast<int>(k));
      const double cap = ce.on_soil() ? ce.shear_limit_N : p_.mu * ce.normal_N;
      if (std::hypot(w_.force[0][kk], w_.force[1][kk]) <= (1.0 + p_.cap_rel_tol) * cap) continue;
      w_.stuck[kk] = 0;
      w_.sliding[kk] = 1;
      w_.dir[0][kk] = dth;
      w_.dir[1][kk] = dz;
      for (int d = 0; d < 2; ++d) {
        w_.mode[d][kk] = TangentialMode::force;
        w_.value[d][kk] = cap * w_.dir[d][kk];
      }
      ++added;
    }
    added_[static_cast<std::size_t>(t.id)] = added;
  });
  int added = 0;
  for (int a : added_) added += a;
  return added;
}

void KinematicLaw::apply(TangentialSolve& s) {
  const int n = s.count();
  n_sliding_ = 0;
  solves_ = 0;
  U_[0] = U_[1] = 0.0;
  active_[0] = active_[1] = false;
  exact_[0] = exact_[1] = false;
  if (n == 0) {
    slip_ = WheelSlip{};
    return;
  }
  const auto nn = static_cast<std::size_t>(n);
  const PatchFrame f = patch_frame(s, big_);
  const double r = p_.radius == RollingRadius::fixed
                       ? p_.rolling_radius_m
                       : std::max(f.loaded_radius_m, 1e-3 * s.r_ref_m());
  slip_ = wheel_slip(s.hub_v_W(), s.omega_radps(), f.y_C, f.n_W, r, p_.slip_reg_speed_mps);
  const double scale = -r_ref_m_ * p_.kappa_c * p_.mu;
  U_[0] = scale * slip_.kappa;
  U_[1] = p_.lateral ? scale * slip_.sy : 0.0;

  for (int d = 0; d < 2; ++d) {
    std::fill_n(w_.force[d].begin(), nn, 0.0);
    if (U_[d] == 0.0) continue;  // zero displacement: zero force, nothing to solve
    active_[d] = true;
    std::fill_n(w_.mode[d].begin(), nn, TangentialMode::displacement);
    std::fill_n(w_.value[d].begin(), nn, U_[d]);
    solve_dir(s, d);
  }
  std::fill_n(w_.stuck.begin(), nn, 1);
  std::fill_n(w_.sliding.begin(), nn, 0);

  // On soil every law is capped by the Janosi-Hanamoto strength (ContactElement).
  const bool soil = s.element(0).on_soil();
  if ((cap_ || soil) && (active_[0] || active_[1])) {
    const double un = std::hypot(U_[0], U_[1]);
    const double dth = U_[0] / un, dz = U_[1] / un;
    for (;;) {
      const int added = cap_pass(s, dth, dz);
      if (added == 0) break;
      n_sliding_ += added;
      for (int d = 0; d < 2; ++d)
        if (active_[d]) solve_dir(s, d);
    }
  }

  // dF_k/dU per direction: exact (F/U, the net is linear, taken in add_jacobian from the
  // forces) while every element sticks and U is well above the solver tolerance (F/U
  // amplifies its error), otherwise the uniform-response estimate on the stuck set.
  double* estimate[2] = {nullptr, nullptr};
  double* transmit[2] = {nullptr, nullptr};
  for (int d = 0; d < 2; ++d) {
    exact_[d] = active_[d] && n_sliding_ == 0 && std::abs(U_[d]) > 1e4 * s_tol_m_;
    if (!exact_[d]) {
      estimate[d] = w_.resp[d].data();
      transmit[d] = w_.transmit[d].data();
    }
  }
  // Both directions' estimates in one pass over the contact set.
  if (estimate[0] || estimate[1]) response_.compute_both(s, w_.stuck.data(), estimate, transmit);
}

void KinematicLaw::add_jacobian(const TangentialSolve& s, Eigen::Matrix4d& dQ_dq,
                                Eigen::Matrix4d& dQ_dv) const {
  const int n = s.count();
  if (n == 0) return;
  // Forces of stuck elements: F_k = resp_k U along e_theta / e_z, U = scale * slip(v, omega, r).
  Eigen::Vector3d G[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  double GT = 0.0;  // spin torque per unit U_theta
  for (int k = 0; k < n; ++k) {
    const ContactElement& c = s.element(k);
    const auto kk = static_cast<std::size_t>(k);
    const double r0 = exact_[0] ? w_.force[0][kk] / U_[0] : w_.resp[0][kk];
    const double r1 = exact_[1] ? w_.force[1][kk] / U_[1] : w_.resp[1][kk];
    G[0] += r0 * c.e_theta_W;
    G[1] += r1 * c.e_z_W;
    GT += r0 * lever_m(s, c);
  }
  const double scale = -r_ref_m_ * p_.kappa_c * p_.mu;
  const Eigen::Vector3d dU0_dv = scale * slip_.dkappa_dv;
  const double dU0_dw = scale * slip_.dkappa_domega, dU0_dr = scale * slip_.dkappa_dr;
  const double lat = p_.lateral ? scale : 0.0;
  const Eigen::Vector3d dU1_dv = lat * slip_.dsy_dv;
  const double dU1_dw = lat * slip_.dsy_domega, dU1_dr = lat * slip_.dsy_dr;

  dQ_dv.block<3, 3>(0, 0) += G[0] * dU0_dv.transpose() + G[1] * dU1_dv.transpose();
  dQ_dv.block<3, 1>(0, 3) += G[0] * dU0_dw + G[1] * dU1_dw;
  dQ_dv.block<1, 3>(3, 0) += GT * dU0_dv.transpose();
  dQ_dv(3, 3) += GT * dU0_dw;
  if (p_.radius == RollingRadius::loaded) {
    // r = (hub - contact points) . n (patch_frame).
    const Eigen::Vector4d dr_dq = loaded_radius_gradient(s, patch_frame(s, big_));
    dQ_dq.block<3, 4>(0, 0) += (G[0] * dU0_dr + G[1] * dU1_dr) * dr_dq.transpose();
    dQ_dq.block<1, 4>(3, 0) += (GT * dU0_dr) * dr_dq.transpose();
  }
  add_shared_law_jacobian(s, w_, n_sliding_ > 0, p_.mu, k_r_axial_, dQ_dq, dQ_dv);
}

}  // namespace bt::beamtire
