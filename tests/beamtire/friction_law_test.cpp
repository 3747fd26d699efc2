// The friction laws on the beam tyre against closed forms, sign conventions (TYDEX W),
// an independent dense solve of the net, the Coulomb cap and the energy balance.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "beamtire/beam_tyre.h"
#include "beamtire/friction_kinematic.h"
#include "beamtire/friction_params.h"
#include "beamtire/friction_slip.h"
#include "beamtire/friction_stick_slip.h"

namespace bt::beamtire {
namespace {

const contact::PlaneGround kLevel(Eigen::Vector3d::UnitZ(), 0.0);

BeamTyreParams net(int nc, int nl) {
  BeamTyreParams p;  // thesis values (docs/beam-tyre.md)
  p.n_circ = nc;
  p.n_lat = nl;
  return p;
}

FrictionParams law_params(FrictionLawKind k) {
  FrictionParams f;  // thesis: mu 0.4, kappa_c 0.25
  f.law = k;
  f.radius = RollingRadius::fixed;
  f.rolling_radius_m = 0.295;
  return f;
}

RimPose rolling(double h, double v, double omega, double yaw = 0.0) {
  RimPose pose;
  pose.p_W = Eigen::Vector3d(0.0, 0.0, h);
  pose.R_WC = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.v_W = Eigen::Vector3d(v, 0.0, 0.0);
  pose.omega_radps = omega;
  return pose;
}

// Steps a pose forward (hub along v, spin by omega) for n steps of dt, committing each.
void roll(BeamTyre& tyre, RimPose& pose, double dt, int n) {
  for (int k = 0; k < n; ++k) {
    pose.p_W += dt * pose.v_W;
    pose.phi_rad += dt * pose.omega_radps;
    tyre.evaluate(pose, kLevel, dt);
    tyre.commit(pose, kLevel, dt);
  }
}

// ---------------------------------------------------------------------------------
// Slip kinematics.

TEST(WheelSlip, ThesisBrakeAndDriveSlip) {
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY(), n = Eigen::Vector3d::UnitZ();
  const double r = 0.295;
  // Braking v > r omega: s = 1 - r omega / v, kappa = -s.
  WheelSlip w = wheel_slip(Eigen::Vector3d(0.5, 0, 0), 1.0, y, n, r, 0.01);
  EXPECT_NEAR(w.kappa, -(1.0 - r * 1.0 / 0.5), 1e-15);
  // Driving r omega > v: s = 1 - v / (r omega), kappa = s.
  w = wheel_slip(Eigen::Vector3d(0.5, 0, 0), 3.0, y, n, r, 0.01);
  EXPECT_NEAR(w.kappa, 1.0 - 0.5 / (r * 3.0), 1e-15);
  // Locked wheel: -1; spinning at standstill: +1; free rolling: 0.
  EXPECT_DOUBLE_EQ(wheel_slip(Eigen::Vector3d(0.5, 0, 0), 0.0, y, n, r, 0.01).kappa, -1.0);
  EXPECT_DOUBLE_EQ(wheel_slip(Eigen::Vector3d::Zero(), 0.4, y, n, r, 0.01).kappa, 1.0);
  EXPECT_DOUBLE_EQ(wheel_slip(Eigen::Vector3d(0.5, 0, 0), 0.5 / r, y, n, r, 0.01).kappa, 0.0);
  // Reversing: braking a wheel that rolls backward pushes forward (kappa > 0).
  w = wheel_slip(Eigen::Vector3d(-0.5, 0, 0), -1.0, y, n, r, 0.01);
  EXPECT_NEAR(w.kappa, 1.0 - r / 0.5, 1e-15);
}

TEST(WheelSlip, StandstillAndSignChangesAreBoundedAndContinuous) {
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY(), n = Eigen::Vector3d::UnitZ();
  const double r = 0.295, vreg = 0.01;
  const WheelSlip w0 = wheel_slip(Eigen::Vector3d::Zero(), 0.0, y, n, r, vreg);
  EXPECT_EQ(w0.kappa, 0.0);
  EXPECT_EQ(w0.sy, 0.0);
  // Opposite signs of v and omega: |kappa| = 1 exactly, no clamp needed.
  EXPECT_DOUBLE_EQ(wheel_slip(Eigen::Vector3d(0.3, 0, 0), -2.0, y, n, r, vreg).kappa, -1.0);
  EXPECT_DOUBLE_EQ(wheel_slip(Eigen::Vector3d(-0.3, 0, 0), 2.0, y, n, r, vreg).kappa, 1.0);
  // Sweep through v = 0 at a tiny spin: |kappa| <= 1 and no jumps larger than the step
  // over v_reg.
  double prev = wheel_slip(Eigen::Vector3d(-0.05, 0, 0), 1e-4, y, n, r, vreg).kappa;
  for (int k = 1; k <= 1000; ++k) {
    const double v = -0.05 + 1e-4 * k;
    const double kap = wheel_slip(Eigen::Vector3d(v, 0, 0), 1e-4, y, n, r, vreg).kappa;
    ASSERT_TRUE(std::isfinite(kap));
    ASSERT_LE(std::abs(kap), 1.0);
    ASSERT_LE(std::abs(kap - prev), 1e-4 / vreg * 1.0000001 + 1e-12) << "v = " << v;
    prev = kap;
  }
}

TEST(WheelSlip, LateralSlipIsTanAlphaAndDerivativesMatchDifferences) {
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY(), n = Eigen::Vector3d::UnitZ();
  const double r = 0.3, V = 2.0, alpha = 0.1;
  const Eigen::Vector3d v(V * std::cos(alpha), V * std::sin(alpha), 0.0);
  const WheelSlip w = wheel_slip(v, v.x() / r, y, n, r, 0.01);  // free rolling
  EXPECT_NEAR(w.sy, std::tan(alpha), 1e-14);
  EXPECT_NEAR(w.kappa, 0.0, 1e-14);
  // Derivatives at a driving, slipping, yawed state (every branch of D is smooth here).
  const Eigen::Vector3d v1(1.0, 0.2, 0.0);
  const double om = 4.0, h = 1e-7;
  const WheelSlip a = wheel_slip(v1, om, y, n, r, 0.01);
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d dv = Eigen::Vector3d::Zero();
    dv[j] = h;
    const WheelSlip p = wheel_slip(v1 + dv, om, y, n, r, 0.01);
    const WheelSlip m = wheel_slip(v1 - dv, om, y, n, r, 0.01);
    EXPECT_NEAR(a.dkappa_dv[j], (p.kappa - m.kappa) / (2 * h), 1e-6);
    EXPECT_NEAR(a.dsy_dv[j], (p.sy - m.sy) / (2 * h), 1e-6);
  }
  const WheelSlip p = wheel_slip(v1, om + h, y, n, r, 0.01);
  const WheelSlip m = wheel_slip(v1, om - h, y, n, r, 0.01);
  EXPECT_NEAR(a.dkappa_domega, (p.kappa - m.kappa) / (2 * h), 1e-6);
  EXPECT_NEAR(a.dsy_domega, (p.sy - m.sy) / (2 * h), 1e-6);
  const WheelSlip pr = wheel_slip(v1, om, y, n, r + h, 0.01);
  const WheelSlip mr = wheel_slip(v1, om, y, n, r - h, 0.01);
  EXPECT_NEAR(a.dkappa_dr, (pr.kappa - mr.kappa) / (2 * h), 1e-6);
}

// ---------------------------------------------------------------------------------
// Kinematic law.

// The net's equilibrium with u = U on the contact set C and force-free elsewhere, from
// a dense solve of A = k_c L_c + k_l L_l + k_0 I (independent of the tyre's windowed
// line Gauss-Seidel): the ground force on each element of C.
std::vector<double> dense_response(const BeamTyreParams& p, Dir d, const std::vector<int>& C,
                                   double U) {
  const DirectionStiffness s = direction(p.k, d);
  const int nc = p.n_circ, nl = p.n_lat, n = nc * nl;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  auto link = [&](int a, int b, double k) {
    A(a, a) += k;
    A(b, b) += k;
    A(a, b) -= k;
    A(b, a) -= k;
  };
  for (int i = 0; i < nc; ++i)
    for (int j = 0; j < nl; ++j) {
      const int e = i * nl + j;
      A(e, e) += s.k_0;
      link(e, ((i + 1) % nc) * nl + j, s.k_c);
      if (j + 1 < nl) link(e, e + 1, s.k_l);
    }
  std::vector<char> inC(static_cast<std::size_t>(n), 0);
  for (int e : C) inC[static_cast<std::size_t>(e)] = 1;
  std::vector<int> F;
  for (int e = 0; e < n; ++e)
    if (!inC[static_cast<std::size_t>(e)]) F.push_back(e);
  const auto nf = static_cast<Eigen::Index>(F.size());
  Eigen::MatrixXd AFF(nf, nf);
  Eigen::VectorXd b(nf);
  for (Eigen::Index a = 0; a < nf; ++a) {
    b[a] = 0.0;
    for (int e : C) b[a] -= A(F[static_cast<std::size_t>(a)], e) * U;
    for (Eigen::Index c = 0; c < nf; ++c)
      AFF(a, c) = A(F[static_cast<std::size_t>(a)], F[static_cast<std::size_t>(c)]);
  }
  const Eigen::VectorXd uF = AFF.ldlt().solve(b);
  Eigen::VectorXd u = Eigen::VectorXd::Constant(n, U);
  for (Eigen::Index a = 0; a < nf; ++a) u[F[static_cast<std::size_t>(a)]] = uF[a];
  std::vector<double> f;
  for (int e : C) f.push_back(A.row(e).dot(u));
  return f;
}

TEST(KinematicLaw, ClosedFormWithoutNeighbourSprings) {
  BeamTyreParams p = net(72, 3);
  p.k.theta_axial_Npm = p.k.z_lateral_Npm = 0.0;  // theta: no neighbour coupling
  p.k.theta_lateral_Npm = p.k.z_axial_Npm = 0.0;  // z: no neighbour coupling
  BeamTyre tyre(p);
  FrictionParams f = law_params(FrictionLawKind::kinematic);
  KinematicLaw law(f, p, false);
  tyre.set_tangential_law(&law);
  const double v = 0.5, omega = 1.2, r = 0.295;  // braking
  const double s_brake = 1.0 - r * omega / v;
  const BeamResult& res = tyre.evaluate(rolling(0.295, v, omega), kLevel, 1e-3);
  ASSERT_GT(res.patch.n_contact, 5);
  // Every contact element: theta - theta_0 = +kappa_c mu s (braking), u = r_ref times it.
  const double u = p.r_ref_m * f.kappa_c * f.mu * s_brake;
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  double T = 0.0;
  for (int e : tyre.contact_elements()) {
    EXPECT_NEAR(tyre.u_m(Dir::theta, e), u, 1e-12);
    EXPECT_NEAR(tyre.net_force_N(Dir::theta, e), p.k.r_lateral_Npm * u, 1e-9);
    Eigen::Vector3d er, et, ez;
    tyre.frame_W(e, er, et, ez);
    F += p.k.r_lateral_Npm * u * et;
    const double rk = p.r_ref_m + tyre.u_m(Dir::r, e);
    T += p.k.r_lateral_Npm * u * rk;
    // plus the moment of the normal reaction N n at the contact point
    T += (rk * er).cross(tyre.normal_force_N(e) * Eigen::Vector3d::UnitZ()).y();
  }
  // Tangential part of the wrench: the total minus the normal reactions N n.
  Eigen::Vector3d Fr = Eigen::Vector3d::Zero();
  for (int e : tyre.contact_elements()) Fr += tyre.normal_force_N(e) * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR((res.F_W - Fr).x(), F.x(), 1e-9);
  EXPECT_LT(F.x(), 0.0);  // braking force backward
  EXPECT_NEAR(res.M_W.y(), T, 1e-9);
}

TEST(KinematicLaw, ForcesMatchIndependentDenseNetSolve) {
  const BeamTyreParams p = net(48, 3);
  BeamTyre tyre(p);
  FrictionParams f = law_params(FrictionLawKind::kinematic);
  KinematicLaw law(f, p, false);
  tyre.set_tangential_law(&law);
  // Driving with a slip angle: both directions active.
  RimPose pose = rolling(0.293, 0.8, 3.2);
  pose.v_W.y() = 0.05;
  tyre.evaluate(pose, kLevel, 1e-3);
  const std::vector<int> C = tyre.contact_elements();
  ASSERT_GT(C.size(), 6u);
  const double kappa = 1.0 - 0.8 / (0.295 * 3.2);
  const double sy = 0.05 / (0.295 * 3.2);  // D = r omega (the largest speed)
  const double Ut = -p.r_ref_m * f.kappa_c * f.mu * kappa;
  const double Uz = -p.r_ref_m * f.kappa_c * f.mu * sy;
  EXPECT_NEAR(law.u_theta_m(), Ut, 1e-15);
  EXPECT_NEAR(law.u_z_m(), Uz, 1e-15);
  const auto ft = dense_response(p, Dir::theta, C, Ut);
  const auto fz = dense_response(p, Dir::z, C, Uz);
  for (std::size_t k = 0; k < C.size(); ++k) {
    EXPECT_NEAR(tyre.net_force_N(Dir::theta, C[k]), ft[k], 1e-8 * std::abs(ft[k]) + 1e-10);
    EXPECT_NEAR(tyre.net_force_N(Dir::z, C[k]), fz[k], 1e-8 * std::abs(fz[k]) + 1e-10);
  }
}

// While the contact set stays, a uniform prescribed displacement is answered by
// scaling the last solution (the net is linear): it must equal the independent dense
// solve at the new displacement, in both directions.
TEST(KinematicLaw, ScaledReuseOnAnUnchangedContactSetMatchesDenseSolve) {
  const BeamTyreParams p = net(48, 3);
  BeamTyre tyre(p);
  FrictionParams f = law_params(FrictionLawKind::kinematic);
  KinematicLaw law(f, p, false);
  tyre.set_tangential_law(&law);
  RimPose pose = rolling(0.293, 0.8, 3.2);
  pose.v_W.y() = 0.05;
  EXPECT_EQ(tyre.evaluate(pose, kLevel, 1e-3).tangential_reused, 0);
  // Same hub and spin angle (same contact set), other slips.
  pose.omega_radps = 2.1;
  pose.v_W.y() = -0.03;
  const BeamResult& r = tyre.evaluate(pose, kLevel, 1e-3);
  EXPECT_EQ(r.tangential_solves, 2);
  EXPECT_EQ(r.tangential_reused, 2);
  const std::vector<int> C = tyre.contact_elements();
  const auto ft = dense_response(p, Dir::theta, C, law.u_theta_m());
  const auto fz = dense_response(p, Dir::z, C, law.u_z_m());
  for (std::size_t k = 0; k < C.size(); ++k) {
    EXPECT_NEAR(tyre.net_force_N(Dir::theta, C[k]), ft[k], 1e-8 * std::abs(ft[k]) + 1e-10);
    EXPECT_NEAR(tyre.net_force_N(Dir::z, C[k]), fz[k], 1e-8 * std::abs(fz[k]) + 1e-10);
    EXPECT_EQ(tyre.u_m(Dir::theta, C[k]), law.u_theta_m());
  }
  // A lower hub grows the contact set: a full solve again.
  const std::size_t before = C.size();
  pose.p_W.z() -= 0.03;
  EXPECT_EQ(tyre.evaluate(pose, kLevel, 1e-3).tangential_reused, 0);
  EXPECT_GT(tyre.contact_elements().size(), before);
}

TEST(KinematicLaw, FreeRollingGivesNoTangentialForce) {
  for (FrictionLawKind k : {FrictionLawKind::kinematic, FrictionLawKind::coulomb}) {
    const BeamTyreParams p = net(120, 3);
    BeamTyre tyre(p);
    KinematicLaw law(law_params(k), p, k == FrictionLawKind::coulomb);
    tyre.set_tangential_law(&law);
    const BeamResult& r = tyre.evaluate(rolling(0.295, 0.5, 0.5 / 0.295), kLevel, 1e-3);
    EXPECT_GT(r.patch.n_contact, 0);
    EXPECT_EQ(r.F_H.x(), 0.0);
    EXPECT_EQ(r.F_H.y(), 0.0);
    for (int e : tyre.contact_elements()) EXPECT_EQ(tyre.net_force_N(Dir::theta, e), 0.0);
  }
}

TEST(KinematicLaw, LoadedRadiusIsTheHubHeightOnLevelGround) {
  const BeamTyreParams p = net(120, 3);
  BeamTyre tyre(p);
  FrictionParams f = law_params(FrictionLawKind::kinematic);
  f.radius = RollingRadius::loaded;
  KinematicLaw law(f, p, false);
  tyre.set_tangential_law(&law);
  const double h = 0.297;
  const BeamResult& r = tyre.evaluate(rolling(h, 0.5, 0.5 / h), kLevel, 1e-3);
  EXPECT_NEAR(law.slip().r_m, h, 1e-12);
  EXPECT_NEAR(law.slip().kappa, 0.0, 1e-12);
  EXPECT_NEAR(r.F_H.x(), 0.0, 1e-9);
}

// ---------------------------------------------------------------------------------
// All laws: signs (TYDEX W), cap, low speed.

std::unique_ptr<TangentialLaw> make(FrictionLawKind k, const BeamTyreParams& p) {
  return make_friction_law(law_params(k), p);
}

const FrictionLawKind kLaws[] = {FrictionLawKind::kinematic, FrictionLawKind::coulomb,
                                 FrictionLawKind::stick_slip};

// Longitudinal force after rolling long enough for the stick-slip law's patch to reach
// its steady state (memoryless laws: the same at every step).
Eigen::Vector3d steady(FrictionLawKind k, double v, double omega, double vy, double* Mz) {
  const BeamTyreParams p = net(120, 3);
  BeamTyre tyre(p);
  auto law = make(k, p);
  tyre.set_tangential_law(law.get());
  RimPose pose = rolling(0.295, v, omega);
  pose.v_W.y() = vy;
  roll(tyre, pose, 2e-3, 400);  // 0.8 s: 0.4 m of travel, the patch is ~0.15 m long
  if (Mz) *Mz = tyre.result().M_H.z();
  return tyre.result().F_H;
}

TEST(FrictionLaws, SignOfFxFollowsSlip) {
  const double v = 0.5, w0 = v / 0.295;
  for (FrictionLawKind k : kLaws) {
    SCOPED_TRACE(law_name(k));
    const double Fdrive = steady(k, v, 1.15 * w0, 0.0, nullptr).x();
    const double Fbrake = steady(k, v, 0.85 * w0, 0.0, nullptr).x();
    EXPECT_GT(Fdrive, 1.0);
    EXPECT_LT(Fbrake, -1.0);
  }
}

TEST(FrictionLaws, LateralForceOpposesSlipAngle) {
  // Hub moving to the left of its heading: tan(alpha) = V_sy / |V_x| > 0, F_y < 0.
  const double v = 0.5, w0 = v / 0.295, alpha = 0.05;
  for (FrictionLawKind k : kLaws) {
    SCOPED_TRACE(law_name(k));
    double Mz = 0.0;
    const Eigen::Vector3d Fp = steady(k, v, w0, v * std::tan(alpha), &Mz);
    EXPECT_LT(Fp.y(), -1.0);
    const Eigen::Vector3d Fm = steady(k, v, w0, -v * std::tan(alpha), nullptr);
    EXPECT_GT(Fm.y(), 1.0);
    EXPECT_NEAR(Fp.y(), -Fm.y(), 1e-6 * std::abs(Fp.y()));
    if (k == FrictionLawKind::stick_slip) {
      // Brush: the lateral deflection grows through the patch, the resultant acts behind
      // the centre (pneumatic trail > 0) and the moment turns the wheel into the
      // velocity: M_z = -t F_y > 0.
      EXPECT_GT(Mz, 0.0);
    }
  }
}

TEST(FrictionLaws, CoulombCapIsNeverExceeded) {
  const BeamTyreParams p = net(180, 3);
  for (FrictionLawKind k : {FrictionLawKind::coulomb, FrictionLawKind::stick_slip}) {
    SCOPED_TRACE(law_name(k));
    FrictionParams f = law_params(k);
    f.mu = 0.1;  // low friction: wide sliding zones
    f.kappa_c = 1.0;
    auto law = make_friction_law(f, p);
    BeamTyre tyre(p);
    tyre.set_tangential_law(law.get());
    int sliding_seen = 0;
    for (double omega : {0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 6.0}) {
      RimPose pose = rolling(0.292, 0.5, omega);
      pose.v_W.y() = 0.1;
      for (int s = 0; s < 150; ++s) {
        pose.p_W += 2e-3 * pose.v_W;
        pose.phi_rad += 2e-3 * omega;
        tyre.evaluate(pose, kLevel, 2e-3);
        for (int e : tyre.contact_elements()) {
          const double Ft =
              std::hypot(tyre.net_force_N(Dir::theta, e), tyre.net_force_N(Dir::z, e));
          const double cap = f.mu * tyre.normal_force_N(e);
          ASSERT_LE(Ft, cap * (1.0 + 1e-8) + 1e-12) << "element " << e << " omega " << omega;
        }
        tyre.commit(pose, kLevel, 2e-3);
      }
      if (auto* kl = dynamic_cast<KinematicLaw*>(law.get())) sliding_seen += kl->sliding_count();
      if (auto* sl = dynamic_cast<StickSlipLaw*>(law.get())) sliding_seen += sl->sliding_count();
    }
    EXPECT_GT(sliding_seen, 0);  // the cap was active
  }
}

TEST(FrictionLaws, CoulombCapLimitsTheKinematicForce) {
  // At full brake slip the capped law gives less force than the linear law but the same
  // sign, and never more than mu F_z overall.
  const BeamTyreParams p = net(180, 3);
  FrictionParams f = law_params(FrictionLawKind::coulomb);
  f.kappa_c = 2.0;
  double Fx[2];
  double Fz = 0.0;
  for (int cap = 0; cap < 2; ++cap) {
    BeamTyre tyre(p);
    KinematicLaw law(f, p, cap == 1);
    tyre.set_tangential_law(&law);
    const BeamResult& r = tyre.evaluate(rolling(0.295, 0.5, 0.0), kLevel, 1e-3);
    Fx[cap] = r.F_H.x();
    Fz = r.F_H.z();
  }
  EXPECT_LT(Fx[1], 0.0);
  EXPECT_GT(Fx[1], Fx[0]);
  EXPECT_LE(std::abs(Fx[1]), f.mu * Fz * (1.0 + 1e-9));
}

TEST(FrictionLaws, LowSpeedAndStandstillStayFinite) {
  const BeamTyreParams p = net(120, 3);
  const double states[][3] = {{0.0, 0.0, 0.0},     {1e-12, -1e-12, 0.0}, {0.0, 1e-6, 0.0},
                              {-1e-4, 1e-4, 1e-5}, {0.0, 0.4, 0.0},      {1e-3, -1e-2, -1e-3}};
  for (FrictionLawKind k : kLaws) {
    SCOPED_TRACE(law_name(k));
    BeamTyre tyre(p);
    auto law = make(k, p);
    tyre.set_tangential_law(law.get());
    for (const auto& st : states) {
      RimPose pose = rolling(0.293, st[0], st[1]);
      pose.v_W.y() = st[2];
      for (int s = 0; s < 50; ++s) {
        pose.p_W += 1e-3 * pose.v_W;
        pose.phi_rad += 1e-3 * pose.omega_radps;
        BeamJacobian jac;
        const BeamResult& r = tyre.evaluate(pose, kLevel, 1e-3, &jac);
        ASSERT_TRUE(r.F_W.allFinite() && r.M_W.allFinite());
        ASSERT_TRUE(jac.dQ_dq.allFinite() && jac.dQ_dv.allFinite());
        // Bounded: below the Coulomb limit of the whole patch for the capped laws, and
        // below the full-slip force for the kinematic law.
        ASSERT_LT(std::hypot(r.F_H.x(), r.F_H.y()), 0.4 * r.F_H.z() + 1e-9);
        tyre.commit(pose, kLevel, 1e-3);
      }
    }
    // Exact standstill: no tangential load at all.
    RimPose still = rolling(0.293, 0.0, 0.0);
    BeamTyre fresh(p);
    auto law2 = make(k, p);
    fresh.set_tangential_law(law2.get());
    const BeamResult& r = fresh.evaluate(still, kLevel, 1e-3);
    EXPECT_NEAR(r.F_H.x(), 0.0, 1e-9);
    EXPECT_NEAR(r.F_H.y(), 0.0, 1e-9);
  }
}

// ---------------------------------------------------------------------------------
// Stick-slip law.

TEST(StickSlipLaw, StuckPatchMovesRigidlyWithTheGround) {
  // A non-rotating wheel pressed down and then shifted by dx sideways and forward: while
  // every element sticks, each contact element's displacement is exactly -dx projected
  // on its axes, and the force equals the dense net response to it.
  const BeamTyreParams p = net(48, 3);
  BeamTyre tyre(p);
  FrictionParams f = law_params(FrictionLawKind::stick_slip);
  StickSlipLaw law(f, p);
  tyre.set_tangential_law(&law);
  RimPose pose = rolling(0.293, 0.0, 0.0);
  tyre.evaluate(pose, kLevel, 1e-3);
  tyre.commit(pose, kLevel, 1e-3);
  const Eigen::Vector3d dx(2e-3, -1e-3, 0.0);
  pose.p_W += dx;
  tyre.evaluate(pose, kLevel, 1e-3);
  EXPECT_EQ(law.sliding_count(), 0);
  const std::vector<int> C = tyre.contact_elements();
  const auto fz = dense_response(p, Dir::z, C, -dx.y());
  for (std::size_t k = 0; k < C.size(); ++k) {
    Eigen::Vector3d er, et, ez;
    tyre.frame_W(C[k], er, et, ez);
    EXPECT_NEAR(tyre.u_m(Dir::theta, C[k]), -dx.dot(et), 1e-12);
    EXPECT_NEAR(tyre.u_m(Dir::z, C[k]), -dx.y(), 1e-12);
    EXPECT_NEAR(tyre.net_force_N(Dir::z, C[k]), fz[k], 1e-8);
  }
}

// Tangential energy of the net: 1/2 sum over contact elements of u f (the free elements
// carry no external force, so this is 1/2 u^T A u).
double tangential_energy(const BeamTyre& t) {
  double E = 0.0;
  for (int e : t.contact_elements())
    E += 0.5 * (t.u_m(Dir::theta, e) * t.net_force_N(Dir::theta, e) +
                t.u_m(Dir::z, e) * t.net_force_N(Dir::z, e));
  return E;
}

Eigen::Vector3d tangential_force(const BeamTyre& t) {
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  for (int e : t.contact_elements()) {
    Eigen::Vector3d er, et, ez;
    t.frame_W(e, er, et, ez);
    F += t.net_force_N(Dir::theta, e) * et + t.net_force_N(Dir::z, e) * ez;
  }
  return F;
}

TEST(StickSlipLaw, ClosedSlipCycleNeverCreatesEnergy) {
  // The hub of a non-rotating, loaded wheel runs around closed loops in the road plane,
  // large enough for the patch to slide. The ground is fixed, so its work on the tread
  // is W_ground = dE - W_rig with W_rig = -int F_t . dx the work of the rig that holds
  // the rim against the tangential wrench F_t. It must never be positive; with sliding
  // it is clearly negative.
  BeamTyreParams p = net(120, 3);
  p.k.r_lateral_Npm = 2000.0;  // a stiffer tread, so sliding starts within millimetres
  for (double mu_s : {0.0, 0.5}) {
    SCOPED_TRACE(mu_s);
    BeamTyre tyre(p);
    FrictionParams f = law_params(FrictionLawKind::stick_slip);
    f.mu_static = mu_s;
    StickSlipLaw law(f, p);
    tyre.set_tangential_law(&law);
    RimPose pose = rolling(0.293, 0.0, 0.0);
    tyre.evaluate(pose, kLevel, 1e-3);
    tyre.commit(pose, kLevel, 1e-3);
    const Eigen::Vector3d c0 = pose.p_W;
    const double E0 = tangential_energy(tyre);
    Eigen::Vector3d Fprev = tangential_force(tyre), xprev = pose.p_W;
    double W_rig = 0.0;
    int slid = 0;
    const int steps = 2000;
    const double R = 8e-3;
    for (int s = 1; s <= steps; ++s) {
      // Two loops: a circle, then a figure of eight; both end at the start.
      const double a = 2.0 * std::numbers::pi * s / (steps / 2);
      const Eigen::Vector3d off = s <= steps / 2
                                      ? Eigen::Vector3d(R * std::sin(a), R * (1 - std::cos(a)), 0)
                                      : Eigen::Vector3d(R * std::sin(a), R * std::sin(2 * a), 0);
      pose.p_W = c0 + off;
      tyre.evaluate(pose, kLevel, 1e-3);
      const Eigen::Vector3d F = tangential_force(tyre);
      W_rig -= 0.5 * (F + Fprev).dot(pose.p_W - xprev);
      slid += law.sliding_count();
      tyre.commit(pose, kLevel, 1e-3);
      Fprev = F;
      xprev = pose.p_W;
    }
    const double dE = tangential_energy(tyre) - E0;
    const double W_ground = dE - W_rig;
    EXPECT_GT(slid, 100);
    EXPECT_LE(W_ground, 1e-6 * W_rig);
    EXPECT_LT(W_ground, -1e-3);  // dissipated (J)
  }
}

// ---------------------------------------------------------------------------------
// Jacobians against finite differences of the whole wrench.

void fd_jacobian(BeamTyre& tyre, const RimPose& pose, double dt, Eigen::Matrix4d& Jq,
                 Eigen::Matrix4d& Jv) {
  auto Q = [&](const RimPose& ps) {
    const BeamResult& r = tyre.evaluate(ps, kLevel, dt);
    return Eigen::Vector4d(r.F_W.x(), r.F_W.y(), r.F_W.z(), r.M_W.dot(ps.R_WC.col(1)));
  };
  const double hq = 1e-7, hv = 1e-6;
  for (int j = 0; j < 4; ++j) {
    RimPose a = pose, b = pose;
    if (j < 3) {
      a.p_W[j] += hq;
      b.p_W[j] -= hq;
    } else {
      a.phi_rad += hq;
      b.phi_rad -= hq;
    }
    Jq.col(j) = (Q(a) - Q(b)) / (2 * hq);
    a = pose;
    b = pose;
    if (j < 3) {
      a.v_W[j] += hv;
      b.v_W[j] -= hv;
    } else {
      a.omega_radps += hv;
      b.omega_radps -= hv;
    }
    Jv.col(j) = (Q(a) - Q(b)) / (2 * hv);
  }
}

TEST(KinematicLaw, VelocityJacobianIsExact) {
  const BeamTyreParams p = net(120, 3);
  BeamTyre tyre(p);
  FrictionParams f = law_params(FrictionLawKind::kinematic);
  f.radius = RollingRadius::loaded;
  KinematicLaw law(f, p, false);
  tyre.set_tangential_law(&law);
  RimPose pose = rolling(0.2935, 0.5, 1.1);
  pose.v_W.y() = 0.03;
  pose.phi_rad = 0.0123;  // off a symmetric element position
  Eigen::Matrix4d Jq, Jv;
  fd_jacobian(tyre, pose, 1e-3, Jq, Jv);
  BeamJacobian jac;
  tyre.evaluate(pose, kLevel, 1e-3, &jac);
  const double scale = Jv.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 10.0);
  EXPECT_LT((jac.dQ_dv - Jv).cwiseAbs().maxCoeff(), 1e-5 * scale) << jac.dQ_dv << "\n\n" << Jv;
}

TEST(StickSlipLaw, PositionJacobianMatchesFiniteDifferences) {
  // The law's part of the Jacobian (with law minus without, the radial part is the
  // same) against differences of the net-carried tangential wrench. The stuck-patch
  // stiffness uses the uniform-response estimate (friction_patch.h) and the sliding
  // elements' force direction is held fixed (it turns with the trial force in fact), so
  // the estimate is only good to 30 %: enough for Newton, whose iteration matrix is
  // dominated by M / (beta dt^2) at the thesis step.
  const BeamTyreParams p = net(120, 3);
  BeamTyre tyre(p);
  FrictionParams f = law_params(FrictionLawKind::stick_slip);
  StickSlipLaw law(f, p);
  tyre.set_tangential_law(&law);
  RimPose pose = rolling(0.293, 0.5, 0.6);  // hard braking: the rear of the patch slides
  pose.v_W.y() = 0.02;
  roll(tyre, pose, 2e-3, 200);  // a developed patch, its rear sliding
  // The next step's trial state: the sliding elements are clearly outside the cone (at
  // the committed state they sit exactly on it, a kink of the wrench).
  pose.p_W += 2e-3 * pose.v_W;
  pose.phi_rad += 2e-3 * pose.omega_radps;
  auto Qt = [&](const RimPose& ps) {
    tyre.evaluate(ps, kLevel, 2e-3);
    Eigen::Vector4d q = Eigen::Vector4d::Zero();
    q.head<3>() = tangential_force(tyre);
    for (int e : tyre.contact_elements()) {
      q[3] += tyre.net_force_N(Dir::theta, e) * (p.r_ref_m + tyre.u_m(Dir::r, e));
    }
    return q;
  };
  Eigen::Matrix4d Jq;
  const double h = 1e-7;
  for (int j = 0; j < 4; ++j) {
    RimPose a = pose, b = pose;
    if (j < 3) {
      a.p_W[j] += h;
      b.p_W[j] -= h;
    } else {
      a.phi_rad += h;
      b.phi_rad -= h;
    }
    Jq.col(j) = (Qt(a) - Qt(b)) / (2 * h);
  }
  BeamJacobian with, without;
  tyre.evaluate(pose, kLevel, 2e-3, &with);
  EXPECT_GT(law.sliding_count(), 0);
  tyre.set_tangential_law(nullptr);
  tyre.evaluate(pose, kLevel, 2e-3, &without);
  tyre.set_tangential_law(&law);
  const Eigen::Matrix4d J = with.dQ_dq - without.dQ_dq;
  // Rows F_x, F_y, T_spin; columns x, y, z, phi (the F_z row is dominated by the radial
  // part, which this test leaves out).
  const double scale = Jq.cwiseAbs().maxCoeff();
  for (int i : {0, 1, 3})
    for (int j = 0; j < 4; ++j) {
      SCOPED_TRACE(testing::Message() << "dQ" << i << "/dq" << j);
      EXPECT_NEAR(J(i, j), Jq(i, j), std::max(0.3 * std::abs(Jq(i, j)), 0.02 * scale))
          << J << "\n\n"
          << Jq;
    }
  EXPECT_TRUE(with.dQ_dv.isZero());  // stick forces depend on positions only
}

}  // namespace
}  // namespace bt::beamtire
