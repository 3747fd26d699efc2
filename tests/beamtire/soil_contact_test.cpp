// The beam tyre on deformable soil (beamtire/soil_contact.h) against closed forms and
// identities: a rigid wheel pressed into Bekker soil, the evaluate/commit contract, and
// the Jacobian the rig's Newton iterations use.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "beamtire/beam_tyre.h"
#include "beamtire/friction_params.h"
#include "contact/ground.h"
#include "terrain/soil_grid.h"
#include "terrain/soil_presets.h"

namespace bt::beamtire {
namespace {

// A wheel whose tread does not deform against soil: K_r = 1e10 N/m^3 per tread area.
BeamTyreParams rigid_wheel(int nc, int nl) {
  BeamTyreParams p;
  p.n_circ = nc;
  p.n_lat = nl;
  p.r_ref_m = 0.305;
  p.r_rim_m = 0.2;
  p.width_m = 0.2;
  p.k.r_axial_Npm = 1e10 * p.h_circ_m() * p.h_lat_m();
  return p;
}

// Bekker's statically pressed rigid wheel of radius R, width b (independent quadrature):
// W(z0) = b * integral over the chord of k (z0 - (R - sqrt(R^2 - x^2)))^n dx.
double pressed_load(double R, double b, double k, double n, double z0) {
  const double L = std::sqrt(2.0 * R * z0 - z0 * z0);
  const int m = 20000;
  double sum = 0.0;
  for (int i = 0; i < m; ++i) {
    const double x = -L + (i + 0.5) * 2.0 * L / m;
    const double z = z0 - (R - std::sqrt(R * R - x * x));
    if (z > 0.0) sum += std::pow(z, n);
  }
  return b * k * sum * 2.0 * L / m;
}

RimPose pose_at(double z, double vz = 0.0) {
  RimPose ps;
  ps.p_W = Eigen::Vector3d(0.0, 0.0, z);
  ps.v_W = Eigen::Vector3d(0.0, 0.0, vz);
  return ps;
}

// A rigid wheel of 360 x 4 elements pressed slowly (0.5 mm per accepted step) to 30 mm;
// returns the worst |F_z / W - 1| for z0 >= 10 mm.
double press(const char* preset, double cell_m) {
  terrain::SoilParams sp = *terrain::find_soil_preset(preset);
  sp.damping_Pa_s_per_m = 0.0;
  sp.cell_m = cell_m;
  terrain::SoilGrid soil(sp, 0.0);
  const contact::PlaneGround ground(Eigen::Vector3d::UnitZ(), 0.0);
  BeamTyreParams p = rigid_wheel(360, 4);
  p.r_ref_m = 0.29;  // h_c = 5.06 mm, h_l = 50 mm
  p.k.r_axial_Npm = 1e10 * p.h_circ_m() * p.h_lat_m();
  BeamTyre tyre(p);
  tyre.set_soil(&soil);
  const double dt = 1e-3;
  double worst = 0.0;
  for (int k = 1; k <= 60; ++k) {  // 0.5 mm per step to 30 mm, slowly (rig.z rate)
    const double z0 = 0.5e-3 * k;
    const double b = tyre.soil()->bekker_b_m();  // Bekker's b of this evaluation
    const BeamResult& r = tyre.evaluate(pose_at(p.r_ref_m - z0, -0.5), ground, dt);
    const double W = pressed_load(p.r_ref_m, p.width_m, sp.bekker_k(b), sp.n, z0);
    if (z0 >= 10e-3 - 1e-12) {
      EXPECT_NEAR(r.F_W.z(), W, 0.03 * W) << preset << " cell " << cell_m << " z0 = " << z0;
      worst = std::max(worst, std::abs(r.F_W.z() / W - 1.0));
      // The tread hardly deflects: the deepest element sinks by the hub's travel (less
      // half a column's offset from the tip when the columns are larger than the
      // elements), and the load-weighted mean sinkage lies below it.
      double deepest = 0.0;
      for (int e : tyre.contact_elements())
        deepest = std::max(deepest, tyre.soil_state(e).sinkage_m);
      EXPECT_NEAR(deepest, z0, 0.02 * z0 + cell_m * cell_m / p.r_ref_m);
      EXPECT_LT(r.sinkage_m, deepest);
    }
    tyre.commit(pose_at(p.r_ref_m - z0, -0.5), ground, dt);
  }
  std::printf("pressed rigid wheel on %s (cell %g m, h_c %g m): worst |W/W_Bekker - 1| = %.4f\n",
              preset, cell_m, p.h_circ_m(), worst);
  return worst;
}

TEST(SoilContact, RigidWheelPressedMatchesBekkerIntegral) {
  // Columns from a quarter to twice the element spacing h_c: the column-centred
  // coupling gives the vertical-column integral at every size.
  const double hc = 2.0 * std::numbers::pi * 0.29 / 360;
  for (double f : {0.25, 0.5, 1.0, 1.5, 2.0}) press("chrono_default", f * hc);  // k_c = 0
  press("lete_sand", 0.5 * hc);  // k_c / b with the patch's smaller dimension
}

// Wong-Reece's shear integral with SCM's vertical-column pressure at sinkage z0 (the
// pressure acts vertically: no horizontal part): theta1 = acos(1 - z0 / R),
// p = k (R (cos theta - cos theta1))^n, j = R[(theta1 - theta) - (1 - i)(sin theta1 -
// sin theta)], tau = (c + p tan phi)(1 - exp(-j / K)); DP = b R int tau cos theta,
// T = b R^2 int tau, over 0..theta1.
void wong_reece(const terrain::SoilParams& sp, double R, double b, double z0, double slip,
                double& dp_N, double& torque_Nm) {
  const double k = sp.bekker_k(b), tphi = std::tan(sp.friction_angle_deg * std::numbers::pi / 180);
  const double th1 = std::acos(1.0 - z0 / R);
  const int m = 4000;
  dp_N = torque_Nm = 0.0;
  for (int q = 0; q < m; ++q) {
    const double th = (q + 0.5) * th1 / m;
    const double p = k * std::pow(R * (std::cos(th) - std::cos(th1)), sp.n);
    const double j = R * ((th1 - th) - (1.0 - slip) * (std::sin(th1) - std::sin(th)));
    const double tau = (sp.cohesion_Pa + p * tphi) * (1.0 - std::exp(-j / sp.janosi_k_m));
    dp_N += b * R * tau * std::cos(th) * th1 / m;
    torque_Nm += b * R * R * tau * th1 / m;
  }
}

// A rigid wheel driven at slip i over level soil at a fixed sinkage z0 (hub height, spin
// and speed prescribed): once the tread has passed over a contact length, the shear
// strength the columns offer, sum over the contact elements of the Janosi-Hanamoto limit
// along e_theta (horizontal part: drawbar pull; times the lever: torque), is what a
// rigid tread sliding everywhere carries. Returns (DP, T).
std::pair<double, double> driven_shear(double cell_m, double slip) {
  terrain::SoilParams sp = *terrain::find_soil_preset("chrono_default");
  sp.damping_Pa_s_per_m = 0.0;
  // The closed form leaves the rear half unloaded: K_e 50 times SCM's, so the soil's
  // elastic rebound behind the bottom (0.2 mm at SCM's K_e, 9 % of the load) vanishes.
  sp.elastic_k_Pa_per_m = 1e10;
  sp.cell_m = cell_m;
  terrain::SoilGrid soil(sp, 0.0);
  const contact::PlaneGround ground(Eigen::Vector3d::UnitZ(), 0.0);
  BeamTyreParams p = rigid_wheel(360, 4);
  p.r_ref_m = 0.29;
  p.k.r_axial_Npm = 1e10 * p.h_circ_m() * p.h_lat_m();
  BeamTyre tyre(p);
  tyre.set_soil(&soil);
  const double dt = 1e-3, v = 0.5, omega = v / (p.r_ref_m * (1.0 - slip)), z0 = 0.03;
  RimPose s = pose_at(p.r_ref_m - z0);
  s.v_W.x() = v;
  s.omega_radps = omega;
  double dp = 0.0, T = 0.0;
  const int steps = 500, avg = 100;  // 0.25 m of travel (contact length 0.26 m)
  for (int k = 0; k < steps; ++k) {
    s.p_W.x() += v * dt;
    s.phi_rad += omega * dt;
    tyre.evaluate(s, ground, dt);
    if (k >= steps - avg) {
      Eigen::Vector3d er, et, ez;
      for (int e : tyre.contact_elements()) {
        tyre.frame_W(e, er, et, ez);
        const double lim = tyre.soil_state(e).shear_limit_N;
        dp += lim * std::abs(et.x()) / avg;
        T += lim * p.r_ref_m / avg;
      }
    }
    tyre.commit(s, ground, dt);
  }
  double dp_wr, T_wr;
  wong_reece(sp, p.r_ref_m, p.width_m, z0, slip, dp_wr, T_wr);
  std::printf(
      "driven rigid wheel, i = %.1f, cell %.2f mm: DP %.1f N (Wong-Reece %.1f, ratio %.3f), "
      "T %.2f N m (%.2f, %.3f)\n",
      slip, 1e3 * cell_m, dp, dp_wr, dp / dp_wr, T, T_wr, T / T_wr);
  EXPECT_NEAR(dp, dp_wr, 0.10 * dp_wr) << "i = " << slip << ", cell " << cell_m;
  EXPECT_NEAR(T, T_wr, 0.10 * T_wr) << "i = " << slip << ", cell " << cell_m;
  return {dp, T};
}

TEST(SoilContact, DrivenRigidWheelShearMatchesWongReeceIntegral) {
  // j accumulates on the columns from the tread point's own slip (v - omega x arm at the
  // tip), so the strength follows i; at 5 mm cells (h_c), and at i = 0.2 also on 2.5 mm
  // (h_c / 2) and 10 mm (2 h_c) cells: within 5 % of the h_c / 2 run.
  const double hc = 2.0 * std::numbers::pi * 0.29 / 360;
  for (double slip : {0.1, 0.2, 0.4}) {
    const auto coarse = driven_shear(hc, slip);
    if (slip == 0.2) {
      const auto fine = driven_shear(0.5 * hc, slip);
      const auto wide = driven_shear(2.0 * hc, slip);
      for (const auto& r : {coarse, wide}) {
        EXPECT_NEAR(r.first, fine.first, 0.05 * fine.first);
        EXPECT_NEAR(r.second, fine.second, 0.05 * fine.second);
      }
    }
  }
}

TEST(SoilContact, ReactionIsContinuousInThePoseBeforeTheFirstCommit) {
  // Newton's trial poses of the first step see footprints fixed on the first evaluated
  // pose: sliding the hub by 5 um steps over 1 mm, F_z changes smoothly. Owners assigned
  // afresh at every pose would switch whole rows of columns between elements whose
  // planes differ by some micrometres there: jumps of 0.02 N against 0.0004 N.
  terrain::SoilParams sp = *terrain::find_soil_preset("chrono_default");
  sp.damping_Pa_s_per_m = 0.0;
  BeamTyreParams p = rigid_wheel(360, 4);
  p.r_ref_m = 0.29;
  p.k.r_axial_Npm = 1e10 * p.h_circ_m() * p.h_lat_m();
  sp.cell_m = p.h_circ_m();
  terrain::SoilGrid soil(sp, 0.0);
  const contact::PlaneGround ground(Eigen::Vector3d::UnitZ(), 0.0);
  BeamTyre tyre(p);
  tyre.set_soil(&soil);
  double prev = 0.0, worst = 0.0;
  for (int k = 0; k <= 200; ++k) {
    RimPose s = pose_at(p.r_ref_m - 0.02);
    s.p_W.x() = 5e-6 * k;
    const double Fz = tyre.evaluate(s, ground, 1e-3).F_W.z();
    if (k > 0) worst = std::max(worst, std::abs(Fz - prev));
    prev = Fz;
  }
  std::printf("largest F_z change per 5 um of hub travel: %.4f N of %.0f N\n", worst, prev);
  EXPECT_GT(prev, 500.0);
  EXPECT_LT(worst, 0.005);
}

TEST(SoilContact, TrialEvaluationsLeaveTheSoilUnchanged) {
  terrain::SoilParams sp = *terrain::find_soil_preset("chrono_default");
  sp.cell_m = 0.01;
  const contact::PlaneGround ground(Eigen::Vector3d::UnitZ(), 0.0);
  BeamTyreParams p = rigid_wheel(360, 3);
  p.k = ElementStiffness{};  // the thesis's soft tread
  auto run = [&](bool trial) {
    terrain::SoilGrid soil(sp, 0.0);
    BeamTyre tyre(p);
    tyre.set_soil(&soil);
    RimPose a = pose_at(0.29, -0.1);
    a.v_W.x() = 0.5;
    a.omega_radps = 1.0;
    RimPose b = a;
    b.p_W.z() = 0.27;  // a deeper Newton trial
    b.phi_rad = 0.05;
    if (trial) tyre.evaluate(b, ground, 1e-3);
    tyre.evaluate(a, ground, 1e-3);
    if (trial) tyre.evaluate(b, ground, 1e-3);
    tyre.commit(a, ground, 1e-3);
    const double Fz = tyre.result().F_W.z();
    return std::make_pair(soil.esri_ascii(0), Fz);
  };
  const auto once = run(false), probed = run(true);
  EXPECT_FALSE(once.first.empty());
  EXPECT_EQ(once.first, probed.first);
  EXPECT_NEAR(once.second, probed.second, 1e-9 * std::abs(once.second));
}

// The thesis net (360 x 3, per-element stiffnesses) on level chrono_default soil.
struct ThesisTyreOnSoil {
  ThesisTyreOnSoil(double cell_m, bool damped)
      : soil(soil_params(cell_m, damped), 0.0), tyre(params()) {
    tyre.set_soil(&soil);
  }
  static terrain::SoilParams soil_params(double cell_m, bool damped) {
    terrain::SoilParams sp = *terrain::find_soil_preset("chrono_default");
    sp.cell_m = cell_m;
    if (!damped) sp.damping_Pa_s_per_m = 0.0;
    return sp;
  }
  static BeamTyreParams params() {
    BeamTyreParams p = rigid_wheel(360, 3);
    p.k = ElementStiffness{};
    return p;
  }
  terrain::SoilGrid soil;
  BeamTyre tyre;
};

TEST(SoilContact, JacobianMatchesCentralDifferences) {
  const contact::PlaneGround ground(Eigen::Vector3d::UnitZ(), 0.0);
  ThesisTyreOnSoil rig(0.01, false);
  BeamTyre& tyre = rig.tyre;
  // A rut first (accepted steps), then probe around the next state.
  RimPose s = pose_at(0.285);
  for (int k = 0; k < 20; ++k) {
    s.p_W.x() += 5e-4;
    s.phi_rad += 5e-4 / 0.28;
    tyre.evaluate(s, ground, 1e-3);
    tyre.commit(s, ground, 1e-3);
  }
  s.p_W.x() += 5e-4;
  s.phi_rad += 5e-4 / 0.28;
  BeamJacobian J;
  tyre.evaluate(s, ground, 1e-3, &J);
  auto Q = [&](int q, double h) {
    RimPose t = s;
    if (q < 3)
      t.p_W[q] += h;
    else
      t.phi_rad += h;
    const BeamResult& r = tyre.evaluate(t, ground, 1e-3);
    Eigen::Vector4d out;
    out << r.F_W, r.M_W.dot(t.R_WC.col(1));
    return out;
  };
  for (int q : {2, 3}) {
    // Steps of 0.1 um: the columns' law has kinks (first touch, the elastic limit) a few um
    // apart at this state, and the central difference must not straddle one.
    const double h = q < 3 ? 1e-7 : 1e-7 / 0.28;
    const Eigen::Vector4d fd = (Q(q, h) - Q(q, -h)) / (2 * h);
    // Vertical stiffness and spin-torque coupling: the terms Newton relies on, including
    // the columns shared by neighbouring elements (dN_e/du_f).
    EXPECT_NEAR(J.dQ_dq(2, q), fd[2], 0.005 * std::abs(fd[2]) + 1.0) << "dFz/dq" << q;
    EXPECT_NEAR(J.dQ_dq(3, q), fd[3], 0.005 * std::abs(fd[3]) + 1.0) << "dT/dq" << q;
  }
}

// A soil pull state (examples/soil_pull.toml with the thesis net: kinematic law capped by the
// Janosi-Hanamoto strength, 5 mm columns): a rut rolled at 0.5 m/s with brake slip, then
// every entry of dQ/dq against central differences of the whole evaluation.
TEST(SoilContact, JacobianWithKinematicLawMatchesCentralDifferences) {
  const contact::PlaneGround ground(Eigen::Vector3d::UnitZ(), 0.0);
  ThesisTyreOnSoil rig(0.005, true);
  BeamTyre& tyre = rig.tyre;
  const BeamTyreParams p = tyre.params();
  FrictionParams fp;
  fp.law = FrictionLawKind::kinematic;
  const std::unique_ptr<TangentialLaw> law = make_friction_law(fp, p);
  tyre.set_tangential_law(law.get());
  const double dt = 1e-3, v = 0.5, omega = 0.8 * v / 0.29;
  RimPose s = pose_at(0.285);
  s.v_W.x() = v;
  s.omega_radps = omega;
  for (int k = 0; k < 40; ++k) {
    s.p_W.x() += v * dt;
    s.phi_rad += omega * dt;
    tyre.evaluate(s, ground, dt);
    tyre.commit(s, ground, dt);
  }
  s.p_W.x() += v * dt;
  s.phi_rad += omega * dt;
  BeamJacobian J;
  tyre.evaluate(s, ground, dt, &J);
  // Central differences of (F_W, T_spin) in q = (x, y, z, phi) or, for rates, in their
  // velocities.
  auto central = [&](bool rates) {
    Eigen::Matrix4d d;
    for (int q = 0; q < 4; ++q) {
      const double h = q < 3 ? 1e-6 : 1e-6 / 0.28;
      Eigen::Vector4d side[2];
      for (int k = 0; k < 2; ++k) {
        RimPose t = s;
        const double step = k == 0 ? h : -h;
        if (q < 3)
          (rates ? t.v_W : t.p_W)[q] += step;
        else
          (rates ? t.omega_radps : t.phi_rad) += step;
        const BeamResult& r = tyre.evaluate(t, ground, dt);
        side[k] << r.F_W, r.M_W.dot(t.R_WC.col(1));
      }
      d.col(q) = (side[0] - side[1]) / (2 * h);
    }
    return d;
  };
  const Eigen::Matrix4d fd = central(false), fdv = central(true);
  // The hub's height and spin (the soil pull's free coordinates) and their rates, to 5 %
  // of each column's largest entry: a Newton iteration contracts by about that error times
  // the stiffness terms' share of the Newmark matrix.
  for (int q : {2, 3}) {
    for (int row = 0; row < 4; ++row) {
      EXPECT_NEAR(J.dQ_dq(row, q), fd(row, q), 0.05 * fd.col(q).cwiseAbs().maxCoeff())
          << "dQ" << row << "/dq" << q << "\nanalytic\n"
          << J.dQ_dq << "\nfd\n"
          << fd;
      EXPECT_NEAR(J.dQ_dv(row, q), fdv(row, q), 0.05 * fdv.col(q).cwiseAbs().maxCoeff())
          << "dQ" << row << "/dv" << q << "\nanalytic\n"
          << J.dQ_dv << "\nfd\n"
          << fdv;
    }
  }
}

}  // namespace
}  // namespace bt::beamtire
