// USE_MODE and FE_METHOD of the .tir [MODEL] section: read (both numberings), refused
// where not implemented, and honoured in the steady-state evaluation.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "magicformula/mf_model.h"
#include "magicformula/mf_tir_reader.h"
#include "magicformula/pacejka2006_file.h"

namespace bt::mf {
namespace {

std::string tir(const std::string& name) {
  const char* src = std::getenv("BT_SOURCE_DIR");
  return std::string(src ? src : BT_SOURCE_DIR) + "/examples/tir/" + name;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The MF 6.1 example with its USE_MODE line replaced by `line`.
MfParams with_model_line(const std::string& file, const std::string& key, const std::string& line) {
  std::string text = slurp(tir(file));
  const auto at = text.find("\n" + key);
  EXPECT_NE(at, std::string::npos);
  const auto end = text.find('\n', at + 1);
  text.replace(at + 1, end - at - 1, line);
  return params_from_tir(parse_tir_text(text, file));
}

std::string error_of(const std::string& file, const std::string& key, const std::string& line) {
  try {
    with_model_line(file, key, line);
  } catch (const TirError& e) {
    return e.what();
  }
  return "";
}

MfInput point(double Fz, double kappa, double alpha, double gamma = 0.0) {
  MfInput in;
  in.Fz_N = Fz;
  in.kappa = kappa;
  in.alpha_rad = alpha;
  in.gamma_rad = gamma;
  in.Vx_mps = 16.0;
  return in;
}

TEST(MfUseMode, BothNumberingsAreRead) {
  const MfParams p61 = load_tir(tir("MagicFormula61_Parameters.tir"));  // 124
  EXPECT_EQ(p61.use_mode.value, 124);
  EXPECT_EQ(p61.use_mode.dynamics, 1);
  EXPECT_EQ(p61.use_mode.contact, 2);
  EXPECT_EQ(p61.use_mode.slip, MfSlipForces::combined);
  const MfParams p52 = load_tir(tir("MagicFormula52_Parameters.tir"));  // 14
  EXPECT_EQ(p52.use_mode.slip, MfSlipForces::combined);
  EXPECT_EQ(p52.use_mode.dynamics, 2);
  EXPECT_FALSE(p52.use_mode.mirrored);
  const MfParams m = with_model_line("MagicFormula52_Parameters.tir", "USE_MODE", "USE_MODE = -12");
  EXPECT_EQ(m.use_mode.slip, MfSlipForces::lateral);
  EXPECT_TRUE(m.use_mode.mirrored);
  EXPECT_EQ(
      with_model_line("MagicFormula61_Parameters.tir", "USE_MODE", "USE_MODE = 115").use_mode.slip,
      MfSlipForces::combined_turn_slip);
  EXPECT_TRUE(load_tir(tir("chrono_335_65R22_5_G275MSA_60psi.tir")).friction_ellipse);
}

TEST(MfUseMode, UnsupportedValuesAreRefusedWithFileLineAndKey) {
  const std::string e1 = error_of("MagicFormula52_Parameters.tir", "USE_MODE", "USE_MODE = 7");
  EXPECT_NE(e1.find("MagicFormula52_Parameters.tir:18: [MODEL] USE_MODE: 7"), std::string::npos)
      << e1;
  EXPECT_NE(
      error_of("MagicFormula52_Parameters.tir", "USE_MODE", "USE_MODE = 24").find("tens digit"),
      std::string::npos);
  EXPECT_NE(error_of("MagicFormula61_Parameters.tir", "USE_MODE", "USE_MODE = 164")
                .find("contact-method digit"),
            std::string::npos);
  EXPECT_NE(error_of("MagicFormula61_Parameters.tir", "USE_MODE", "USE_MODE = 2.5").find("integer"),
            std::string::npos);
  EXPECT_NE(error_of("chrono_335_65R22_5_G275MSA_60psi.tir", "FE_METHOD", "FE_METHOD = 'MAYBE'")
                .find("FE_METHOD"),
            std::string::npos);
  EXPECT_NE(error_of("MagicFormula61_Parameters.tir", "MC_CONTOUR_A", "MC_CONTOUR_A = 0.1")
                .find("motorcycle contour"),
            std::string::npos);
}

TEST(MfUseMode, SlipForceDigitSelectsTheChannels) {
  MfParams p = load_tir(tir("MagicFormula61_Parameters.tir"));
  const MfInput in = point(4500, 0.08, 0.1, 0.03);
  const MfOutput full = MfModel(p).evaluate(in);
  MfDetail d;
  MfModel(p).evaluate(in, {}, &d);

  p.use_mode.slip = MfSlipForces::uncombined;
  const MfOutput unc = MfModel(p).evaluate(in);
  EXPECT_DOUBLE_EQ(unc.Fx_N, d.Fx0_N);  // pure-slip forces
  EXPECT_DOUBLE_EQ(unc.Fy_N, d.Fy0_N);
  EXPECT_GT(std::abs(unc.Fx_N), std::abs(full.Fx_N));  // combined slip reduces them
  EXPECT_GT(std::abs(unc.Fy_N), std::abs(full.Fy_N));
  // Uncombined Mz is the pure-slip Mz at this alpha: independent of kappa.
  MfInput k0 = in;
  k0.kappa = 0.0;
  EXPECT_NEAR(unc.Mz_Nm, MfModel(p).evaluate(k0).Mz_Nm, 1e-9 * std::abs(unc.Mz_Nm));

  p.use_mode.slip = MfSlipForces::longitudinal;
  const MfOutput lon = MfModel(p).evaluate(in);
  EXPECT_DOUBLE_EQ(lon.Fx_N, d.Fx0_N);
  EXPECT_EQ(lon.Fy_N, 0.0);
  EXPECT_EQ(lon.Mz_Nm, 0.0);
  EXPECT_EQ(lon.Mx_Nm, 0.0);
  EXPECT_NE(lon.My_Nm, 0.0);

  p.use_mode.slip = MfSlipForces::lateral;
  const MfOutput lat = MfModel(p).evaluate(in);
  EXPECT_EQ(lat.Fx_N, 0.0);
  EXPECT_EQ(lat.My_Nm, 0.0);
  EXPECT_DOUBLE_EQ(lat.Fy_N, d.Fy0_N);
  EXPECT_DOUBLE_EQ(lat.Mz_Nm, unc.Mz_Nm);

  p.use_mode.slip = MfSlipForces::none;
  const MfOutput none = MfModel(p).evaluate(in);
  EXPECT_EQ(none.Fx_N, 0.0);
  EXPECT_EQ(none.Fy_N, 0.0);
  EXPECT_EQ(none.Mz_Nm, 0.0);
  EXPECT_GT(none.rho_m, 0.0);  // Fz-only mode still gives the vertical deflection

  // 5: combined slip with turn slip, the same as asking for turn slip explicitly.
  p.use_mode.slip = MfSlipForces::combined_turn_slip;
  MfInput ts = in;
  ts.phit_1pm = 0.05;
  MfParams p4 = p;
  p4.use_mode.slip = MfSlipForces::combined;
  MfOptions o;
  o.turn_slip = true;
  EXPECT_DOUBLE_EQ(MfModel(p).evaluate(ts).Fy_N, MfModel(p4).evaluate(ts, o).Fy_N);
  EXPECT_NE(MfModel(p).evaluate(ts).Fy_N, MfModel(p4).evaluate(ts).Fy_N);
}

TEST(MfUseMode, NegativeMode52MirrorsTheCharacteristics) {
  const MfParams p = load_tir(tir("MagicFormula52_Parameters.tir"));
  MfParams m = p;
  m.use_mode.mirrored = true;
  const MfInput in = point(4000, 0.05, 0.07, 0.02);
  MfInput neg = in;
  neg.alpha_rad = -in.alpha_rad;
  neg.gamma_rad = -in.gamma_rad;
  const MfOutput a = MfModel(m).evaluate(in);
  const MfOutput b = MfModel(p).evaluate(neg);
  EXPECT_DOUBLE_EQ(a.Fy_N, -b.Fy_N);
  EXPECT_DOUBLE_EQ(a.Mz_Nm, -b.Mz_Nm);
  EXPECT_DOUBLE_EQ(a.Mx_Nm, -b.Mx_Nm);
  EXPECT_DOUBLE_EQ(a.Fx_N, b.Fx_N);
}

TEST(MfFrictionEllipse, CombinedForcesLieOnTheEllipseThroughThePeaks) {
  // The truck file: FE_METHOD = 'YES' and no combined-slip coefficients (RBY1 = 0).
  const MfParams p = load_tir(tir("chrono_335_65R22_5_G275MSA_60psi.tir"));
  ASSERT_TRUE(p.friction_ellipse);
  const MfModel m(p);
  MfOptions o;
  o.limits = false;
  const double Fz = p.FNOMIN;
  for (double k : {-0.3, -0.08, 0.04, 0.2}) {
    for (double a : {-0.2, -0.05, 0.03, 0.15}) {
      SCOPED_TRACE(std::to_string(k) + " " + std::to_string(a));
      MfDetail d;
      const MfOutput out = m.evaluate(point(Fz, k, a), o, &d);
      // Weights in (0, 1]: combined slip never increases a force.
      EXPECT_GT(d.Gxa, 0.0);
      EXPECT_LE(d.Gxa, 1.0);
      EXPECT_GT(d.Gyk, 0.0);
      EXPECT_LE(d.Gyk, 1.0);
      // Friction used over the peak, per axis: inside the ellipse through both peaks
      // (on it when both pure-slip forces are at their peaks), as the method intends.
      const double ux = d.Gxa * std::abs(d.Fx0_N - d.SVx_N) / std::abs(d.Dx_N);
      const double uy = d.Gyk * std::abs(d.Fy0_N - d.SVy_N) / std::abs(d.Dy_N);
      EXPECT_LE(ux * ux + uy * uy, 1.0 + 1e-12);
      EXPECT_NEAR(out.Fx_N, d.Gxa * d.Fx0_N, 1e-9 * std::abs(d.Fx0_N));
      EXPECT_NEAR(out.Fy_N, d.Gyk * d.Fy0_N, 1e-9 * std::abs(d.Fy0_N));
    }
  }
  // Pure slip along one axis, measured from the shifted origin: the other weight is 1.
  MfDetail d0;
  m.evaluate(point(Fz, 0.1, 0.0), o, &d0);
  EXPECT_LT(d0.Gxa, 1.0);  // ply-steer offsets: alpha = 0 is not zero shifted side slip
  // Growing longitudinal slip at a fixed slip angle takes side force away, monotonically.
  double last = 2.0;
  for (double k : {0.02, 0.1, 0.3, 0.8}) {
    MfDetail d;
    m.evaluate(point(Fz, k, 0.05), o, &d);
    EXPECT_LT(d.Gyk, last);
    last = d.Gyk;
  }
  EXPECT_LT(last, 0.5);
}

}  // namespace
}  // namespace bt::mf

namespace bt::mf {
namespace {

// The side force at zero slip angle and camber of the thesis file (the straight-line
// acceleration/braking example): with the file's own shift scalings (lambda_Hy =
// lambda_Vy = 1) it is the ply-steer/conicity offset, Fy = Dy sin(Cy atan(By SHy - Ey
// (By SHy - atan(By SHy)))) + SVy, about -233 N at 4000 N; with the shift coefficients
// zeroed it vanishes; with the example's lambda_Hy = lambda_Vy = 0 what remains under
// drive is only the kappa-induced side force SVyk.
TEST(MfZeroSlipSideForce, IsThePlySteerConicityOffset) {
  const char* src = std::getenv("BT_SOURCE_DIR");
  const std::string path =
      std::string(src ? src : BT_SOURCE_DIR) + "/examples/thesis_205_60R15.tire";
  MfParams p = load_pacejka2006_file(path).params;
  EXPECT_EQ(p.LHY, 0.0);
  EXPECT_EQ(p.LVY, 0.0);
  p.LHY = p.LVY = 1.0;
  MfInput in;
  in.Fz_N = 4000.0;
  in.Vx_mps = 13.3;
  MfDetail d;
  const MfOutput o = MfModel(p).evaluate(in, {}, &d);
  const double bx = d.By * d.SHy;
  const double closed =
      d.Dy_N * std::sin(d.Cy * std::atan(bx - d.Ey * (bx - std::atan(bx)))) + d.SVy_N;
  EXPECT_NEAR(o.Fy_N, closed, 1e-9 * std::abs(closed));
  EXPECT_NEAR(o.Fy_N, -233.4, 0.5);
  MfParams none = p;
  none.PHY1 = none.PHY2 = none.PVY1 = none.PVY2 = 0.0;
  EXPECT_NEAR(MfModel(none).evaluate(in).Fy_N, 0.0, 1e-9);
  // The example's file under drive: only SVyk.
  const MfParams ex = load_pacejka2006_file(path).params;
  in.kappa = 0.007;
  MfDetail dk;
  const MfOutput ok = MfModel(ex).evaluate(in, {}, &dk);
  EXPECT_NEAR(ok.Fy_N, dk.SVyk_N, 1e-9);
  EXPECT_GT(std::abs(ok.Fy_N), 10.0);
}

}  // namespace
}  // namespace bt::mf
