// The spring tyre against its closed form F_z = max(k delta + c delta_dot, 0), the
// direction of the force on inclined ground, and its analytic Jacobian against
// central finite differences.
#include "engine/tyre_spring.h"

#include <gtest/gtest.h>

#include <cmath>

namespace bt::engine {
namespace {

SpringTyreParams params() {
  SpringTyreParams p;
  p.unloaded_radius_m = 0.305;
  p.stiffness_Npm = 2.0e5;
  p.damping_Nspm = 800.0;
  return p;
}

TEST(SpringTyre, VerticalLawOnLevelGround) {
  SpringTyre tyre(params());
  contact::PlaneGround ground(Eigen::Vector3d::UnitZ(), 0.0);
  RimState rim;
  rim.p_W = Eigen::Vector3d(1.0, 2.0, 0.300);
  rim.v_W = Eigen::Vector3d(0.0, 0.0, -0.1);
  TyreOutput out;
  tyre.evaluate(rim, ground, {}, out, nullptr);
  const double Fz = 2.0e5 * 0.005 + 800.0 * 0.1;
  EXPECT_TRUE(out.in_contact);
  EXPECT_NEAR(out.F_H.z(), Fz, 1e-9);
  EXPECT_NEAR((out.F_W - Eigen::Vector3d(0, 0, Fz)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(out.M_W.norm(), 0.0, 1e-9);
  EXPECT_NEAR(out.loaded_radius_m, 0.300, 1e-12);
  EXPECT_NEAR((out.p_contact_W - Eigen::Vector3d(1.0, 2.0, 0.0)).norm(), 0.0, 1e-12);
}

TEST(SpringTyre, GroundCannotPullAndFreeWheelCarriesNothing) {
  SpringTyre tyre(params());
  contact::PlaneGround ground(Eigen::Vector3d::UnitZ(), 0.0);
  RimState rim;
  rim.p_W = Eigen::Vector3d(0.0, 0.0, 0.300);
  rim.v_W = Eigen::Vector3d(0.0, 0.0, 2.0);  // leaving fast: k delta + c delta_dot < 0
  TyreOutput out;
  tyre.evaluate(rim, ground, {}, out, nullptr);
  EXPECT_TRUE(out.in_contact);
  EXPECT_EQ(out.F_W.norm(), 0.0);
  rim.p_W.z() = 0.31;
  rim.v_W.setZero();
  tyre.evaluate(rim, ground, {}, out, nullptr);
  EXPECT_FALSE(out.in_contact);
  EXPECT_EQ(out.F_W.norm(), 0.0);
}

TEST(SpringTyre, LockedWheelPulledForwardHasSlipMinusOne) {
  SpringTyre tyre(params());
  contact::PlaneGround ground(Eigen::Vector3d::UnitZ(), 0.0);
  RimState rim;
  rim.p_W = Eigen::Vector3d(0.0, 0.0, 0.300);
  rim.v_W = Eigen::Vector3d(0.5, 0.0, 0.0);
  TyreOutput out;
  tyre.evaluate(rim, ground, {}, out, nullptr);
  EXPECT_NEAR(out.slip, -1.0, 1e-12);
  rim.omega_radps = 0.5 / 0.300;  // free rolling at the loaded radius
  tyre.evaluate(rim, ground, {}, out, nullptr);
  EXPECT_NEAR(out.slip, 0.0, 1e-12);
  // Steered left by 5 degrees while moving along +x: positive slip angle.
  rim.yaw_rad = 5.0 * M_PI / 180.0;
  tyre.evaluate(rim, ground, {}, out, nullptr);
  EXPECT_NEAR(out.slip_angle_rad, 5.0 * M_PI / 180.0, 1e-12);
}

TEST(SpringTyre, ForceAlongNormalOfInclinedGround) {
  SpringTyre tyre(params());
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, 0.0, 1.0).normalized();
  contact::PlaneGround ground(n, 0.0);
  RimState rim;
  rim.p_W = Eigen::Vector3d(0.0, 0.0, 0.300);
  TyreOutput out;
  tyre.evaluate(rim, ground, {}, out, nullptr);
  ASSERT_GT(out.F_H.z(), 0.0);
  EXPECT_NEAR(out.F_W.normalized().dot(n), 1.0, 1e-12);
  // The downward ray from height 0.3 m meets the plane through the origin at
  // t = (n . p) / (n . z_C) = 0.3 m whatever the tilt about y.
  const double t = 0.300;
  EXPECT_NEAR(out.loaded_radius_m, t, 1e-12);
  EXPECT_NEAR(out.F_H.z(), 2.0e5 * (0.305 - t), 1e-6);
  // The force acts at the contact point: the moment about the hub is r x F.
  EXPECT_NEAR((out.M_W - (out.p_contact_W - rim.p_W).cross(out.F_W)).norm(), 0.0, 1e-9);
}

// The rim at generalized coordinates q = (x, y, z, phi) and their rates v.
RimState rim_at(const Eigen::Vector4d& q, const Eigen::Vector4d& v, double yaw, double camber) {
  RimState rim;
  rim.p_W = q.head<3>();
  rim.phi_rad = q[3];
  rim.v_W = v.head<3>();
  rim.omega_radps = v[3];
  rim.yaw_rad = yaw;
  rim.camber_rad = camber;
  return rim;
}

// Generalized forces Q = (F_x, F_y, F_z, T_spin) as the rig forms them.
Eigen::Vector4d generalized(SpringTyre& tyre, const contact::Ground& g, const Eigen::Vector4d& q,
                            const Eigen::Vector4d& v, double yaw, double camber) {
  const RimState rim = rim_at(q, v, yaw, camber);
  TyreOutput out;
  tyre.evaluate(rim, g, {}, out, nullptr);
  const Eigen::Vector3d y_C = wheel_frame(yaw, camber).col(1);
  return Eigen::Vector4d(out.F_W.x(), out.F_W.y(), out.F_W.z(), out.M_W.dot(y_C));
}

TEST(SpringTyre, AnalyticJacobianMatchesFiniteDifferences) {
  SpringTyre tyre(params());
  const contact::PlaneGround ground(Eigen::Vector3d(0.15, -0.1, 1.0), 0.01);
  const double yaw = 0.2, camber = 0.1;
  const Eigen::Vector4d q(0.1, -0.05, 0.29, 0.3), v(0.4, 0.1, -0.2, 1.0);
  const RimState rim = rim_at(q, v, yaw, camber);
  TyreOutput out;
  TyreJacobian jac;
  tyre.evaluate(rim, ground, {}, out, &jac);
  ASSERT_TRUE(jac.valid);
  ASSERT_GT(out.F_H.z(), 100.0);
  const double h = 1e-7;
  for (int j = 0; j < 4; ++j) {
    const Eigen::Vector4d e = Eigen::Vector4d::Unit(j) * h;
    const Eigen::Vector4d dq = (generalized(tyre, ground, q + e, v, yaw, camber) -
                                generalized(tyre, ground, q - e, v, yaw, camber)) /
                               (2 * h);
    const Eigen::Vector4d dv = (generalized(tyre, ground, q, v + e, yaw, camber) -
                                generalized(tyre, ground, q, v - e, yaw, camber)) /
                               (2 * h);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(jac.dQ_dq(i, j), dq[i], 1e-5 * (1.0 + std::abs(dq[i]))) << i << "," << j;
      EXPECT_NEAR(jac.dQ_dv(i, j), dv[i], 1e-5 * (1.0 + std::abs(dv[i]))) << i << "," << j;
    }
  }
  // The spin-torque row is not trivially zero on this tilted plane.
  EXPECT_GT(jac.dQ_dq.row(3).norm(), 1.0);
}

}  // namespace
}  // namespace bt::engine
