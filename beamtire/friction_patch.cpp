#include "beamtire/friction_patch.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "beamtire/parallel.h"

namespace bt::beamtire {

ContactSums contact_sums(const TangentialSolve& s, bool big) {
  if (const ContactSums* given = s.contact_sums()) return *given;
  const int n = s.count();
  const long chunks = (n + parallel::kSumChunk - 1) / parallel::kSumChunk;
  std::vector<ContactSums> part(static_cast<std::size_t>(chunks));
  parallel::team(parallel::use_team(big, chunks), parallel::Region::friction,
                 [&](const parallel::Team& t) {
                   for (long q = t.lo(chunks); q < t.hi(chunks); ++q) {
                     ContactSums& sq = part[static_cast<std::size_t>(q)];
                     const long k1 = std::min<long>(n, (q + 1) * parallel::kSumChunk);
                     for (long k = q * parallel::kSumChunk; k < k1; ++k) {
                       const ContactElement& c = s.element(static_cast<int>(k));
                       sq.n_W += c.normal_N * c.normal_W;
                       sq.p_W += c.normal_N * c.p_W;
                       sq.w_N += c.normal_N;
                     }
                   }
                 });
  ContactSums sum;
  for (const ContactSums& sq : part) {
    sum.n_W += sq.n_W;
    sum.p_W += sq.p_W;
    sum.w_N += sq.w_N;
  }
  return sum;
}

PatchFrame patch_frame(const TangentialSolve& s, bool big) {
  PatchFrame f;
  const int n = s.count();
  f.y_C = s.element(0).e_z_W;
  const ContactSums sum = contact_sums(s, big);
  Eigen::Vector3d nsum = sum.n_W, psum = sum.p_W;
  double w = sum.w_N;
  bool loaded = true;
  if (!(w > 0.0) || nsum.norm() < 1e-300) {
    // Touching with no load (grazing): plain averages.
    nsum.setZero();
    psum.setZero();
    for (int k = 0; k < n; ++k) {
      nsum += s.element(k).normal_W;
      psum += s.element(k).p_W;
    }
    w = n;
    loaded = false;
  }
  f.n_W = nsum.normalized();
  f.load_N = loaded ? w : 0.0;
  f.loaded_radius_m = (s.hub_p_W() - psum / w).dot(f.n_W);
  return f;
}

Eigen::Vector4d loaded_radius_gradient(const TangentialSolve& s, const PatchFrame& f) {
  Eigen::Vector4d g = Eigen::Vector4d::Zero();
  if (!s.element(0).on_soil() || !(f.load_N > 0.0)) {
    g.head<3>() = f.n_W;
    return g;
  }
  const Eigen::Vector3d p_mean = s.hub_p_W() - f.loaded_radius_m * f.n_W;  // along n only
  for (int k = 0; k < s.count(); ++k) {
    const ContactElement& c = s.element(k);
    g += c.normal_N * c.e_r_W.dot(f.n_W) * c.du_r_dq;
    g[3] += c.normal_N * lever_m(s, c) * c.e_theta_W.dot(f.n_W);
    g += (c.p_W - p_mean).dot(f.n_W) * c.dN_dq;
  }
  return -g / f.load_N;
}

UniformResponse::UniformResponse(const BeamTyreParams& p)
    : nc_(p.n_circ), nl_(p.n_lat), big_(p.element_count() >= p.parallel_min_elements) {
  for (int d = 0; d < 2; ++d) {
    k_[d] = direction(p.k, static_cast<Dir>(d));
    auto edge = [&](double k_link) {
      if (!(k_link > 0.0)) return 0.0;
      const double c = 1.0 + k_[d].k_0 / (2.0 * k_link);
      const double lambda = c - std::sqrt(c * c - 1.0);
      return k_link * (1.0 - lambda);
    };
    edge_c_[d] = edge(k_[d].k_c);
    edge_l_[d] = edge(k_[d].k_l);
  }
  flag_.assign(static_cast<std::size_t>(nc_) * static_cast<std::size_t>(nl_), 0);
}

void UniformResponse::compute(const TangentialSolve& s, Dir dir, const std::uint8_t* in_set,
                              double* rho, double* transmit) {
  double* r[2] = {nullptr, nullptr};
  double* t[2] = {nullptr, nullptr};
  r[static_cast<int>(dir)] = rho;
  t[static_cast<int>(dir)] = transmit;
  compute_both(s, in_set, r, t);
}

bool UniformResponse::same_as_last(const TangentialSolve& s, const std::uint8_t* in_set,
                                   int asked) const {
  const auto n = static_cast<std::size_t>(s.count());
  if (asked != last_.asked || n != last_.elem.size()) return false;
  for (std::size_t k = 0; k < n; ++k)
    if (s.element(static_cast<int>(k)).element != last_.elem[k] ||
        (in_set[k] != 0) != (last_.in_set[k] != 0))
      return false;
  return true;
}

void UniformResponse::compute_both(const TangentialSolve& s, const std::uint8_t* in_set,
                                   double* const rho[2], double* const transmit[2]) {
  int asked = 0;
  for (int d = 0; d < 2; ++d)
    asked |= (rho[d] ? 1 << (2 * d) : 0) | (rho[d] && transmit[d] ? 1 << (2 * d + 1) : 0);
  const auto n = static_cast<std::size_t>(s.count());
  if (same_as_last(s, in_set, asked)) {
    ++reused_;
    for (int d = 0; d < 2; ++d) {
      if (rho[d]) std::copy_n(last_.rho[d].begin(), n, rho[d]);
      if (rho[d] && transmit[d]) std::copy_n(last_.transmit[d].begin(), n, transmit[d]);
    }
    return;
  }
  compute_fresh(s, in_set, rho, transmit);
  last_.asked = asked;
  last_.elem.resize(n);
  last_.in_set.assign(in_set, in_set + n);
  for (std::size_t k = 0; k < n; ++k) last_.elem[k] = s.element(static_cast<int>(k)).element;
  for (int d = 0; d < 2; ++d) {
    if (rho[d]) last_.rho[d].assign(rho[d], rho[d] + n);
    if (rho[d] && transmit[d]) last_.transmit[d].assign(transmit[d], transmit[d] + n);
  }
}

void UniformResponse::compute_fresh(const TangentialSolve& s, const std::uint8_t* in_set,
                                    double* const rho[2], double* const transmit[2]) {
  const int n = s.count();
  // Per element independent (the flags are set, read, then cleared, a barrier between):
  // in blocks over a team on large nets; the ring neighbours without a division.
  const long blocks = (n + parallel::kSumChunk - 1) / parallel::kSumChunk;
  std::uint8_t* const flag = flag_.data();
  parallel::team(parallel::use_team(big_, blocks), parallel::Region::friction,
                 [&](const parallel::Team& t) {
                   const auto k0 = static_cast<int>(t.chunk_lo(n, parallel::kSumChunk));
                   const auto k1 = static_cast<int>(t.chunk_hi(n, parallel::kSumChunk));
                   for (int k = k0; k < k1; ++k)
                     if (in_set[k]) flag[s.element(k).element] = 1;
                   t.barrier();
                   for (int k = k0; k < k1; ++k) {
                     const ContactElement& c = s.element(k);
                     const int ip = c.i + 1 == nc_ ? 0 : c.i + 1;
                     const int im = c.i == 0 ? nc_ - 1 : c.i - 1;
                     // Neighbour membership: 1 member, 0 free, -1 none (the tread's edge).
                     const int nb[4] = {flag[ip * nl_ + c.j], flag[im * nl_ + c.j],
                                        c.j > 0 ? flag[c.element - 1] : -1,
                                        c.j < nl_ - 1 ? flag[c.element + 1] : -1};
                     for (int d = 0; d < 2; ++d) {
                       if (!rho[d]) continue;
                       const DirectionStiffness& kd = k_[d];
                       // Own anchor plus links to free neighbours (free) and to members (held).
                       double free = kd.k_0, held = 0.0;
                       for (int q = 0; q < 4; ++q) {
                         if (nb[q] < 0) continue;
                         const double k_link = q < 2 ? kd.k_c : kd.k_l;
                         if (nb[q])
                           held += k_link;
                         else
                           free += q < 2 ? edge_c_[d] : edge_l_[d];
                       }
                       rho[d][k] = in_set[k] ? free : 0.0;
                       if (transmit[d]) transmit[d][k] = in_set[k] ? 1.0 : free / (free + held);
                     }
                   }
                   t.barrier();
                   for (int k = k0; k < k1; ++k) flag[s.element(k).element] = 0;
                 });
}

double lever_m(const TangentialSolve& s, const ContactElement& c) {
  return (c.p_W - s.hub_p_W()).dot(c.e_r_W);
}

void add_frame_rotation_jacobian(const TangentialSolve& s, Eigen::Matrix4d& dQ_dq) {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  for (int k = 0; k < s.count(); ++k) d -= s.force_N(Dir::theta, k) * s.element(k).e_r_W;
  dQ_dq.block<3, 1>(0, 3) += d;
}

void add_soil_shear_rate_jacobian(const TangentialSolve& s, const std::uint8_t* sliding,
                                  const double* dir_theta, const double* dir_z,
                                  const double* transmit_theta, const double* transmit_z,
                                  Eigen::Matrix4d& dQ_dv) {
  const double dt = s.dt_s();
  if (!(dt > 0.0)) return;
  for (int k = 0; k < s.count(); ++k) {
    if (!sliding[k]) continue;
    const ContactElement& c = s.element(k);
    if (!c.on_soil()) continue;
    const double at = dir_theta[k] * transmit_theta[k], az = dir_z[k] * transmit_z[k];
    const Eigen::Vector3d t = at * c.e_theta_W + az * c.e_z_W;
    const double lever = lever_m(s, c);
    // The limit follows the normal force, which the viscous pressure makes rate dependent.
    const Eigen::Vector2d dLn = c.shear_dlimit_dN * c.dN_dv;
    dQ_dv.block<3, 2>(0, 2) += t * dLn.transpose();
    dQ_dv.block<1, 2>(3, 2) += (at * lever) * dLn.transpose();
    if (!(c.shear_dlimit_dj > 0.0)) continue;
    const Eigen::Vector3d vt(c.v_W.x(), c.v_W.y(), 0.0);
    const double speed = vt.norm();
    if (!(speed > 1e-9)) continue;  // |v_t| has no derivative at rest
    const Eigen::Vector3d u = vt / speed;
    const double g = c.shear_dlimit_dj * dt;
    const Eigen::Vector3d dL_dv = g * u;
    const double dL_dw = g * u.dot(c.e_z_W.cross(c.p_W - s.hub_p_W()));
    dQ_dv.block<3, 3>(0, 0) += t * dL_dv.transpose();
    dQ_dv.block<3, 1>(0, 3) += t * dL_dw;
    dQ_dv.block<1, 3>(3, 0) += (at * lever) * dL_dv.transpose();
    dQ_dv(3, 3) += at * lever * dL_dw;
  }
}

void add_sliding_load_jacobian(const TangentialSolve& s, const std::uint8_t* sliding,
                               const double* dir_theta, const double* dir_z,
                               const double* transmit_theta, const double* transmit_z, double mu,
                               double k_r_axial_Npm, Eigen::Matrix4d& dQ_dq) {
  for (int k = 0; k < s.count(); ++k) {
    if (!sliding[k]) continue;
    const ContactElement& c = s.element(k);
    const double nd = c.normal_W.dot(c.e_r_W);
    if (!(std::abs(nd) > 1e-12)) continue;
    const double lever = lever_m(s, c);
    // On soil: the Janosi-Hanamoto limit's slope and the beam-soil series stiffness.
    const double kn = c.on_soil() ? c.normal_k_Npm : k_r_axial_Npm;
    const double m = c.on_soil() ? c.shear_dlimit_dN : mu;
    Eigen::Vector4d dFn;
    dFn.head<3>() = (kn / nd) * c.normal_W;
    dFn[3] = kn * lever * c.normal_W.dot(c.e_theta_W) / nd;
    if (c.on_soil()) dFn = c.dN_dq;  // exact for the contact set (BeamTyre::jacobian_soil)
    const double at = m * dir_theta[k] * transmit_theta[k];
    const double az = m * dir_z[k] * transmit_z[k];
    const Eigen::Vector3d t = at * c.e_theta_W + az * c.e_z_W;
    dQ_dq.block<3, 4>(0, 0) += t * dFn.transpose();
    dQ_dq.block<1, 4>(3, 0) += (at * lever) * dFn.transpose();
  }
}

void add_shared_law_jacobian(const TangentialSolve& s, const TangentialScratch& w, bool any_sliding,
                             double mu, double k_r_axial_Npm, Eigen::Matrix4d& dQ_dq,
                             Eigen::Matrix4d& dQ_dv) {
  add_frame_rotation_jacobian(s, dQ_dq);
  if (!any_sliding) return;
  add_sliding_load_jacobian(s, w.sliding.data(), w.dir[0].data(), w.dir[1].data(),
                            w.transmit[0].data(), w.transmit[1].data(), mu, k_r_axial_Npm, dQ_dq);
  add_soil_shear_rate_jacobian(s, w.sliding.data(), w.dir[0].data(), w.dir[1].data(),
                               w.transmit[0].data(), w.transmit[1].data(), dQ_dv);
}

}  // namespace bt::beamtire
