// The beam tyre against closed forms, independent sums and identities.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "beamtire/beam_tyre.h"
#include "tests/beamtire/drum_ground.h"

namespace bt::beamtire {
namespace {

constexpr double kPi = std::numbers::pi;

using test::DrumGround;

BeamTyreParams thesis(int nc, int nl) {
  BeamTyreParams p;
  p.n_circ = nc;
  p.n_lat = nl;
  return p;  // defaults are the thesis values (docs/scenario-reference.md)
}

RimPose hub_at(double height_m) {
  RimPose pose;
  pose.p_W = Eigen::Vector3d(0.0, 0.0, height_m);
  return pose;
}

const contact::PlaneGround kLevel(Eigen::Vector3d::UnitZ(), 0.0);

// N_c N_l is formed in 64 bits: 1e8 x 1e5 (1e13, which wraps in int) is refused by
// validate() before any array is sized, not turned into a small or negative count.
TEST(BeamTyre, ElementCountIn64BitsAndCappedAtTheIntIndex) {
  BeamTyreParams p;
  p.n_circ = 100'000'000;
  p.n_lat = 100'000;
  EXPECT_EQ(p.element_count(), 10'000'000'000'000LL);
  try {
    validate(p);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("n_circ x n_lat = 10000000000000 elements is more than "
                                         "the 2147483647"),
              std::string::npos)
        << e.what();
  }
  p.n_lat = 21;  // 2.1e9: still within int
  EXPECT_NO_THROW(validate(p));
}

TEST(BeamTyre, UniformRadialCompressionGivesNkDelta) {
  const BeamTyreParams p = thesis(60, 4);
  BeamTyre tyre(p);
  const double delta = 0.004;
  const DrumGround drum(p.r_ref_m - delta);
  const BeamResult& r = tyre.evaluate(hub_at(1.0), drum, 0.0);
  ASSERT_EQ(r.patch.n_contact, 240);
  double sum = 0.0;
  for (int e = 0; e < tyre.size(); ++e) {
    EXPECT_NEAR(tyre.force_N(Dir::r, e), -p.k.r_axial_Npm * delta, 1e-9);
    sum += -tyre.force_N(Dir::r, e);
  }
  EXPECT_NEAR(sum, 240 * p.k.r_axial_Npm * delta, 1e-7);
  EXPECT_LT(r.F_W.norm(), 1e-8);  // a uniform squeeze has no resultant
  EXPECT_LT(r.M_W.norm(), 1e-8);
}

TEST(BeamTyre, SingleElementWithOnlyAnchorsIsItsOwnSpring) {
  BeamTyreParams p = thesis(60, 1);
  p.k.theta_lateral_Npm = 0.0;  // radial direction decoupled from neighbours
  p.k.z_lateral_Npm = 0.0;
  BeamTyre tyre(p);
  // Element 15 is at the bottom (psi = pi/2); the next ones are r(1 - cos 6deg) = 1.7 mm
  // higher, so a 1 mm deflection loads element 15 only.
  const double delta = 0.001;
  const BeamResult& r = tyre.evaluate(hub_at(p.r_ref_m - delta), kLevel, 0.0);
  ASSERT_EQ(r.patch.n_contact, 1);
  EXPECT_EQ(tyre.contact_elements()[0], 15);
  EXPECT_NEAR(r.F_W.z(), p.k.r_axial_Npm * delta, 1e-9);
  EXPECT_NEAR(r.F_W.x(), 0.0, 1e-9);
  EXPECT_NEAR(r.patch.loaded_radius_m, p.r_ref_m - delta, 1e-12);
  // Its neighbours do not move at all.
  EXPECT_EQ(tyre.u_m(Dir::r, 14), 0.0);
  EXPECT_EQ(tyre.u_m(Dir::r, 16), 0.0);
}

TEST(BeamTyre, SingleElementInCoupledRingFeelsInverseGreenFunction) {
  BeamTyreParams p = thesis(60, 1);
  p.k.theta_lateral_Npm = 2000.0;  // strong coupling so the neighbours matter
  BeamTyre tyre(p);
  const double delta = 0.001;
  const BeamResult& r = tyre.evaluate(hub_at(p.r_ref_m - delta), kLevel, 0.0);
  ASSERT_EQ(r.patch.n_contact, 1);
  const double k = 2000.0, s = 5000.0;
  const double a = std::acosh(1.0 + s / (2.0 * k));
  const double g0 = std::cosh(a * 30.0) / (2.0 * k * std::sinh(a) * std::sinh(30.0 * a));
  EXPECT_NEAR(r.F_W.z(), delta / g0, 1e-6 * delta / g0);
  // Neighbour displacement follows the chain's decay.
  const double g1 = std::cosh(a * 29.0) / (2.0 * k * std::sinh(a) * std::sinh(30.0 * a));
  EXPECT_NEAR(tyre.u_m(Dir::r, 16), -delta * g1 / g0, 1e-9);
}

// Independent load of a plane: with negligible neighbour springs every element with
// ray penetration d = r_ref - h / sin(psi) stores k d^2 / 2, and the vertical load is
// -dU/dh = sum k d / sin(psi) (the frictionless reaction along the plane normal).
double independent_plane_load(const BeamTyreParams& p, double h) {
  double Fz = 0.0;
  for (int i = 0; i < p.n_circ; ++i) {
    const double psi = 2.0 * kPi * i / p.n_circ;
    const double down = std::sin(psi);
    if (down <= 0.0) continue;
    const double d = p.r_ref_m - h / down;
    if (d > 0.0) Fz += p.n_lat * p.k.r_axial_Npm * d / down;
  }
  return Fz;
}

TEST(BeamTyre, PlaneLoadMatchesIndependentSumWhenNeighboursNegligible) {
  BeamTyreParams p = thesis(360, 3);
  p.k.theta_lateral_Npm = 1e-6;
  p.k.z_lateral_Npm = 1e-6;
  BeamTyre tyre(p);
  for (double defl : {0.002, 0.01, 0.02}) {
    const double h = p.r_ref_m - defl;
    const BeamResult& r = tyre.evaluate(hub_at(h), kLevel, 0.0);
    const double expect = independent_plane_load(p, h);
    EXPECT_NEAR(r.F_W.z(), expect, 1e-6 * expect) << defl;
    EXPECT_NEAR(r.patch.load_N, expect, 1e-6 * expect);
    EXPECT_NEAR(r.F_W.x(), 0.0, 1e-6 * expect);
  }
}

TEST(BeamTyre, DistributedStiffnessConvergesUnderRefinement) {
  // One physical tyre: the thesis's 1080-element stiffnesses as distributed values.
  const BeamTyreParams base = thesis(360, 3);
  const DistributedStiffness dist = to_distributed(base.k, base);
  auto load = [&](int nc, int nl, double defl) {
    BeamTyreParams p = base;
    p.n_circ = nc;
    p.n_lat = nl;
    p.k = to_element(dist, p);
    BeamTyre tyre(p);
    return tyre.evaluate(hub_at(p.r_ref_m - defl), kLevel, 0.0).F_W.z();
  };
  for (double defl : {0.008, 0.015}) {
    const double f1 = load(360, 3, defl), f4 = load(720, 6, defl), f16 = load(1440, 12, defl);
    EXPECT_NEAR(f4, f1, 0.01 * f4) << defl;
    EXPECT_NEAR(f16, f4, 0.01 * f16) << defl;
    EXPECT_LT(std::abs(f16 - f4), std::abs(f4 - f1) + 1e-3 * f16);
  }
}

TEST(BeamTyre, VerticalPressIsSymmetric) {
  const BeamTyreParams p = thesis(60, 4);
  BeamTyre tyre(p);
  const BeamResult& r = tyre.evaluate(hub_at(p.r_ref_m - 0.015), kLevel, 0.0);
  ASSERT_GT(r.patch.n_contact, 8);
  const double Fz = r.F_W.z();
  EXPECT_GT(Fz, 0.0);
  EXPECT_NEAR(r.F_W.x(), 0.0, 1e-9 * Fz);
  EXPECT_NEAR(r.F_W.y(), 0.0, 1e-9 * Fz);
  EXPECT_LT(r.M_W.norm(), 1e-9 * Fz);
  EXPECT_NEAR(r.patch.p_cop_W.x(), 0.0, 1e-9);
  EXPECT_NEAR(r.patch.p_cop_W.y(), 0.0, 1e-9);
  // Element forces mirror about the bottom column (15) and the mid-width.
  for (int k = 0; k < 15; ++k)
    for (int j = 0; j < 4; ++j) {
      const int a = (15 + k) * 4 + j, b = (15 - k) * 4 + (3 - j);
      EXPECT_NEAR(tyre.force_N(Dir::r, a), tyre.force_N(Dir::r, b), 1e-9 * Fz) << k << "," << j;
      EXPECT_EQ(tyre.in_contact(a), tyre.in_contact(b));
    }
}

// A friction stand-in: prescribes the same displacement on every contact element.
class UniformLaw final : public TangentialLaw {
 public:
  UniformLaw(TangentialMode m, double v_theta, double v_z) : mode_(m), v_{v_theta, v_z} {}
  void apply(TangentialSolve& s) override {
    const int n = s.count();
    std::vector<TangentialMode> mode(static_cast<std::size_t>(n), mode_);
    for (int d = 0; d < 2; ++d) {
      std::vector<double> value(static_cast<std::size_t>(n), v_[d]);
      s.solve(static_cast<Dir>(d), mode.data(), value.data(), nullptr, nullptr);
    }
  }

 private:
  TangentialMode mode_;
  double v_[2];
};

TEST(BeamTyre, TangentialApiUniformDisplacementAndForce) {
  const BeamTyreParams p = thesis(60, 4);
  const double delta = 0.003;
  const DrumGround drum(p.r_ref_m - delta);
  {
    BeamTyre tyre(p);
    UniformLaw law(TangentialMode::displacement, 0.002, -0.001);
    tyre.set_tangential_law(&law);
    const BeamResult& r = tyre.evaluate(hub_at(1.0), drum, 0.0);
    // Uniform displacement: connecting beams unstrained, each element k_r,lat u.
    for (int e = 0; e < tyre.size(); ++e) {
      EXPECT_NEAR(tyre.force_N(Dir::theta, e), p.k.r_lateral_Npm * 0.002, 1e-9);
      EXPECT_NEAR(tyre.force_N(Dir::z, e), -p.k.r_lateral_Npm * 0.001, 1e-9);
    }
    // Spin torque: 240 elements x k u x contact radius (e_r x e_theta = +y_C);
    // lateral force 240 k u_z.
    const double T = r.M_W.dot(Eigen::Vector3d::UnitY());
    EXPECT_NEAR(T, 240 * p.k.r_lateral_Npm * 0.002 * (p.r_ref_m - delta), 1e-8);
    EXPECT_NEAR(r.F_W.y(), -240 * p.k.r_lateral_Npm * 0.001, 1e-8);
  }
  {
    BeamTyre tyre(p);
    UniformLaw law(TangentialMode::force, 0.5, 0.25);
    tyre.set_tangential_law(&law);
    tyre.evaluate(hub_at(1.0), drum, 0.0);
    for (int e = 0; e < tyre.size(); ++e) {
      EXPECT_NEAR(tyre.u_m(Dir::theta, e), 0.5 / p.k.r_lateral_Npm, 1e-12);
      EXPECT_NEAR(tyre.u_m(Dir::z, e), 0.25 / p.k.r_lateral_Npm, 1e-12);
    }
  }
}

// General pose: yawed, cambered, spun wheel on an inclined plane, with tangential
// displacements prescribed on part of the patch.
class PartLaw final : public TangentialLaw {
 public:
  void apply(TangentialSolve& s) override {
    const auto n = static_cast<std::size_t>(s.count());
    std::vector<TangentialMode> mode(n);
    std::vector<double> value(n);
    for (std::size_t k = 0; k < n; ++k) {
      const bool disp = k % 3 != 0;
      mode[k] = disp ? TangentialMode::displacement : TangentialMode::force;
      value[k] = disp ? 1e-3 * std::sin(0.3 * static_cast<double>(k)) : 0.2;
    }
    s.solve(Dir::theta, mode.data(), value.data(), nullptr, nullptr);
    for (std::size_t k = 0; k < n; ++k) value[k] = -0.5e-3;
    s.solve(Dir::z, mode.data(), value.data(), nullptr, nullptr);
  }
};

TEST(BeamTyre, ForceBalanceGroundForcesEqualRimWrench) {
  BeamTyreParams p = thesis(90, 5);
  p.k.theta_lateral_Npm = 400.0;
  BeamTyre tyre(p);
  PartLaw law;
  tyre.set_tangential_law(&law);
  const Eigen::Vector3d n = Eigen::Vector3d(0.1, -0.05, 1.0).normalized();
  const contact::PlaneGround slope(n, 0.0);
  RimPose pose;
  pose.p_W = Eigen::Vector3d(0.02, -0.01, 0.29);
  const double yaw = 0.2, camber = 0.05;
  const Eigen::Vector3d x_C(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d y_flat(-std::sin(yaw), std::cos(yaw), 0.0);
  const Eigen::Vector3d y_C =
      std::cos(camber) * y_flat + std::sin(camber) * Eigen::Vector3d::UnitZ();
  pose.R_WC.col(0) = x_C;
  pose.R_WC.col(1) = y_C;
  pose.R_WC.col(2) = x_C.cross(y_C);
  pose.phi_rad = 0.37;
  const BeamResult& r = tyre.evaluate(pose, slope, 0.0);
  ASSERT_GT(r.patch.n_contact, 20);

  // Recompute the resultant from the per-element outputs.
  Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
  double sum_d[3] = {0, 0, 0}, beam_d[3] = {0, 0, 0};
  for (int e = 0; e < tyre.size(); ++e) {
    Eigen::Vector3d er, et, ez;
    tyre.frame_W(e, er, et, ez);
    const double fr = tyre.force_N(Dir::r, e), ft = tyre.force_N(Dir::theta, e),
                 fz = tyre.force_N(Dir::z, e);
    if (!tyre.in_contact(e)) {
      EXPECT_EQ(fr, 0.0);
      EXPECT_EQ(ft, 0.0);
      EXPECT_EQ(fz, 0.0);
      continue;
    }
    EXPECT_LE(fr, 0.0);
    const Eigen::Vector3d Fe = fr * er + ft * et + fz * ez;
    // Contact point: on the element's ray, on the plane.
    const Eigen::Vector3d tip =
        tyre.tip_W(e) - tyre.u_m(Dir::theta, e) * et - tyre.u_m(Dir::z, e) * ez;
    EXPECT_NEAR(n.dot(tip), 0.0, 1e-12);
    F += Fe;
    M += (tip - pose.p_W).cross(Fe);
    sum_d[0] += tyre.net_force_N(Dir::theta, e);
    sum_d[1] += tyre.net_force_N(Dir::z, e);
    sum_d[2] += tyre.net_force_N(Dir::r, e);
    EXPECT_NEAR(tyre.net_force_N(Dir::r, e), fr, 1e-12 * std::abs(fr));
    EXPECT_LT((tyre.ground_force_W(e) - Fe).norm(), 1e-12 * Fe.norm());
  }
  // Radial beams over the whole net (the rim side of the balance).
  for (int e = 0; e < tyre.size(); ++e) {
    Eigen::Vector3d er, et, ez;
    tyre.frame_W(e, er, et, ez);
    const double br = -tyre.radial_beam_force_N(e);
    const double bt_ = -p.k.r_lateral_Npm * tyre.u_m(Dir::theta, e);
    const double bz = -p.k.r_lateral_Npm * tyre.u_m(Dir::z, e);
    beam_d[0] += bt_;
    beam_d[1] += bz;
    beam_d[2] += br;
  }
  const double scale = r.F_W.norm();
  EXPECT_LT((F - r.F_W).norm(), 1e-12 * scale);
  EXPECT_LT((M - r.M_W).norm(), 1e-12 * scale);
  // Scalar balance per direction: ground forces = minus the radial-beam forces on the
  // tips (massless tread), up to the Green's-function truncation.
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(sum_d[d], -beam_d[d], 1e-7 * scale) << d;
  // TYDEX W: same wrench moved to the centre of pressure.
  const Eigen::Vector3d M_cop = r.M_W + (pose.p_W - r.patch.p_cop_W).cross(r.F_W);
  EXPECT_LT((r.R_WH * r.F_H - r.F_W).norm(), 1e-12 * scale);
  EXPECT_LT((r.R_WH * r.M_H - M_cop).norm(), 1e-12 * scale);
  EXPECT_NEAR(r.R_WH.col(2).dot(n), 1.0, 1e-12);
  EXPECT_NEAR(r.R_WH.col(0).dot(y_C), 0.0, 1e-12);
}

TEST(BeamTyre, FreeElementsAreInForceBalance) {
  // Check (3.18) at every element outside the contact set with an independent stencil.
  BeamTyreParams p = thesis(72, 4);
  p.k.theta_lateral_Npm = 800.0;
  p.k.z_lateral_Npm = 300.0;
  BeamTyre tyre(p);
  tyre.evaluate(hub_at(p.r_ref_m - 0.02), kLevel, 0.0);
  const int nc = 72, nl = 4;
  auto u = [&](int i, int j) { return tyre.u_m(Dir::r, ((i + nc) % nc) * nl + j); };
  double fmax = 0.0;
  for (int e = 0; e < tyre.size(); ++e) fmax = std::max(fmax, -tyre.force_N(Dir::r, e));
  for (int i = 0; i < nc; ++i)
    for (int j = 0; j < nl; ++j) {
      if (tyre.in_contact(i * nl + j)) continue;
      double F = p.k.theta_lateral_Npm * (u(i - 1, j) - u(i, j)) +
                 p.k.theta_lateral_Npm * (u(i + 1, j) - u(i, j)) - p.k.r_axial_Npm * u(i, j);
      if (j > 0) F += p.k.z_lateral_Npm * (u(i, j - 1) - u(i, j));
      if (j < nl - 1) F += p.k.z_lateral_Npm * (u(i, j + 1) - u(i, j));
      EXPECT_NEAR(F, 0.0, 1e-8 * fmax) << i << "," << j;
      // Free elements never penetrate: their tips stay above the plane.
      EXPECT_GE(tyre.tip_W(i * nl + j).z(), -1e-12);
    }
}

TEST(BeamTyre, JacobianMatchesFiniteDifferences) {
  const BeamTyreParams p = thesis(360, 3);
  BeamTyre tyre(p);
  RimPose pose = hub_at(p.r_ref_m - 0.012);
  pose.phi_rad = 0.3 * 2.0 * kPi / 360;  // not symmetric
  BeamJacobian jac;
  tyre.evaluate(pose, kLevel, 0.0, &jac);
  const double h = 1e-6;
  for (int q = 0; q < 3; ++q) {
    RimPose a = pose, b = pose;
    a.p_W[q] += h;
    b.p_W[q] -= h;
    const Eigen::Vector3d Fa = tyre.evaluate(a, kLevel, 0.0).F_W;
    const Eigen::Vector3d Fb = tyre.evaluate(b, kLevel, 0.0).F_W;
    const Eigen::Vector3d fd = (Fa - Fb) / (2 * h);
    // A'_CC overestimates the patch stiffness only at the patch edge: ~1e-4 here.
    // (Rows x, z of the translation columns; FullJacobianMatchesFiniteDifferences
    // checks all 16 entries.)
    EXPECT_NEAR(jac.dQ_dq(2, q), fd.z(), 1e-3 * std::abs(jac.dQ_dq(2, 2))) << q;
    EXPECT_NEAR(jac.dQ_dq(0, q), fd.x(), 1e-3 * std::abs(jac.dQ_dq(2, 2))) << q;
  }
  EXPECT_LT(jac.dQ_dq(2, 2), 0.0);  // pushing the hub down raises the load
}

// Q = (F_x, F_y, F_z, T_spin) of an evaluation, T_spin about y_C.
Eigen::Vector4d generalized_force(BeamTyre& tyre, const RimPose& pose, const contact::Ground& g) {
  const BeamResult& r = tyre.evaluate(pose, g, 0.0);
  Eigen::Vector4d Q;
  Q << r.F_W, pose.R_WC.col(1).dot(r.M_W);
  return Q;
}

// All 16 entries of dQ/dq = d(F_x, F_y, F_z, T_spin)/d(x, y, z, phi) against central
// differences of the evaluation, on level and inclined ground, spun and yawed. The
// analytic Jacobian uses A'_CC (neighbours outside the patch held at zero), stiffer
// than the true Schur complement only through the patch-edge elements; with the
// thesis stiffnesses (k_c << k_0) that is about 1e-4 of k_zz. Each entry must agree
// to 1e-4 of its unit scale (N/m, N/rad, N m/m, N m/rad: k, k r, k r, k r^2 with k the
// translational stiffness) plus 1 % of itself. The first version of the phi column
// missed the turning lever arm of N n and d(1/|n.e_r|)/dphi and gave dT/dphi =
// -865 N m/rad for +38 (1e-2 of k r^2); the older test below never looked at the
// torque row or the phi column. A frictionless net is conservative (Q = -dU/dq), so
// dQ/dq is also symmetric.
void expect_jacobian_matches(const RimPose& pose, const contact::Ground& g, const char* what) {
  const BeamTyreParams p = thesis(360, 3);
  BeamTyre tyre(p);
  BeamJacobian jac;
  tyre.evaluate(pose, g, 0.0, &jac);
  const Eigen::Matrix4d J = jac.dQ_dq;
  Eigen::Matrix4d fd;
  for (int q = 0; q < 4; ++q) {
    const double h = q < 3 ? 1e-6 : 1e-6 / p.r_ref_m;
    RimPose a = pose, b = pose;
    if (q < 3) {
      a.p_W[q] += h;
      b.p_W[q] -= h;
    } else {
      a.phi_rad += h;
      b.phi_rad -= h;
    }
    fd.col(q) = (generalized_force(tyre, a, g) - generalized_force(tyre, b, g)) / (2 * h);
  }
  const double k = std::abs(fd(2, 2)) + std::abs(fd.block<3, 3>(0, 0).norm());
  const double r = p.r_ref_m;
  for (int i = 0; i < 4; ++i)
    for (int q = 0; q < 4; ++q) {
      const double scale = k * (i == 3 ? r : 1.0) * (q == 3 ? r : 1.0);
      EXPECT_NEAR(J(i, q), fd(i, q), 1e-4 * scale + 0.01 * std::abs(fd(i, q)))
          << what << " entry (" << i << ", " << q << ")";
      EXPECT_NEAR(J(i, q), J(q, i), 1e-6 * scale) << what << " symmetry (" << i << ", " << q << ")";
    }
}

TEST(BeamTyre, FullJacobianMatchesFiniteDifferences) {
  RimPose level;
  level.p_W = Eigen::Vector3d(0.0, 0.0, 0.295);
  level.phi_rad = 0.0021;
  expect_jacobian_matches(level, kLevel, "level");

  // Spun by a fraction of a spacing and yawed, over a plane inclined 8 degrees about
  // an axis oblique to the wheel.
  RimPose tilted;
  tilted.phi_rad = 1.234;
  tilted.R_WC = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d n =
      Eigen::AngleAxisd(8.0 * kPi / 180.0, Eigen::Vector3d(1.0, 2.0, 0.0).normalized()) *
      Eigen::Vector3d::UnitZ();
  const contact::PlaneGround slope(n, 0.0);
  tilted.p_W = 0.296 * n;
  expect_jacobian_matches(tilted, slope, "inclined");
}

TEST(BeamTyre, KelvinVoigtDamperFirstStepAndRelaxation) {
  BeamTyreParams p = thesis(60, 1);
  p.k.theta_lateral_Npm = 0.0;
  p.k.z_lateral_Npm = 0.0;
  p.damping_r_Nspm = 20.0;
  BeamTyre tyre(p);
  const double delta = 0.001, dt = 0.001;
  const RimPose pose = hub_at(p.r_ref_m - delta);
  // Backward Euler from rest: the element is held at -delta, the damper sees a jump.
  double F = tyre.evaluate(pose, kLevel, dt).F_W.z();
  EXPECT_NEAR(F, (p.k.r_axial_Npm + p.damping_r_Nspm / dt) * delta, 1e-9);
  tyre.commit(pose, kLevel, dt);
  F = tyre.evaluate(pose, kLevel, dt).F_W.z();
  EXPECT_NEAR(F, p.k.r_axial_Npm * delta, 1e-9);  // no further motion: spring only
  // Lift the hub: the free element relaxes at the rate k / (k + c/dt) per step.
  const RimPose up = hub_at(1.0);
  double u_prev = -delta;
  for (int s = 0; s < 5; ++s) {
    tyre.evaluate(up, kLevel, dt);
    const double u = tyre.u_m(Dir::r, 15);
    EXPECT_NEAR(u, u_prev * (p.damping_r_Nspm / dt) / (p.k.r_axial_Npm + p.damping_r_Nspm / dt),
                1e-15);
    tyre.commit(up, kLevel, dt);
    u_prev = u;
  }
}

TEST(BeamTyre, TrialEvaluationsLeaveNoTrace) {
  // Newton evaluates trial states in any order: the result at a pose must not depend on
  // what was evaluated before (warm starts and stale windows included), e.g. after
  // rolling the patch half way round the wheel and back.
  BeamTyreParams p = thesis(180, 5);
  p.k.theta_lateral_Npm = 1500.0;  // long-range coupling: wide halo
  p.k.z_lateral_Npm = 700.0;
  BeamTyre fresh(p), used(p);
  RimPose a = hub_at(p.r_ref_m - 0.012);
  a.phi_rad = 0.1;
  const BeamResult ra = fresh.evaluate(a, kLevel, 0.0);
  RimPose b = a;
  for (int k = 0; k < 90; ++k) {
    b.phi_rad += 0.035;
    b.p_W.z() = p.r_ref_m - 0.012 + 0.004 * std::sin(0.2 * k);
    used.evaluate(b, kLevel, 0.0);
  }
  const BeamResult rb = used.evaluate(a, kLevel, 0.0);
  EXPECT_NEAR(rb.F_W.z(), ra.F_W.z(), 1e-9 * ra.F_W.z());
  EXPECT_NEAR(rb.F_W.x(), ra.F_W.x(), 1e-9 * ra.F_W.z());
  EXPECT_EQ(rb.patch.n_contact, ra.patch.n_contact);
  for (int e = 0; e < fresh.size(); ++e) {
    EXPECT_NEAR(used.u_m(Dir::r, e), fresh.u_m(Dir::r, e), 1e-12) << e;
    EXPECT_EQ(used.in_contact(e), fresh.in_contact(e)) << e;
  }
}

TEST(BeamTyre, CullsSectorsRaysScaleWithPatch) {
  const BeamTyreParams p = thesis(3600, 3);
  BeamTyre tyre(p);
  const BeamResult& r = tyre.evaluate(hub_at(p.r_ref_m - 0.01), kLevel, 0.0);
  EXPECT_GT(r.patch.n_contact, 0);
  // Rays: the candidates plus at most one culling leaf (4 columns) at each patch end.
  EXPECT_LE(r.rays, r.candidates + 2 * 4 * p.n_lat);
  EXPECT_LT(r.rays, tyre.size() / 10);
  EXPECT_LT(r.window_columns, 3600 / 10);
  EXPECT_LE(tyre.state_bytes() / static_cast<std::size_t>(tyre.size()), 256u);
}

}  // namespace
}  // namespace bt::beamtire
