// The single contact point model against closed forms: its steady state gives back the
// steady-state slips; a slip step relaxes as an exact exponential in travelled distance
// with the relaxation length as distance constant (also when the speed varies); RK4
// converges with fourth order; standstill and start-up stay finite and bounded.
#include "magicformula/transient.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "magicformula/mf_model.h"
#include "magicformula/pacejka2006_file.h"

namespace bt::mf {
namespace {

TransientParams no_low_speed() {
  TransientParams p;
  p.v_low_mps = 0.0;  // no damping
  p.kappa_max = 10.0;
  p.tan_alpha_max = 10.0;
  return p;
}

RelaxationLengths sig(double sk, double sa, double kslide = 0.0, double aslide = 0.0) {
  RelaxationLengths r;
  r.sigma_kappa_m = sk;
  r.sigma_alpha_m = sa;
  r.kappa_slide = kslide;
  r.tan_alpha_slide = aslide;
  return r;
}

// Runs n steps of size dt with constant kinematics k from state s.
TransientState run(TransientState s, const ContactKinematics& k, const RelaxationLengths& sg,
                   double dt, int n, const TransientParams& p) {
  for (int i = 0; i < n; ++i) s = advance(s, k, k, sg, sg, dt, p);
  return s;
}

TEST(TransientModel, SteadyStateGivesSteadyStateSlips) {
  const TransientParams p = no_low_speed();
  const RelaxationLengths sg = sig(0.2, 0.3);
  ContactKinematics k;
  k.vcx_mps = 12.0;
  const double kappa = -0.07, tan_alpha = std::tan(0.05);
  k.vsx_mps = -kappa * k.vcx_mps;
  k.vsy_mps = tan_alpha * k.vcx_mps;
  k.gamma_rad = 0.03;
  k.phit_1pm = 0.01;
  // Travel 60 relaxation lengths: e^-60 of the initial error remains.
  const TransientState s = run(TransientState{}, k, sg, 1e-3, 1500, p);
  const TransientSlip t = transient_slip(s, k, sg, 8e4, -5e4, p);
  EXPECT_NEAR(t.kappa, kappa, 1e-12);
  EXPECT_NEAR(std::tan(t.alpha_rad), tan_alpha, 1e-12);
  EXPECT_NEAR(t.gamma_rad, k.gamma_rad, 1e-12);
  EXPECT_NEAR(t.phit_1pm, k.phit_1pm, 1e-12);
  // steady_state() is a fixed point of advance().
  const TransientState ss = steady_state(k, sg, p);
  const TransientState s2 = advance(ss, k, k, sg, sg, 0.01, p);
  EXPECT_NEAR(s2.u_m, ss.u_m, 1e-15);
  EXPECT_NEAR(s2.v_m, ss.v_m, 1e-15);
  EXPECT_NEAR(ss.u_m / sg.sigma_kappa_m, kappa, 1e-15);
  // Backwards rolling: |Vcx| in the lag, so kappa = -Vsx/|Vcx| is still recovered.
  ContactKinematics kb = k;
  kb.vcx_mps = -k.vcx_mps;
  const TransientState sb = run(TransientState{}, kb, sg, 1e-3, 1500, p);
  EXPECT_NEAR(transient_slip(sb, kb, sg, 8e4, -5e4, p).kappa, kappa, 1e-12);
}

TEST(TransientModel, SteadyStateForcesEqualTheSteadyStateFormula) {
  // Thesis file: relax at constant combined slip and camber with the file's relaxation
  // lengths, feed kappa', alpha', gamma' into the MF: the same forces and moments as the
  // steady-state slips give.
  const Pacejka2006File f =
      load_pacejka2006_file(std::string(BT_SOURCE_DIR) + "/examples/thesis_205_60R15.tire");
  const MfModel m(f.params);
  MfInput in;
  in.Fz_N = 3500.0;
  in.Vx_mps = 15.0;
  in.kappa = -0.04;
  in.alpha_rad = 0.06;
  in.gamma_rad = 0.02;
  const MfOutput ss = m.evaluate(in);
  MfInput in0 = in;
  in0.kappa = 0.0;
  in0.alpha_rad = 0.0;
  const MfOutput o0 = m.evaluate(in0);
  const RelaxationLengths sg = sig(o0.sigmax_m, o0.sigmay_m);
  ContactKinematics k;
  k.vcx_mps = in.Vx_mps;
  k.vsx_mps = -in.kappa * in.Vx_mps;
  k.vsy_mps = std::tan(in.alpha_rad) * in.Vx_mps;
  k.gamma_rad = in.gamma_rad;
  TransientParams p;
  const TransientState s = run(TransientState{}, k, sg, 1e-3, 1000, p);  // 15 m rolled
  const TransientSlip t = transient_slip(s, k, sg, o0.Kxk_N, o0.Kya_Nprad, p);
  MfInput tr = in;
  tr.kappa = t.kappa;
  tr.alpha_rad = t.alpha_rad;
  tr.gamma_rad = t.gamma_rad;
  const MfOutput o = m.evaluate(tr);
  EXPECT_NEAR(o.Fx_N, ss.Fx_N, 1e-8 * std::abs(ss.Fx_N));
  EXPECT_NEAR(o.Fy_N, ss.Fy_N, 1e-8 * std::abs(ss.Fy_N));
  EXPECT_NEAR(o.Mz_Nm, ss.Mz_Nm, 1e-8 * std::abs(ss.Mz_Nm));
  EXPECT_GT(o0.sigmax_m, 0.1);  // K/C of a passenger-car tyre: 0.1-0.4 m
  EXPECT_LT(o0.sigmax_m, 0.4);
}

TEST(TransientModel, SlipStepIsExponentialInDistance) {
  const TransientParams p = no_low_speed();
  const RelaxationLengths sg = sig(0.25, 0.4);
  ContactKinematics k;
  k.vcx_mps = 10.0;
  const double kappa = 0.1, tan_alpha = -0.08;
  k.vsx_mps = -kappa * k.vcx_mps;
  k.vsy_mps = tan_alpha * k.vcx_mps;
  k.gamma_rad = 0.05;
  const double dt = 1e-3;
  TransientState s;
  for (int i = 1; i <= 200; ++i) {
    s = advance(s, k, k, sg, sg, dt, p);
    const double dist = k.vcx_mps * i * dt;
    const double fk = 1.0 - std::exp(-dist / sg.sigma_kappa_m);
    const double fa = 1.0 - std::exp(-dist / sg.sigma_alpha_m);
    ASSERT_NEAR(s.u_m / sg.sigma_kappa_m, kappa * fk, 1e-9) << "step " << i;
    ASSERT_NEAR(s.v_m / sg.sigma_alpha_m, tan_alpha * fa, 1e-9) << "step " << i;
    ASSERT_NEAR(s.gamma_rad, k.gamma_rad * fa, 1e-9) << "step " << i;
  }
  // After one relaxation length the response reached 1 - 1/e of the step.
  TransientState one = run(TransientState{}, k, sg, sg.sigma_kappa_m / k.vcx_mps / 50.0, 50, p);
  EXPECT_NEAR(one.u_m / sg.sigma_kappa_m / kappa, 1.0 - std::exp(-1.0), 1e-9);
}

TEST(TransientModel, DistanceConstantHoldsWhenSpeedVaries) {
  // Vcx = a t (linear in t, represented exactly by the step's interpolation), constant
  // slip ratio: u/sigma = kappa (1 - exp(-s/sigma)), s = a t^2 / 2 the distance rolled.
  const TransientParams p = no_low_speed();
  const RelaxationLengths sg = sig(0.2, 0.2);
  const double a = 3.0, kappa = -0.2, dt = 2e-3;
  TransientState s;
  for (int i = 0; i < 500; ++i) {
    ContactKinematics k0, k1;
    k0.vcx_mps = a * i * dt;
    k1.vcx_mps = a * (i + 1) * dt;
    k0.vsx_mps = -kappa * k0.vcx_mps;
    k1.vsx_mps = -kappa * k1.vcx_mps;
    s = advance(s, k0, k1, sg, sg, dt, p);
  }
  const double t = 500 * dt, dist = 0.5 * a * t * t;
  EXPECT_NEAR(s.u_m / sg.sigma_kappa_m, kappa * (1.0 - std::exp(-dist / sg.sigma_kappa_m)), 1e-8);
}

TEST(TransientModel, FourthOrderConvergence) {
  TransientParams p = no_low_speed();
  p.max_rate_per_substep = 100.0;  // no substeps: the step itself is the RK4 step
  const RelaxationLengths sg = sig(0.2, 0.3);
  ContactKinematics k;
  k.vcx_mps = 20.0;
  k.vsx_mps = 1.5;
  const double T = 0.05;
  const double exact = -sg.sigma_kappa_m * k.vsx_mps / k.vcx_mps *
                       (1.0 - std::exp(-k.vcx_mps * T / sg.sigma_kappa_m));
  const auto err = [&](int n) {
    return std::abs(run(TransientState{}, k, sg, T / n, n, p).u_m - exact);
  };
  const double r = err(80) / err(160);
  EXPECT_NEAR(r, 16.0, 1.5);
}

TEST(TransientModel, StandstillAndStartUpStayFinite) {
  TransientParams p;  // defaults: low-speed damping and limits active
  p.damping_x_Nspm = 5000.0;
  p.damping_y_Nspm = 4000.0;
  const RelaxationLengths sg = sig(0.2, 0.3);
  // Standing still without slip velocity: nothing moves.
  ContactKinematics still;
  TransientState s = run(TransientState{}, still, sg, 1e-3, 1000, p);
  EXPECT_EQ(s.u_m, 0.0);
  EXPECT_EQ(s.v_m, 0.0);
  TransientSlip t = transient_slip(s, still, sg, 8e4, -5e4, p);
  EXPECT_EQ(t.kappa, 0.0);
  EXPECT_EQ(t.alpha_rad, 0.0);
  // Wheel spinning at standstill (Vsx = -5 m/s): the deflection grows at 5 m/s and
  // stops at the sliding limit instead of growing without bound.
  ContactKinematics spin;
  spin.vsx_mps = -5.0;
  spin.vsy_mps = 1.0;
  s = run(TransientState{}, spin, sg, 1e-3, 1000, p);
  EXPECT_DOUBLE_EQ(s.u_m, p.kappa_max * sg.sigma_kappa_m);
  EXPECT_DOUBLE_EQ(s.v_m, p.tan_alpha_max * sg.sigma_alpha_m);
  t = transient_slip(s, spin, sg, 8e4, -5e4, p);
  EXPECT_TRUE(std::isfinite(t.kappa) && std::isfinite(t.alpha_rad));
  // Damping slip at standstill: full k_Vlow0.
  EXPECT_NEAR(t.kappa, p.kappa_max + 5000.0 * 5.0 / 8e4, 1e-12);
  // Early deflection growth is the slip velocity times time (no relaxation at V = 0).
  s = run(TransientState{}, spin, sg, 1e-3, 10, p);
  EXPECT_NEAR(s.u_m, 5.0 * 0.01, 1e-12);
  // Start-up: speed ramps from 0 to 5 m/s with 20 % driving slip; all finite and
  // the transient slip ends at the steady-state value.
  s = TransientState{};
  for (int i = 0; i < 3000; ++i) {
    ContactKinematics k0, k1;
    k0.vcx_mps = std::min(5.0, 5.0 * i / 1000.0);
    k1.vcx_mps = std::min(5.0, 5.0 * (i + 1) / 1000.0);
    k0.vsx_mps = -0.2 * k0.vcx_mps - 0.01;  // a little spin before the wheel moves
    k1.vsx_mps = -0.2 * k1.vcx_mps - 0.01;
    s = advance(s, k0, k1, sg, sg, 1e-3, p);
    ASSERT_TRUE(std::isfinite(s.u_m)) << i;
    t = transient_slip(s, k1, sg, 8e4, -5e4, p);
    ASSERT_TRUE(std::isfinite(t.kappa)) << i;
    ASSERT_LE(std::abs(s.u_m), p.kappa_max * sg.sigma_kappa_m) << i;
  }
  EXPECT_NEAR(t.kappa, 0.2 + 0.01 / 5.0, 1e-6);
}

TEST(TransientModel, DeflectionLimitShrinksToCarcassDeflectionAtStandstill) {
  TransientParams p;
  p.kappa_max = 1.5;
  p.tan_alpha_max = 1.0;
  p.v_low_mps = 1.0;
  // Slide slips D/K of a tyre with mu = 1.2, K/Fz = 20 (kappa) and 15 (alpha).
  const RelaxationLengths sg = sig(0.2, 0.3, 1.2 / 20.0, 1.2 / 15.0);
  SlipLimits l = deflection_limits(sg, 0.0, p);
  EXPECT_DOUBLE_EQ(l.kappa, 0.06);
  EXPECT_DOUBLE_EQ(l.tan_alpha, 0.08);
  l = deflection_limits(sg, 0.5, p);  // halfway: cosine blend gives the mean
  EXPECT_NEAR(l.kappa, 0.5 * (0.06 + 1.5), 1e-12);
  l = deflection_limits(sg, -3.0, p);
  EXPECT_DOUBLE_EQ(l.kappa, 1.5);
  EXPECT_DOUBLE_EQ(l.tan_alpha, 1.0);
  // A wheel that slid locked (kappa' = -1) down to standstill keeps only the carcass
  // deflection sigma D/K = D/C (here 12 mm), not sigma (0.2 m).
  TransientState s = steady_state({}, sg, p);
  s.u_m = -sg.sigma_kappa_m;  // locked sliding at speed
  ContactKinematics k0, k1;
  k0.vcx_mps = 2.0;
  k0.vsx_mps = 2.0;  // Omega = 0: Vsx = Vcx
  for (int i = 0; i < 200; ++i) {
    k1.vcx_mps = std::max(0.0, 2.0 - 0.01 * (i + 1));
    k1.vsx_mps = k1.vcx_mps;
    s = advance(s, k0, k1, sg, sg, 1e-3, p);
    k0 = k1;
  }
  EXPECT_NEAR(s.u_m, -0.06 * 0.2, 1e-12);
}

TEST(TransientModel, LowSpeedDampingFadesOutSmoothly) {
  EXPECT_DOUBLE_EQ(low_speed_damping(1000.0, 0.0, 1.0), 1000.0);
  EXPECT_NEAR(low_speed_damping(1000.0, 0.5, 1.0), 500.0, 1e-12);
  EXPECT_NEAR(low_speed_damping(1000.0, -0.5, 1.0), 500.0, 1e-12);
  EXPECT_NEAR(low_speed_damping(1000.0, 0.999999, 1.0), 0.0, 1e-6);
  EXPECT_EQ(low_speed_damping(1000.0, 1.0, 1.0), 0.0);
  EXPECT_EQ(low_speed_damping(1000.0, 7.0, 1.0), 0.0);
  EXPECT_EQ(low_speed_damping(1000.0, 0.0, 0.0), 0.0);
  // The damping slip opposes the slip velocity: braking slip velocity (Vsx > 0)
  // reduces kappa'; lateral slip velocity Vsy > 0 raises tan(alpha') (so Fy < 0).
  TransientParams p;
  p.damping_x_Nspm = 2000.0;
  p.damping_y_Nspm = 1000.0;
  ContactKinematics k;
  k.vcx_mps = 0.2;
  k.vsx_mps = 0.1;
  k.vsy_mps = 0.1;
  const TransientSlip t = transient_slip(TransientState{}, k, sig(0.2, 0.3), 8e4, -5e4, p);
  EXPECT_LT(t.kappa, 0.0);
  EXPECT_GT(t.alpha_rad, 0.0);
}

}  // namespace
}  // namespace bt::mf
