#include "beamtire/friction_stick_slip.h"

#include <algorithm>
#include <cmath>

namespace bt::beamtire {

namespace {
constexpr double kNegligible_m = 1e-15;  // (m) far below BeamTyreParams::solve_tol_m
}  // namespace

StickSlipLaw::StickSlipLaw(const FrictionParams& p, const BeamTyreParams& tyre)
    : p_(p),
      k_r_axial_(tyre.k.r_axial_Npm),
      response_(tyre),
      w_(static_cast<std::size_t>(tyre.element_count())) {
  validate(p);
  const auto n = static_cast<std::size_t>(tyre.element_count());
  for (auto& x : X_) x.assign(n, 0.0);
  has_stick_.assign(n, 0);
  was_sliding_.assign(n, 0);
  held_.reserve(n);
  Xk_.assign(n, Eigen::Vector3d::Zero());
}

void StickSlipLaw::reset() {
  for (int e : held_) {
    has_stick_[static_cast<std::size_t>(e)] = 0;
    was_sliding_[static_cast<std::size_t>(e)] = 0;
  }
  held_.clear();
}

void StickSlipLaw::solve_dir(TangentialSolve& s, int d) {
  s.solve(static_cast<Dir>(d), w_.mode[d].data(), w_.value[d].data(), w_.force[d].data(), nullptr);
  ++solves_;
}

void StickSlipLaw::apply(TangentialSolve& s) {
  const int n = s.count();
  n_sliding_ = 0;
  solves_ = 0;
  active_[0] = active_[1] = false;
  if (n == 0) return;
  const auto nn = static_cast<std::size_t>(n);
  const int ndir = p_.lateral ? 2 : 1;

  // Stick displacements from the stick points.
  for (int k = 0; k < n; ++k) {
    const ContactElement& c = s.element(k);
    const auto e = static_cast<std::size_t>(c.element);
    const auto kk = static_cast<std::size_t>(k);
    Eigen::Vector3d X;
    if (has_stick_[e]) {
      X = Eigen::Vector3d(X_[0][e], X_[1][e], X_[2][e]);
    } else {
      X = c.p_W + s.committed_u(Dir::theta, c.element) * c.e_theta_W;
      if (p_.lateral) X += s.committed_u(Dir::z, c.element) * c.e_z_W;
    }
    Xk_[kk] = X;
    const Eigen::Vector3d d = X - c.p_W;
    w_.value[0][kk] = d.dot(c.e_theta_W);
    w_.value[1][kk] = p_.lateral ? d.dot(c.e_z_W) : 0.0;
    w_.stuck[kk] = 1;
    w_.sliding[kk] = 0;
  }
  for (int d = 0; d < ndir; ++d) {
    std::fill_n(w_.force[d].begin(), nn, 0.0);
    std::fill_n(w_.mode[d].begin(), nn, TangentialMode::displacement);
    // A direction whose stick displacements are all below the net's solver tolerance
    // (round-off of a purely longitudinal or lateral motion) is left unsolved: zero force.
    active_[d] = std::any_of(w_.value[d].begin(), w_.value[d].begin() + n,
                             [](double v) { return std::abs(v) > kNegligible_m; });
    if (active_[d]) solve_dir(s, d);
  }
  if (!p_.lateral) std::fill_n(w_.force[1].begin(), nn, 0.0);

  // Coulomb cone: grow the sliding set until every stuck element is inside it.
  for (;;) {
    int added = 0;
    for (int k = 0; k < n; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      if (!w_.stuck[kk]) continue;
      const ContactElement& c = s.element(k);
      const auto e = static_cast<std::size_t>(c.element);
      const double limit =
          c.on_soil() ? c.shear_limit_N
                      : (has_stick_[e] && was_sliding_[e] ? p_.mu : p_.stick_limit()) * c.normal_N;
      const double F = std::hypot(w_.force[0][kk], w_.force[1][kk]);
      if (F <= (1.0 + p_.cap_rel_tol) * limit) continue;
      w_.stuck[kk] = 0;
      w_.sliding[kk] = 1;
      const double cap = c.on_soil() ? c.shear_limit_N : p_.mu * c.normal_N;
      for (int d = 0; d < 2; ++d) {
        w_.dir[d][kk] = w_.force[d][kk] / F;
        w_.mode[d][kk] = TangentialMode::force;
        w_.value[d][kk] = cap * w_.dir[d][kk];
      }
      ++added;
    }
    if (added == 0) break;
    n_sliding_ += added;
    for (int d = 0; d < ndir; ++d) {
      // A direction that was all zero stays unsolved only if the sliding forces are 0 too.
      if (!active_[d]) {
        active_[d] = std::any_of(w_.value[d].begin(), w_.value[d].begin() + n,
                                 [](double v) { return std::abs(v) > kNegligible_m; });
      }
      if (active_[d]) solve_dir(s, d);
    }
  }
  double* const rho[2] = {w_.resp[0].data(), w_.resp[1].data()};
  double* const transmit[2] = {w_.transmit[0].data(), w_.transmit[1].data()};
  response_.compute_both(s, w_.stuck.data(), rho, transmit);
}

void StickSlipLaw::commit(TangentialSolve& s) {
  reset();
  const int n = s.count();
  for (int k = 0; k < n; ++k) {
    const ContactElement& c = s.element(k);
    const auto e = static_cast<std::size_t>(c.element);
    const auto kk = static_cast<std::size_t>(k);
    Eigen::Vector3d X = Xk_[kk];
    if (w_.sliding[kk]) {
      // Dragged: the stick point follows the tip.
      X = c.p_W;
      if (active_[0]) X += s.u_m(Dir::theta, k) * c.e_theta_W;
      if (active_[1]) X += s.u_m(Dir::z, k) * c.e_z_W;
    }
    X_[0][e] = X.x();
    X_[1][e] = X.y();
    X_[2][e] = X.z();
    has_stick_[e] = 1;
    was_sliding_[e] = w_.sliding[kk];
    held_.push_back(c.element);
  }
}

void StickSlipLaw::add_jacobian(const TangentialSolve& s, Eigen::Matrix4d& dQ_dq,
                                Eigen::Matrix4d& dQ_dv) const {
  // The stick forces depend on positions only; on soil the sliding limit also grows with
  // the slip speed (add_soil_shear_rate_jacobian).
  const int n = s.count();
  for (int k = 0; k < n; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    if (!w_.stuck[kk]) continue;
    const ContactElement& c = s.element(k);
    const double r = lever_m(s, c);
    // u_theta = (X - p) . e_theta: du/dx_hub = -e_theta (the contact point moves with the
    // hub, projected along the ray, which is normal to e_theta), du/dphi = -r.
    const Eigen::Vector3d Ft = w_.resp[0][kk] * c.e_theta_W;
    dQ_dq.block<3, 3>(0, 0) -= Ft * c.e_theta_W.transpose();
    dQ_dq.block<3, 1>(0, 3) -= r * Ft;
    dQ_dq.block<1, 3>(3, 0) -= (r * w_.resp[0][kk]) * c.e_theta_W.transpose();
    dQ_dq(3, 3) -= r * r * w_.resp[0][kk];
    if (p_.lateral) {
      dQ_dq.block<3, 3>(0, 0) -= w_.resp[1][kk] * c.e_z_W * c.e_z_W.transpose();
    }
  }
  add_shared_law_jacobian(s, w_, n_sliding_ > 0, p_.mu, k_r_axial_, dQ_dq, dQ_dv);
}

}  // namespace bt::beamtire
