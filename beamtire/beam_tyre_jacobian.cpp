#include <algorithm>
#include <cmath>
#include <vector>

#include "beamtire/beam_tyre.h"
#include "beamtire/beam_tyre_tangential.h"
#include "beamtire/normal_reaction.h"
#include "beamtire/parallel.h"

namespace bt::beamtire {

// dQ/dq from the contact set's stiffness A'_CC (see BeamJacobian) and the local ground
// plane of each contact ray: with penetration d = r_ref - t along the ray from o in
// direction dir, t = (c - n.o) / (n.dir) gives dd/do = n / (n.dir) and
// dd/ddir = t n / (n.dir), ddir/dphi = y_C x dir.
void BeamTyre::jacobian(const RimPose& pose, BeamJacobian& jac) {
  jac = BeamJacobian{};
  if (soil_) {
    jacobian_soil(pose, jac);
    if (law_) {
      law_->add_jacobian(*tangential_, jac.dQ_dq, jac.dQ_dv);
      add_tangential_lever_jacobian(jac_.soil.data(), kSoilJacobianColumns, 1.0, jac.dQ_dq);
    }
    return;
  }
  const Eigen::Vector3d y_C = pose.R_WC.col(1);
  // All four columns in two passes over the contact set. b_e = dd_e/dq (4 per
  // element); only contact elements' entries are read (neighbours are gated by
  // el_.contact), so the scratch needs no reset.
  double* const b = jac_.b.data();
  const long n_contact = static_cast<long>(last_.contact_list.size());
  // One team: b over the contact elements, a barrier (a term reads its neighbours' b),
  // then the sum in chunks of parallel::kSumChunk in a fixed order, as in sum_wrench().
  const long n_chunks = std::max(1L, (n_contact + parallel::kSumChunk - 1) / parallel::kSumChunk);
  sums_.jacobian.resize(static_cast<std::size_t>(n_chunks));
  parallel::team(parallel::use_team(big(), n_chunks), parallel::Region::jacobian,
                 [&](const parallel::Team& t) {
                   const long k1 = t.hi(n_contact);
                   for (long k = t.lo(n_contact); k < k1; ++k) ray_gradient(y_C, k);
                   t.barrier();
                   for (long ch = t.lo(n_chunks); ch < t.hi(n_chunks); ++ch) {
                     Eigen::Matrix4d J = Eigen::Matrix4d::Zero();
                     const long c1 = std::min(n_contact, (ch + 1) * parallel::kSumChunk);
                     for (long k = ch * parallel::kSumChunk; k < c1; ++k)
                       add_jacobian_term(y_C, static_cast<std::size_t>(k), J);
                     sums_.jacobian[static_cast<std::size_t>(ch)] = J;
                   }
                 });
  Eigen::Matrix4d J = sums_.jacobian[0];
  for (std::size_t ch = 1; ch < sums_.jacobian.size(); ++ch) J += sums_.jacobian[ch];
  jac.dQ_dq = J;
  if (law_) {
    law_->add_jacobian(*tangential_, jac.dQ_dq, jac.dQ_dv);
    add_tangential_lever_jacobian(b, 4, -1.0, jac.dQ_dq);
  }
}

void BeamTyre::ray_gradient(const Eigen::Vector3d& y_C, long k) {
  const int e = last_.contact_list[static_cast<std::size_t>(k)];
  const auto ee = static_cast<std::size_t>(e);
  const auto c = static_cast<std::size_t>(cand_.of[ee]);
  const Eigen::Vector3d& n = cand_.normal_W[c];
  const Eigen::Vector3d& er = cf_.e_r[static_cast<std::size_t>(k)];
  const double nd = n.dot(er);
  double* be = jac_.b.data() + 4 * ee;
  if (!(std::abs(nd) > 1e-12)) {
    be[0] = be[1] = be[2] = be[3] = 0.0;
    return;
  }
  for (int q = 0; q < 3; ++q) be[q] = n[q] / nd;
  be[3] = cand_.t_m[c] * n.dot(y_C.cross(er)) / nd;
}

// The spin torque of a tangential force f_theta is r f_theta with the lever r = r_ref + u_r
// (y_C . (e_r x e_theta) = 1), and u_r moves with the hub: dT/dq += f_theta du_r/dq. On
// rigid ground u_r = -d (du_r/dq = -b), on soil du_r/dq is the soil solve's X. A law's
// add_jacobian covers how f_theta itself changes, not its lever.
void BeamTyre::add_tangential_lever_jacobian(const double* du_dq, int stride, double sign,
                                             Eigen::Matrix4d& J) const {
  if (!tangential_->solved(0)) return;
  Eigen::Vector4d dT = Eigen::Vector4d::Zero();
  for (int e : last_.contact_list) {
    const auto ee = static_cast<std::size_t>(e);
    dT += el_.f[0][ee] * Eigen::Map<const Eigen::Vector4d>(du_dq + stride * ee);
  }
  J.row(3) += sign * dT.transpose();
}

// On soil (soil_contact.h) a contact element settles where the net balances the
// columns' reaction g_e(u, q, v) = -e_r,z (N_e(s) + N_v,e), N_e = sum_c W_e p_c A_c with
// s_c = z0_c - sum_f W_f H_f(u_f, q) over the column's two elements (soil_ds_dq), N_v the
// viscous part of e's own tip speed v_z = v_hub,z + omega (y_C x arm)_z. With
// D_ef = sum_c W_e W_f dp_c/ds A_c (ElementState), dN_e/du_f = -D_ef dH_f/du_f and
// dN_e/dq|_u = sum_f D_ef ds_f/dq, f = e and its circumferential neighbours. With the
// contact set fixed, (A'_CC + dg/du) du/dq = -dg/dq|_u, dg_e/du_f = e_r,z,e dH_f/du D_ef
// (neighbours outside the set held, as in jacobian()), for q = (x, y, z, phi) and the
// rates (v_z, omega); then dN_e/dq = sum_f D_ef (ds_f/dq - dH_f/du du_f/dq) (+ dN_v/dq).
// ds/dq of contact element k's plane at fixed u: s = Z - H, H = z_tip - sigma . xy_tip
// (soil_contact.h): the hub's x, y move the plane sideways along its slope, z lifts it,
// and the spin angle moves the tip by (r_ref + u) e_theta.
Eigen::Vector4d BeamTyre::soil_ds_dq(std::size_t k) const {
  const int e = last_.contact_list[k];
  const Eigen::Vector2d sig = soil_->plane_slope(e);
  const Eigen::Vector3d& et = cf_.e_theta[k];
  const double rt = p_.r_ref_m + el_.u[2][static_cast<std::size_t>(e)];
  return Eigen::Vector4d(sig.x(), sig.y(), -1.0, -rt * (et.z() - sig.dot(et.head<2>())));
}

// The viscous part's direct dependence on the spin angle: the tread point where v_z is
// taken turns with the wheel, d v_z / d phi = omega (y_C x r_tp e_theta)_z.
double BeamTyre::soil_dNv_dphi(const RimPose& pose, std::size_t k) const {
  const int e = last_.contact_list[k];
  const Eigen::Vector3d y_C = pose.R_WC.col(1);
  const double rt = soil_->tread_point_m(e);
  return jac_.soil_dNv[2 * k] * pose.omega_radps * y_C.cross(rt * cf_.e_theta[k]).z();
}

// The soil patch system by Gauss-Seidel sweeps: the fallback when the contact closes
// the ring (SoilPatchSolve needs a free position to order the patch as a band).
void BeamTyre::sweep_soil_jacobian(double* X) const {
  using Vec6 = Eigen::Matrix<double, kSoilJacobianColumns, 1>;
  constexpr std::size_t m = kSoilJacobianColumns;
  const int nl = p_.n_lat, nc = p_.n_circ;
  const double kl = lay_.s[2].k_l;
  auto member = [&](std::size_t e) { return el_.contact[e] != 0; };
  double xmax = 0.0;
  // A Newton Jacobian needs a few digits, not the solver tolerance.
  for (int sweep = 0; sweep < 200; ++sweep) {
    double change = 0.0;
    for (std::size_t k = 0; k < last_.contact_list.size(); ++k) {
      const int e = last_.contact_list[k];
      const auto ee = static_cast<std::size_t>(e);
      const int i = e / nl, j = e % nl;
      Vec6 rhs = Eigen::Map<const Vec6>(jac_.soil_rhs.data() + m * k);
      const auto ep = static_cast<std::size_t>(((i + 1) % nc) * nl + j);
      const auto em = static_cast<std::size_t>(((i + nc - 1) % nc) * nl + j);
      if (member(ep)) rhs -= jac_.soil_anext[k] * Eigen::Map<const Vec6>(X + m * ep);
      if (member(em)) rhs -= jac_.soil_aprev[k] * Eigen::Map<const Vec6>(X + m * em);
      if (j > 0 && member(ee - 1)) rhs += kl * Eigen::Map<const Vec6>(X + m * (ee - 1));
      if (j < nl - 1 && member(ee + 1)) rhs += kl * Eigen::Map<const Vec6>(X + m * (ee + 1));
      Eigen::Map<Vec6> xe(X + m * ee);
      const Vec6 xn = rhs / jac_.soil_diag[k];
      change = std::max(change, (xn - xe).cwiseAbs().maxCoeff());
      xmax = std::max(xmax, xn.cwiseAbs().maxCoeff());
      xe = xn;
    }
    if (change <= 1e-7 * xmax || change == 0.0) break;
  }
}

// Contact element k's direct viscous terms dN_v/d(v_z, omega) and ds/dq (every
// contact element's before any row: a row reads its neighbours').
void BeamTyre::soil_jacobian_prep(const RimPose& pose, std::size_t k) {
  constexpr std::size_t m = kSoilJacobianColumns;
  const Eigen::Vector3d y_C = pose.R_WC.col(1);
  const int nl = p_.n_lat;
  const double R = soil_->damping_Pa_s_per_m();
  const int e = last_.contact_list[k];
  const auto ee = static_cast<std::size_t>(e);
  std::fill_n(jac_.soil.data() + m * ee, m, 0.0);
  Eigen::Map<Eigen::Vector4d>(jac_.soil_dsdq.data() + 4 * k) = soil_ds_dq(k);
  const SoilContact::ElementState& st = soil_state_[ee];
  double dvz = 0.0, dw = 0.0;
  if (R > 0.0 && st.loaded_area_m2 > 0.0 && soil_->viscous_pressure_Pa(e) > 0.0) {
    const Eigen::Vector3d& er = cf_.e_r[k];
    const double rt = soil_->tread_point_m(e);  // where v_z is taken
    const Eigen::Vector3d arm = lay_.zlat[static_cast<std::size_t>(e % nl)] * y_C + rt * er;
    dvz = -R * st.loaded_area_m2;
    dw = dvz * y_C.cross(arm).z();
  }
  jac_.soil_dNv[2 * k] = dvz;
  jac_.soil_dNv[2 * k + 1] = dw;
}

// Contact element k's row of the patch system: its diagonal, circumferential coefficients
// and right-hand side (six columns: x, y, z, phi and the rates v_z, omega).
void BeamTyre::soil_jacobian_row(const RimPose& pose, std::size_t k) {
  using Vec6 = Eigen::Matrix<double, kSoilJacobianColumns, 1>;
  constexpr std::size_t m = kSoilJacobianColumns;
  const int nl = p_.n_lat;
  const double kc = lay_.s[2].k_c, kl = lay_.s[2].k_l;
  const int e = last_.contact_list[k];
  const SoilContact::ElementState& st = soil_state_[static_cast<std::size_t>(e)];
  const double erz = cf_.e_r[k].z(), etz = cf_.e_theta[k].z();
  const int kp = jac_.soil_k[static_cast<std::size_t>(soil_->prev_element(e))];
  const int kn = jac_.soil_k[static_cast<std::size_t>(soil_->next_element(e))];
  const Eigen::Map<const Eigen::Vector4d> ds_e(jac_.soil_dsdq.data() + 4 * k);
  Eigen::Vector4d dN = st.dN_ds_self * ds_e;  // dN_e/dq at fixed u
  jac_.soil_aprev[k] = jac_.soil_anext[k] = -kc;
  if (kp >= 0) {
    dN += st.dN_ds_prev * Eigen::Map<const Eigen::Vector4d>(jac_.soil_dsdq.data() + 4 * kp);
    jac_.soil_aprev[k] += erz * soil_->dH_du(soil_->prev_element(e)) * st.dN_ds_prev;
  }
  if (kn >= 0) {
    dN += st.dN_ds_next * Eigen::Map<const Eigen::Vector4d>(jac_.soil_dsdq.data() + 4 * kn);
    jac_.soil_anext[k] += erz * soil_->dH_du(soil_->next_element(e)) * st.dN_ds_next;
  }
  Eigen::Map<Vec6> rhs(jac_.soil_rhs.data() + m * k);
  rhs << erz * dN[0], erz * dN[1], erz * dN[2],
      erz * (dN[3] + soil_dNv_dphi(pose, k)) + etz * st.normal_N, erz * jac_.soil_dNv[2 * k],
      erz * jac_.soil_dNv[2 * k + 1];
  const int j = e % nl, deg = (j > 0) + (j < nl - 1);
  jac_.soil_diag[k] = win_.k0_eff + 2.0 * kc + kl * deg + erz * soil_->dH_du(e) * st.dN_ds_self;
}

// Contact element k's terms of dQ/dq and dQ/dv from the solved du/dq (and its gradients
// handed to the friction law).
void BeamTyre::add_soil_jacobian_term(const RimPose& pose, std::size_t k, Eigen::Matrix4d& J,
                                      Eigen::Matrix4d& Jv) {
  using Vec6 = Eigen::Matrix<double, kSoilJacobianColumns, 1>;
  constexpr std::size_t m = kSoilJacobianColumns;
  const Eigen::Vector3d y_C = pose.R_WC.col(1);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const double* const X = jac_.soil.data();
  const int e = last_.contact_list[k];
  const auto ee = static_cast<std::size_t>(e);
  const SoilContact::ElementState& st = soil_state_[ee];
  const Eigen::Vector3d& er = cf_.e_r[k];
  const Eigen::Vector3d& et = cf_.e_theta[k];
  const double rt = p_.r_ref_m + el_.u[2][ee];
  const Eigen::Map<const Vec6> x6(X + m * ee);
  const Eigen::Vector4d xe = x6.head<4>();
  // dN_e/dq = sum_f D_ef (ds_f/dq - dH_f/du du_f/dq), and the same for the rates.
  Eigen::Vector4d dN = Eigen::Vector4d::Zero();
  Eigen::Vector2d dNv(jac_.soil_dNv[2 * k], jac_.soil_dNv[2 * k + 1]);
  const int fs[3] = {e, soil_->prev_element(e), soil_->next_element(e)};
  const double D[3] = {st.dN_ds_self, st.dN_ds_prev, st.dN_ds_next};
  for (int t = 0; t < 3; ++t) {
    const int kf = jac_.soil_k[static_cast<std::size_t>(fs[t])];
    if (kf < 0 || D[t] == 0.0) continue;
    const double hu = soil_->dH_du(fs[t]);
    const Eigen::Map<const Vec6> xf(X + m * static_cast<std::size_t>(fs[t]));
    dN += D[t] *
          (Eigen::Map<const Eigen::Vector4d>(jac_.soil_dsdq.data() + 4 * kf) - hu * xf.head<4>());
    dNv -= D[t] * hu * xf.tail<2>();
  }
  dN[3] += soil_dNv_dphi(pose, k);

  const double yen = y_C.dot(er.cross(up)), yet = y_C.dot(et.cross(up));
  J.row(2) += dN.transpose();
  J.row(3) += rt * yen * dN.transpose() + st.normal_N * yen * xe.transpose();
  J(3, 3) += st.normal_N * rt * yet;
  // The rates (v_z, omega): the lever moves with du/dv.
  const Eigen::Vector2d xv = x6.tail<2>();
  if (law_) tangential_->set_soil_gradients(static_cast<int>(k), dN, xe, dNv);
  Jv(2, 2) += dNv[0];
  Jv(2, 3) += dNv[1];
  Jv(3, 2) += rt * yen * dNv[0] + st.normal_N * yen * xv[0];
  Jv(3, 3) += rt * yen * dNv[1] + st.normal_N * yen * xv[1];
}

void BeamTyre::jacobian_soil(const RimPose& pose, BeamJacobian& jac) {
  constexpr int m = kSoilJacobianColumns;
  const int nl = p_.n_lat, nc = p_.n_circ;
  const double kc = lay_.s[2].k_c, kl = lay_.s[2].k_l;
  const long nk = static_cast<long>(last_.contact_list.size());
  const auto nks = static_cast<std::size_t>(nk);
  jac_.soil_dNv.resize(2 * nks);
  jac_.soil_dsdq.resize(4 * nks);
  jac_.soil_diag.resize(nks);
  jac_.soil_aprev.resize(nks);
  jac_.soil_anext.resize(nks);
  jac_.soil_rhs.resize(m * nks);
  jac_.soil_k.assign(static_cast<std::size_t>(lay_.n), -1);
  for (long k = 0; k < nk; ++k)
    jac_.soil_k[static_cast<std::size_t>(last_.contact_list[static_cast<std::size_t>(k)])] =
        static_cast<int>(k);
  // One team: the per-element terms, the rows (they read the neighbours' terms), one
  // direct solve over the patch (its right-hand sides split over the team), then the sums
  // in chunks of parallel::kSumChunk in a fixed order. Each stage writes per contact
  // element (or per chunk) only.
  const long n_chunks = std::max(1L, (nk + parallel::kSumChunk - 1) / parallel::kSumChunk);
  sums_.soil_jacobian.resize(static_cast<std::size_t>(n_chunks));
  parallel::team(parallel::use_team(big(), n_chunks), parallel::Region::soil_jacobian,
                 [&](const parallel::Team& t) {
                   for (long k = t.lo(nk); k < t.hi(nk); ++k)
                     soil_jacobian_prep(pose, static_cast<std::size_t>(k));
                   t.barrier();
                   for (long k = t.lo(nk); k < t.hi(nk); ++k)
                     soil_jacobian_row(pose, static_cast<std::size_t>(k));
                   t.barrier();
                   const bool ok =
                       jac_.soil_solve.solve(t, nc, nl, last_.contact_list, jac_.soil_diag.data(),
                                             kc, kl, jac_.soil_rhs.data(), m, jac_.soil.data(),
                                             jac_.soil_aprev.data(), jac_.soil_anext.data());
                   if (!ok) {  // the contact closes the ring: Gauss-Seidel on the leader
                     if (t.leader()) sweep_soil_jacobian(jac_.soil.data());
                     t.barrier();
                   }
                   for (long ch = t.lo(n_chunks); ch < t.hi(n_chunks); ++ch) {
                     Eigen::Matrix4d J = Eigen::Matrix4d::Zero(), Jv = Eigen::Matrix4d::Zero();
                     const long k1 = std::min(nk, (ch + 1) * parallel::kSumChunk);
                     for (long k = ch * parallel::kSumChunk; k < k1; ++k)
                       add_soil_jacobian_term(pose, static_cast<std::size_t>(k), J, Jv);
                     sums_.soil_jacobian[static_cast<std::size_t>(ch)] = {J, Jv};
                   }
                 });
  Eigen::Matrix4d J = sums_.soil_jacobian[0].first, Jv = sums_.soil_jacobian[0].second;
  for (std::size_t ch = 1; ch < sums_.soil_jacobian.size(); ++ch) {
    J += sums_.soil_jacobian[ch].first;
    Jv += sums_.soil_jacobian[ch].second;
  }
  jac.dQ_dq = J;
  jac.dQ_dv = Jv;
}

void BeamTyre::add_jacobian_term(const Eigen::Vector3d& y_C, std::size_t k,
                                 Eigen::Matrix4d& J) const {
  const int e = last_.contact_list[k];
  const int nl = p_.n_lat, nc = p_.n_circ;
  const double kc = lay_.s[2].k_c, kl = lay_.s[2].k_l;
  const double* const b = jac_.b.data();
  const auto ee = static_cast<std::size_t>(e);
  const int i = e / nl, j = e % nl;
  // (A'_CC b)_e: neighbours outside the contact set count as held at zero.
  const int deg = (j > 0) + (j < nl - 1);
  const Eigen::Map<const Eigen::Vector4d> be(b + 4 * ee);
  Eigen::Vector4d Ab = (win_.k0_eff + 2.0 * kc + kl * deg) * be;
  const int ip = i + 1 == nc ? 0 : i + 1, im = i == 0 ? nc - 1 : i - 1;  // no division
  const auto ep = static_cast<std::size_t>(ip * nl + j), em = static_cast<std::size_t>(im * nl + j);
  if (el_.contact[ep]) Ab -= kc * Eigen::Map<const Eigen::Vector4d>(b + 4 * ep);
  if (el_.contact[em]) Ab -= kc * Eigen::Map<const Eigen::Vector4d>(b + 4 * em);
  if (j > 0 && el_.contact[ee - 1]) Ab -= kl * Eigen::Map<const Eigen::Vector4d>(b + 4 * (ee - 1));
  if (j < nl - 1 && el_.contact[ee + 1])
    Ab -= kl * Eigen::Map<const Eigen::Vector4d>(b + 4 * (ee + 1));
  const Eigen::Vector3d& er = cf_.e_r[k];
  const Eigen::Vector3d& et = cf_.e_theta[k];
  // f_r = (A'u)_e - rhs with u_C = -d_C: df_r/dq = -A'_CC b, and N = -f_r / |n.e_r|,
  // so dN/dq = A'b / |n.e_r| - N d|n.e_r|/dq / |n.e_r|; only the spin angle turns
  // e_r (de_r/dphi = e_theta), and only above the grazing floor does |n.e_r| vary.
  const Eigen::Vector3d& n = cand_.normal_W[static_cast<std::size_t>(cand_.of[ee])];
  const double nd = n.dot(er), and_ = ray_normal_cos(nd);
  const double N = cf_.normal_N[k];
  Eigen::Vector4d dN = Ab / and_;
  if (std::abs(nd) > kGrazingCosFloor) dN[3] -= N * n.dot(et) / nd;
  // The lever arm (r_ref + u_r) e_r turns with phi and shortens with the
  // penetration: d arm/dq = -b e_r (+ (r_ref + u_r) e_theta for phi). Torque about
  // y_C: T = y_C . (arm x F); the lateral part z_j y_C of the arm drops out.
  const double rt = p_.r_ref_m + el_.u[2][ee];
  const Eigen::Vector3d arm = lay_.zlat[static_cast<std::size_t>(j)] * y_C + rt * er;
  const double yan = y_C.dot(arm.cross(n));  // d T / d N
  const double yen = y_C.dot(er.cross(n));
  const double ytn = y_C.dot(et.cross(n));
  J.topRows<3>() += n * dN.transpose();
  J.row(3) += yan * dN.transpose() - (N * yen) * be.transpose();
  J(3, 3) += N * rt * ytn;
}

}  // namespace bt::beamtire
