// Wheel slip for the kinematic friction laws (thesis eqs 3.19-3.21, docs/friction.md),
// written so that it has no division by zero and no jump at sign changes of v and
// omega.
//
// With the contact frame x_H = normalize(y_C x n), y_H = n x x_H (TYDEX W), the hub
// velocity components V_x, V_y along them and the rolling radius r, the contact point
// of a rim that rolls without deforming moves over the ground with the slip velocity
//     V_sx = V_x - r omega,   V_sy = V_y.
// The slips are the slip velocity over the reference speed
//     D = max(|V_x|, |r omega|, |V_s|, v_reg),
//     kappa = -V_sx / D    (longitudinal, > 0 driving, TYDEX sign, docs/friction.md),
//     s_y   =  V_sy / D    (lateral, = tan(alpha) for free rolling and |alpha| < 45 deg).
// For v, r omega > 0 this is exactly the thesis's slip: braking (v > r omega)
// s = 1 - r omega / v = -kappa, driving (r omega > v) s = 1 - v / (r omega) = kappa.
// When v and omega have opposite signs |V_s| >= max(|V_x|, |r omega|), so |kappa| = 1
// (the thesis's +-1 limit) without a clamp. At exact standstill (V_s = 0) both slips are
// 0; below v_reg they are the slip speed over v_reg, continuous and bounded by 1.
#pragma once

#include <Eigen/Core>

namespace bt::beamtire {

struct WheelSlip {
  Eigen::Vector3d x_H = Eigen::Vector3d::UnitX();  // forward along the road
  Eigen::Vector3d y_H = Eigen::Vector3d::UnitY();  // lateral, in the road plane
  double r_m = 0.0;                                // (m) rolling radius used
  double Vx_mps = 0.0, Vy_mps = 0.0;               // (m/s) hub velocity along x_H, y_H
  double Vsx_mps = 0.0, Vsy_mps = 0.0;             // (m/s) slip velocity
  double D_mps = 0.0;                              // (m/s) reference speed
  double kappa = 0.0;                              // (-) longitudinal slip
  double sy = 0.0;                                 // (-) lateral slip
  // Derivatives with respect to the hub velocity (world), the spin rate and r.
  Eigen::Vector3d dkappa_dv = Eigen::Vector3d::Zero();
  double dkappa_domega = 0.0, dkappa_dr = 0.0;
  Eigen::Vector3d dsy_dv = Eigen::Vector3d::Zero();
  double dsy_domega = 0.0, dsy_dr = 0.0;
};

// y_C: spin axis; n: ground normal (unit); r_m: rolling radius (> 0); v_reg > 0.
WheelSlip wheel_slip(const Eigen::Vector3d& hub_v_W, double omega_radps, const Eigen::Vector3d& y_C,
                     const Eigen::Vector3d& n, double r_m, double v_reg_mps);

}  // namespace bt::beamtire
