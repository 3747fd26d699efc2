// Identities of the Magic Formula (peak D, slope at the origin K, shifts SH/SV, odd
// curves of a symmetric set, G = 1 at zero of the other slip), ISO-W signs for every
// shipped file, limits, mirroring, turn slip off = on at zero spin, and the vertical
// model's inverse consistency and nominal stiffness.
#include "magicformula/mf_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "magicformula/mf_tir_reader.h"

namespace bt::mf {
namespace {

std::string tir(const std::string& name) {
  const char* src = std::getenv("BT_SOURCE_DIR");
  return std::string(src ? src : BT_SOURCE_DIR) + "/examples/tir/" + name;
}

std::vector<std::string> all_files() {
  std::vector<std::string> v;
  for (const auto& e : std::filesystem::directory_iterator(tir(""))) {
    if (e.path().extension() == ".tir") v.push_back(e.path().string());
  }
  return v;
}

MfInput point(double Fz, double kappa, double alpha, double gamma = 0.0, double vx = 16.0) {
  MfInput in;
  in.Fz_N = Fz;
  in.kappa = kappa;
  in.alpha_rad = alpha;
  in.gamma_rad = gamma;
  in.Vx_mps = vx;
  return in;
}

MfOptions no_limits() {
  MfOptions o;
  o.limits = false;
  return o;
}

// A parameter set with every asymmetric coefficient zeroed.
MfParams symmetric(MfParams p) {
  for (const char* k :
       {"PHX1", "PHX2", "PVX1", "PVX2", "PEX4",  "PHY1",  "PHY2",  "PHY3",  "PVY1",
        "PVY2", "PVY3", "PVY4", "PEY3", "PEY4",  "RHX1",  "RHY1",  "RHY2",  "RVY1",
        "RVY2", "RVY3", "RBY3", "QHZ1", "QHZ2",  "QHZ3",  "QHZ4",  "QEZ4",  "QEZ5",
        "QDZ6", "QDZ7", "QDZ8", "QDZ9", "QDZ10", "QDZ11", "SSZ1",  "SSZ2",  "SSZ3",
        "SSZ4", "QSX1", "QSX2", "QSX3", "QSX4",  "QSX10", "QSX12", "QSX13", "QSX14"}) {
    *p.find(k) = 0.0;
  }
  return p;
}

TEST(MfIdentities, PeakSlopeAndShiftsOfFx0) {
  const MfModel m(load_tir(tir("MagicFormula61_Parameters.tir")));
  const double Fz = 5000.0;
  MfDetail d;
  m.evaluate(point(Fz, 0.0, 0.0), no_limits(), &d);
  // Shift: at kappa = -SHx the pure force is SVx.
  MfDetail d0;
  m.evaluate(point(Fz, -d.SHx, 0.0), no_limits(), &d0);
  EXPECT_NEAR(d0.Fx0_N, d.SVx_N, 1e-9 * Fz);
  // Slope at the shifted origin: D C B = Kxk (B carries the epsilon of 4.E16 only).
  const double h = 1e-6;
  MfDetail dp, dm;
  m.evaluate(point(Fz, -d.SHx + h, 0.0), no_limits(), &dp);
  m.evaluate(point(Fz, -d.SHx - h, 0.0), no_limits(), &dm);
  const MfOutput o = m.evaluate(point(Fz, 0.0, 0.0), no_limits());
  EXPECT_NEAR((dp.Fx0_N - dm.Fx0_N) / (2 * h), o.Kxk_N, 1e-5 * o.Kxk_N);
  EXPECT_NEAR(d.Bx * d.Cx * d.Dx_N, o.Kxk_N, 1e-6 * o.Kxk_N);
  // Peak: max over kappa of Fx0 - SVx is D (C > 1, so the sine reaches 1).
  double peak = 0.0;
  for (int i = 0; i <= 20000; ++i) {
    MfDetail di;
    m.evaluate(point(Fz, 0.5 * i / 20000.0, 0.0), no_limits(), &di);
    peak = std::max(peak, di.Fx0_N - d.SVx_N);
  }
  EXPECT_NEAR(peak, d.Dx_N, 1e-6 * d.Dx_N);
  // D = mux Fz.
  EXPECT_NEAR(d.Dx_N, o.mux * Fz, 1e-9 * Fz);
}

TEST(MfIdentities, PeakSlopeAndShiftsOfFy0) {
  const MfModel m(load_tir(tir("MagicFormula62_Parameters.tir")));
  const double Fz = 7000.0;
  MfDetail d;
  const MfOutput o = m.evaluate(point(Fz, 0.0, 0.0), no_limits(), &d);
  MfDetail d0;
  m.evaluate(point(Fz, 0.0, -d.SHy), no_limits(), &d0);
  EXPECT_NEAR(d0.Fy0_N, d.SVy_N, 1e-9 * Fz);
  const double h = 1e-6;
  MfDetail dp, dm;
  m.evaluate(point(Fz, 0.0, -d.SHy + h), no_limits(), &dp);
  m.evaluate(point(Fz, 0.0, -d.SHy - h), no_limits(), &dm);
  EXPECT_NEAR((dp.Fy0_N - dm.Fy0_N) / (2 * h), o.Kya_Nprad, 1e-5 * std::abs(o.Kya_Nprad));
  EXPECT_LT(o.Kya_Nprad, 0.0);  // ISO-W: Fy decreases with alpha
  double peak = 0.0;
  for (int i = 0; i <= 20000; ++i) {
    MfDetail di;
    m.evaluate(point(Fz, 0.0, -0.6 * i / 20000.0), no_limits(), &di);
    peak = std::max(peak, di.Fy0_N - d.SVy_N);
  }
  EXPECT_NEAR(peak, d.Dy_N, 1e-6 * d.Dy_N);
  EXPECT_NEAR(d.Dy_N, o.muy * Fz, 1e-9 * Fz);
}

TEST(MfIdentities, SymmetricSetGivesOddCurves) {
  for (const char* f : {"MagicFormula52_Parameters.tir", "MagicFormula61_Parameters.tir",
                        "MagicFormula62_Parameters.tir"}) {
    SCOPED_TRACE(f);
    const MfModel m(symmetric(load_tir(tir(f))));
    for (double s : {0.01, 0.05, 0.2, 0.5}) {
      const MfOutput xp = m.evaluate(point(4500, s, 0.0));
      const MfOutput xm = m.evaluate(point(4500, -s, 0.0));
      EXPECT_NEAR(xp.Fx_N, -xm.Fx_N, 1e-9 * std::abs(xp.Fx_N));
      const MfOutput yp = m.evaluate(point(4500, 0.0, s));
      const MfOutput ym = m.evaluate(point(4500, 0.0, -s));
      EXPECT_NEAR(yp.Fy_N, -ym.Fy_N, 1e-9 * std::abs(yp.Fy_N));
      EXPECT_NEAR(yp.Mz_Nm, -ym.Mz_Nm, 1e-9 * std::abs(yp.Mz_Nm) + 1e-12);
      EXPECT_NEAR(yp.Mx_Nm, -ym.Mx_Nm, 1e-9 * std::abs(yp.Mx_Nm) + 1e-12);
      // Combined: Fy is odd in alpha at fixed kappa, Fx even in alpha.
      const MfOutput cp = m.evaluate(point(4500, 0.07, s));
      const MfOutput cm = m.evaluate(point(4500, 0.07, -s));
      EXPECT_NEAR(cp.Fy_N, -cm.Fy_N, 1e-9 * std::abs(cp.Fy_N));
      EXPECT_NEAR(cp.Fx_N, cm.Fx_N, 1e-9 * std::abs(cp.Fx_N));
    }
    const MfOutput z = m.evaluate(point(4500, 0.0, 0.0));
    EXPECT_NEAR(z.Fx_N, 0.0, 1e-9);
    EXPECT_NEAR(z.Fy_N, 0.0, 1e-9);
    EXPECT_NEAR(z.Mz_Nm, 0.0, 1e-9);
  }
}

TEST(MfIdentities, CombinedWeightsAreOneAtZeroOfTheOtherSlip) {
  for (const auto& f : all_files()) {
    SCOPED_TRACE(f);
    MfParams prm = load_tir(f);
    // The weighting functions G (FE_METHOD files are tested in mf_use_mode_test.cpp).
    prm.friction_ellipse = false;
    const MfModel m(prm);
    const double Fz = m.params().FNOMIN;
    for (double s : {-0.3, -0.05, 0.02, 0.15}) {
      MfDetail dx;
      const MfOutput ox = m.evaluate(point(Fz, s, 0.0), no_limits(), &dx);
      EXPECT_NEAR(dx.Gxa, 1.0, 1e-12);
      EXPECT_NEAR(ox.Fx_N, dx.Fx0_N, 1e-9 * std::abs(dx.Fx0_N) + 1e-9);
      MfDetail dy;
      const MfOutput oy = m.evaluate(point(Fz, 0.0, s), no_limits(), &dy);
      EXPECT_NEAR(dy.Gyk, 1.0, 1e-12);
      EXPECT_NEAR(dy.SVyk_N, 0.0, 1e-12);
      EXPECT_NEAR(oy.Fy_N, dy.Fy0_N, 1e-9 * std::abs(dy.Fy0_N) + 1e-9);
    }
    // And combined slip reduces the force (friction-ellipse-like behaviour).
    MfDetail dc;
    const MfOutput oc = m.evaluate(point(Fz, -0.1, 0.1), no_limits(), &dc);
    EXPECT_LT(std::abs(oc.Fx_N), std::abs(dc.Fx0_N));
  }
}

TEST(MfSigns, IsoWSignsForEveryFile) {
  for (const auto& f : all_files()) {
    SCOPED_TRACE(f);
    const MfModel m(load_tir(f));
    const double Fz = std::max(m.params().FNOMIN, m.params().FZMIN);
    const double kmax = std::min(0.1, m.params().KPUMAX);
    if (kmax > 0.0) {
      EXPECT_GT(m.evaluate(point(Fz, kmax, 0.0)).Fx_N, 0.0);  // driving
    }
    EXPECT_LT(m.evaluate(point(Fz, -0.1, 0.0)).Fx_N, 0.0);  // braking
    const MfOutput a = m.evaluate(point(Fz, 0.0, 0.05));
    EXPECT_LT(a.Fy_N, 0.0);   // alpha > 0: force to -y
    EXPECT_GT(a.Mz_Nm, 0.0);  // aligning: turns the wheel toward the velocity
    EXPECT_GT(m.evaluate(point(Fz, 0.0, -0.05)).Fy_N, 0.0);
    EXPECT_LT(a.My_Nm, 0.1);  // rolling resistance opposes forward rolling (or is 0)
  }
  // Camber thrust (6.x: Kygamma0 = Fz (PKY6 + PKY7 dfz) < 0): gamma > 0 pushes toward -y.
  for (const char* f : {"MagicFormula61_Parameters.tir", "MagicFormula62_Parameters.tir"}) {
    const MfModel m(load_tir(tir(f)));
    MfDetail d;
    const double fy0 = m.evaluate(point(6752, 0.0, 0.0)).Fy_N;
    const double fyg = m.evaluate(point(6752, 0.0, 0.0, 0.05), {}, &d).Fy_N;
    EXPECT_LT(d.Kyg0_N, 0.0);
    EXPECT_LT(fyg - fy0, 0.0);
  }
}

TEST(MfOptions, MountingOnTheOtherSideMirrors) {
  const MfModel m(load_tir(tir("MagicFormula62_Parameters.tir")));  // TYRESIDE = RIGHT
  MfOptions left;
  left.mount = MfOptions::Mount::left;
  MfOptions right;
  right.mount = MfOptions::Mount::right;
  const MfInput in = point(5000, 0.04, 0.06, 0.02);
  MfInput mir = in;
  mir.alpha_rad = -in.alpha_rad;
  mir.gamma_rad = -in.gamma_rad;
  const MfOutput a = m.evaluate(in, left);
  const MfOutput b = m.evaluate(mir, right);
  EXPECT_DOUBLE_EQ(a.Fx_N, b.Fx_N);
  EXPECT_DOUBLE_EQ(a.Fy_N, -b.Fy_N);
  EXPECT_DOUBLE_EQ(a.Mz_Nm, -b.Mz_Nm);
  EXPECT_DOUBLE_EQ(a.Mx_Nm, -b.Mx_Nm);
  EXPECT_DOUBLE_EQ(a.My_Nm, b.My_Nm);
  const MfOutput c = m.evaluate(in, right);  // as fitted
  const MfOutput d = m.evaluate(in);
  EXPECT_DOUBLE_EQ(c.Fy_N, d.Fy_N);
}

TEST(MfOptions, LimitsClampInputsAndCurvature) {
  MfParams p = load_tir(tir("MagicFormula61_Parameters.tir"));
  const MfModel m(p);
  // kappa beyond KPUMAX (1.0) is clamped; without limits it is not.
  EXPECT_DOUBLE_EQ(m.evaluate(point(4000, 1.5, 0)).Fx_N, m.evaluate(point(4000, 1.0, 0)).Fx_N);
  EXPECT_NE(m.evaluate(point(4000, 1.5, 0), no_limits()).Fx_N,
            m.evaluate(point(4000, 1.0, 0), no_limits()).Fx_N);
  // Fz above FZMAX is clamped.
  const MfOutput hi = m.evaluate(point(2 * p.FZMAX, 0.1, 0));
  EXPECT_DOUBLE_EQ(hi.Fz_used_N, p.FZMAX);
  EXPECT_DOUBLE_EQ(hi.Fx_N, m.evaluate(point(p.FZMAX, 0.1, 0)).Fx_N);
  // Alpha beyond ALPMAX and gamma beyond CAMMAX are clamped.
  EXPECT_DOUBLE_EQ(m.evaluate(point(4000, 0, 1.4)).alpha_used_rad, p.ALPMAX);
  EXPECT_DOUBLE_EQ(m.evaluate(point(4000, 0, 0, 0.5)).gamma_used_rad, p.CAMMAX);
  // E <= 1 under limits.
  p.PEX1 = 1.8;
  p.PEX4 = 0.0;
  const MfModel m2(p);
  MfDetail d1, d2;
  m2.evaluate(point(4000, 0.1, 0), {}, &d1);
  m2.evaluate(point(4000, 0.1, 0), no_limits(), &d2);
  EXPECT_DOUBLE_EQ(d1.Ex, 1.0);
  EXPECT_GT(d2.Ex, 1.0);
}

TEST(MfOptions, ForcesOnlyEvaluationGivesTheSameForces) {
  for (const auto& f : all_files()) {
    SCOPED_TRACE(f);
    const MfModel m(load_tir(f));
    for (const MfInput& in : {point(3000, 0.07, -0.05, 0.02), point(6000, -0.2, 0.1, -0.03, 0.6)}) {
      const MfOutput a = m.evaluate(in);
      const MfOutput b = m.evaluate_forces(in);
      EXPECT_EQ(a.Fx_N, b.Fx_N);
      EXPECT_EQ(a.Fy_N, b.Fy_N);
      EXPECT_EQ(a.Mx_Nm, b.Mx_Nm);
      EXPECT_EQ(a.My_Nm, b.My_Nm);
      EXPECT_EQ(a.Mz_Nm, b.Mz_Nm);
      EXPECT_EQ(a.Re_m, b.Re_m);
      EXPECT_EQ(a.sigmay_m, b.sigmay_m);
      EXPECT_EQ(b.Rl_m, m.free_radius_m(b.omega_used_radps));  // not solved: the free radius
    }
  }
}

TEST(MfOptions, MxAndMyFadeBelowFzmin) {
  MfParams p = load_tir(tir("MagicFormula61_Parameters.tir"));
  p.FZMIN = 4000.0;
  for (const char* k : {"QSX2", "QSX3", "QSX4", "QSX10", "QSX12", "QSX13", "QSX14"}) *p.find(k) = 0;
  const MfModel m(p);
  const MfInput in = point(2000.0, 0.0, 0.0);
  const MfOutput lim = m.evaluate(in);
  const MfOutput raw = m.evaluate(in, no_limits());
  // Mx = R0 Fz QSX1 here: fades as (Fz/FZMIN)^2; My ~ (Fz/Fz0)^QSY7: fades as Fz/FZMIN.
  EXPECT_NEAR(lim.Mx_Nm / raw.Mx_Nm, 0.25, 1e-12);
  EXPECT_NEAR(lim.My_Nm / raw.My_Nm, std::pow(0.5, p.QSY7), 1e-12);
  // The forces themselves are evaluated at the actual load (not raised to FZMIN).
  EXPECT_DOUBLE_EQ(lim.Fz_used_N, 2000.0);
}

TEST(MfOptions, EveryOutputFiniteOverWideInputsAndAllOptionCombinations) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& f : all_files()) {
    SCOPED_TRACE(f);
    const MfModel m(load_tir(f));
    for (int combo = 0; combo < 8; ++combo) {
      MfOptions o;
      o.limits = combo & 1;
      o.turn_slip = combo & 2;
      o.book_slip = combo & 4;
      for (int i = 0; i < 300; ++i) {
        MfInput in;
        in.Fz_N = 3.0 * m.params().FNOMIN * u(rng);
        in.kappa = -1.0 + 2.0 * u(rng);
        in.alpha_rad = -1.2 + 2.4 * u(rng);
        in.gamma_rad = -0.2 + 0.4 * u(rng);
        in.phit_1pm = -0.5 + u(rng);
        in.Vx_mps = -5.0 + 45.0 * u(rng);
        in.omega_radps = i % 2 ? 0.0 : 100.0 * u(rng);
        const MfOutput r = m.evaluate(in, o);
        for (double v :
             {r.Fx_N, r.Fy_N, r.Mx_Nm, r.My_Nm, r.Mz_Nm, r.Re_m, r.rho_m, r.Rl_m, r.a_m, r.b_m,
              r.t_m, r.Mzr_Nm, r.Kxk_N, r.Kya_Nprad, r.Cz_Npm, r.sigmax_m, r.sigmay_m}) {
          ASSERT_TRUE(std::isfinite(v)) << "combo " << combo << " point " << i;
        }
      }
    }
  }
}

TEST(MfOptions, LowSpeedAndStandstillStayFiniteAndVanish) {
  for (const auto& f : all_files()) {
    SCOPED_TRACE(f);
    const MfModel m(load_tir(f));
    const double Fz = std::max(m.params().FNOMIN, m.params().FZMIN);
    const MfOutput o = m.evaluate(point(Fz, 0.2, 0.1, 0.0, 0.0));
    for (double v : {o.Fx_N, o.Fy_N, o.Mx_Nm, o.My_Nm, o.Mz_Nm, o.Re_m, o.rho_m, o.Rl_m}) {
      EXPECT_TRUE(std::isfinite(v));
    }
    // At standstill the slips are scaled to zero: no force from kappa or alpha.
    EXPECT_NEAR(o.Fx_N, 0.0, 1e-6 * Fz);
    EXPECT_NEAR(o.Mz_Nm, 0.0, 1e-6 * Fz);
    // Zero load: zero forces.
    const MfOutput z = m.evaluate(point(0.0, 0.1, 0.1));
    EXPECT_EQ(z.Fx_N, 0.0);
    EXPECT_EQ(z.Fy_N, 0.0);
  }
}

TEST(MfOptions, BookSlipUsesTanAlphaAndSinGamma) {
  const MfModel m(load_tir(tir("MagicFormula61_Parameters.tir")));
  MfOptions book;
  book.book_slip = true;
  const double a = 0.3;
  // Book alpha* = tan(alpha): evaluating alpha with --book-slip equals evaluating
  // atan... i.e. the TNO form at alpha_T with alpha_T = tan(alpha) (pure Fy, no camber).
  const MfOutput ob = m.evaluate(point(5000, 0.0, a), book);
  MfDetail dt;
  m.evaluate(point(5000, 0.0, std::tan(a)), no_limits(), &dt);
  MfDetail db;
  MfOptions book_nl = book;
  book_nl.limits = false;
  m.evaluate(point(5000, 0.0, a), book_nl, &db);
  EXPECT_NEAR(db.Fy0_N, dt.Fy0_N, 1e-9 * std::abs(dt.Fy0_N));
  EXPECT_TRUE(std::isfinite(ob.Fy_N));
}

TEST(MfTurnSlip, ZeroSpinEqualsTurnSlipOffAndSpinReducesPeaks) {
  const MfModel m(load_tir(tir("MagicFormula61_Parameters.tir")));
  MfOptions ts;
  ts.turn_slip = true;
  const MfInput in = point(5000, 0.05, 0.04, 0.0);
  const MfOutput a = m.evaluate(in);
  const MfOutput b = m.evaluate(in, ts);
  EXPECT_NEAR(a.Fx_N, b.Fx_N, 1e-9 * std::abs(a.Fx_N));
  EXPECT_NEAR(a.Fy_N, b.Fy_N, 1e-9 * std::abs(a.Fy_N));
  EXPECT_NEAR(a.Mz_Nm, b.Mz_Nm, 1e-9 * std::abs(a.Mz_Nm));
  MfInput spin = point(5000, 0.3, 0.3, 0.0);
  spin.phit_1pm = 0.5;
  MfDetail d;
  const MfOutput c = m.evaluate(spin, ts, &d);
  const MfOutput c0 = m.evaluate(point(5000, 0.3, 0.3, 0.0), ts);
  EXPECT_LT(d.zeta[1], 1.0);
  EXPECT_LT(d.zeta[2], 1.0);
  EXPECT_LT(std::abs(c.Fx_N), std::abs(c0.Fx_N));
  // Camber-induced spin: with turn slip on, gamma enters through phi and still pushes
  // the side force the way the camber stiffness does.
  const double fy0 = m.evaluate(point(5000, 0.0, 0.0), ts).Fy_N;
  const double fyg = m.evaluate(point(5000, 0.0, 0.0, 0.05), ts).Fy_N;
  EXPECT_LT(fyg - fy0, 0.0);
}

TEST(MfPressure, SlipStiffnessFollowsThePressureTerms) {
  const MfModel m(load_tir(tir("MagicFormula61_Parameters.tir")));
  const MfParams& p = m.params();
  MfInput in = point(p.FNOMIN, 0.0, 0.0);
  in.p_Pa = 1.2 * p.NOMPRES;
  const MfOutput hi = m.evaluate(in);
  in.p_Pa = p.NOMPRES;
  const MfOutput nom = m.evaluate(in);
  const double dpi = 0.2;
  EXPECT_NEAR(hi.Kxk_N / nom.Kxk_N, 1.0 + p.PPX1 * dpi + p.PPX2 * dpi * dpi, 1e-12);
  EXPECT_NEAR(hi.mux / nom.mux, 1.0 + p.PPX3 * dpi + p.PPX4 * dpi * dpi, 1e-12);
  // MF 5.2 has no pressure model.
  const MfModel m52(load_tir(tir("MagicFormula52_Parameters.tir")));
  MfInput i52 = point(4000, 0.05, 0.02);
  i52.p_Pa = 150000;
  const double f1 = m52.evaluate(i52).Fx_N;
  i52.p_Pa = 350000;
  EXPECT_DOUBLE_EQ(m52.evaluate(i52).Fx_N, f1);
}

TEST(MfVertical, DeflectionIsTheInverseOfTheVerticalForce) {
  for (const char* f : {"MagicFormula52_Parameters.tir", "MagicFormula61_Parameters.tir",
                        "MagicFormula62_Parameters.tir", "chrono_HMMWV_Pac02Tire.tir",
                        "chrono_335_65R22_5_G275MSA_60psi.tir"}) {
    SCOPED_TRACE(f);
    const MfModel m(load_tir(tir(f)));
    const double Fz = std::max(m.params().FNOMIN, m.params().FZMIN);
    MfInput in = point(Fz, 0.03, 0.04, 0.02);
    const MfOutput o = m.evaluate(in, no_limits());
    MfVerticalInput vi;
    vi.deflection_m = m.free_radius_m(o.omega_used_radps) - o.Rl_m;
    vi.Fx_N = o.Fx_N;
    vi.Fy_N = o.Fy_N;
    vi.gamma_rad = in.gamma_rad;
    vi.omega_radps = o.omega_used_radps;
    EXPECT_NEAR(m.vertical_force(vi).Fz_N, Fz, 1e-6 * Fz);
    EXPECT_GT(o.Cz_Npm, 0.0);
    EXPECT_NEAR(o.Cz_Npm, Fz / o.rho_m, 1e-9 * o.Cz_Npm);
  }
}

TEST(MfVertical, NominalTangentStiffnessIsCz0AndBottomingAdds) {
  const MfModel m(load_tir(tir("MagicFormula61_Parameters.tir")));
  const MfParams& p = m.params();
  // Find the deflection at Fz = Fz0 (free rolling, no forces) by bisection.
  MfVerticalInput vi;
  double lo = 0.0, hi = 0.2;
  for (int i = 0; i < 200; ++i) {
    vi.deflection_m = 0.5 * (lo + hi);
    (m.vertical_force(vi).Fz_N < p.FNOMIN ? lo : hi) = vi.deflection_m;
  }
  EXPECT_NEAR(m.vertical_force(vi).stiffness_Npm, p.VERTICAL_STIFFNESS,
              1e-6 * p.VERTICAL_STIFFNESS);
  // Bottoming: below RIM_RADIUS + BOTTOM_OFFST the bottoming spring adds BOTTOM_STIFF.
  const double rho_b = p.UNLOADED_RADIUS * p.Q_RE0 - p.RIM_RADIUS - p.BOTTOM_OFFST;
  vi.deflection_m = rho_b - 1e-4;
  const double k_before = m.vertical_force(vi).stiffness_Npm;
  vi.deflection_m = rho_b + 1e-4;
  const double k_after = m.vertical_force(vi).stiffness_Npm;
  if (p.BOTTOM_STIFF > 0.0) {
    EXPECT_NEAR(k_after - k_before, p.BOTTOM_STIFF, 0.01 * p.BOTTOM_STIFF);
  }
  // Damping adds c * rate.
  vi.deflection_m = 0.01;
  const double f0 = m.vertical_force(vi).Fz_N;
  vi.deflection_rate_mps = 0.1;
  EXPECT_NEAR(m.vertical_force(vi).Fz_N - f0, 0.1 * p.VERTICAL_DAMPING, 1e-9);
}

TEST(MfVertical, TangentStiffnessMatchesFiniteDifferences) {
  for (const char* f : {"MagicFormula61_Parameters.tir", "MagicFormula62_Parameters.tir"}) {
    SCOPED_TRACE(f);
    const MfModel m(load_tir(tir(f)));
    MfVerticalInput vi;
    vi.Fx_N = 2500.0;
    vi.Fy_N = -3000.0;
    vi.gamma_rad = 0.04;
    vi.omega_radps = 40.0;
    for (double rho : {0.005, 0.015, 0.03}) {
      const double h = 1e-7;
      vi.deflection_m = rho + h;
      const double fp = m.vertical_force(vi).Fz_N;
      vi.deflection_m = rho - h;
      const double fm = m.vertical_force(vi).Fz_N;
      vi.deflection_m = rho;
      const double k = m.vertical_force(vi).stiffness_Npm;
      EXPECT_NEAR(k, (fp - fm) / (2 * h), 1e-5 * std::abs(k));
    }
  }
}

TEST(MfGeometry, RollingRadiusAndOmegaEstimate) {
  const MfModel m(load_tir(tir("MagicFormula61_Parameters.tir")));
  const MfParams& p = m.params();
  // omega not given: omega = (1 + kappa) Vx / Re, self-consistently.
  MfInput in = point(5000, 0.1, 0.0, 0.0, 20.0);
  const MfOutput o = m.evaluate(in);
  EXPECT_NEAR(o.omega_used_radps * o.Re_m, 1.1 * 20.0, 1e-9);
  EXPECT_NEAR(o.Re_m, m.effective_rolling_radius_m(5000, o.omega_used_radps), 1e-12);
  // omega given: used as is.
  in.omega_radps = 50.0;
  EXPECT_DOUBLE_EQ(m.evaluate(in).omega_used_radps, 50.0);
  // Unloaded and not spinning: Re = R0 Q_RE0.
  EXPECT_NEAR(m.effective_rolling_radius_m(0.0, 0.0), p.UNLOADED_RADIUS * p.Q_RE0, 1e-15);
  // Loaded radius below the free radius, Re between the two (radial tyre).
  EXPECT_LT(o.Rl_m, m.free_radius_m(o.omega_used_radps));
  EXPECT_GT(o.Re_m, o.Rl_m);
  // Contact patch grows with load; relaxation lengths are K / C (6.x).
  const MfOutput o2 = m.evaluate(point(8000, 0.1, 0.0, 0.0, 20.0));
  EXPECT_GT(o2.a_m, o.a_m);
  EXPECT_GT(o2.b_m, o.b_m);
  EXPECT_NEAR(o.sigmax_m, o.Kxk_N / o.Cx_Npm, 1e-12);
  EXPECT_NEAR(o.sigmay_m, std::abs(o.Kya_Nprad) / o.Cy_Npm, 1e-12);
}

}  // namespace
}  // namespace bt::mf

namespace bt::mf {
namespace {

// One rolling-radius law: the public effective_rolling_radius_m is the evaluation's
// R_e (given spin) at every load, and above FZMAX it stays at its FZMAX value (the
// evaluation clamps the load there) instead of falling without bound.
TEST(MfRollingRadius, PublicLawIsTheEvaluationsAndStaysPositiveAboveFzmax) {
  for (const std::string& f : all_files()) {
    const MfModel m(load_tir(f));
    const MfParams& p = m.params();
    const double omega = 50.0;
    for (double fz : {0.0, 0.5 * p.FNOMIN, p.FNOMIN, 2.0 * p.FNOMIN, 50.0 * p.FNOMIN}) {
      MfInput in = point(fz, 0.0, 0.0);
      in.omega_radps = omega;
      EXPECT_DOUBLE_EQ(m.effective_rolling_radius_m(fz, omega), m.evaluate(in).Re_m) << f << fz;
    }
    if (std::isfinite(p.FZMAX)) {
      const double at_max = m.effective_rolling_radius_m(p.FZMAX, omega);
      EXPECT_EQ(m.effective_rolling_radius_m(100.0 * p.FZMAX, omega), at_max) << f;
      EXPECT_GT(m.effective_rolling_radius_m(100.0 * p.FZMAX, omega), 0.0) << f;
      // Below FZMAX the radius still falls with load (the law is not clamped there).
      EXPECT_LT(m.effective_rolling_radius_m(0.9 * p.FZMAX, omega),
                m.effective_rolling_radius_m(0.5 * p.FZMAX, omega))
          << f;
    }
  }
}

}  // namespace
}  // namespace bt::mf
