// The thesis .tire reader: the shipped 205/60R15 file loads with the values of the
// thesis's appendix A.2; malformed files fail with file:line:key messages; the mapped
// parameters reproduce the 2006 relations they stand for (linear vertical spring
// F_z = p_z1 F_z0/R_0 rho, R_e at the nominal load, rolling resistance A.5.63).
#include "magicformula/pacejka2006_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <cmath>
#include <numbers>
#include <string>

#include "magicformula/mf_model.h"
#include "magicformula/mf_tir_reader.h"

namespace bt::mf {
namespace {

std::string thesis_path() {
  return std::string(BT_SOURCE_DIR) + "/examples/thesis_205_60R15.tire";
}

// Expects parse_pacejka2006_text to throw with a message containing `needle`.
void expect_error(const std::string& text, const std::string& needle) {
  try {
    parse_pacejka2006_text(text, "bad.tire");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const TirError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message '" << e.what() << "' lacks '" << needle << "'";
  }
}

const char* kMinimal =
    "R_0 = 0.3\nR_e = 0.29\nF_z0 = 3000\nV_0 = 16\nC_Fx = 4e5\nC_Fy = 1.5e5\np_z1 = 12\n"
    "p_Cx1 = 1.6\np_Dx1 = 1.1\np_Kx1 = 20\np_Cy1 = 1.3\np_Dy1 = -1\np_Ky1 = -15\n"
    "q_Bz1 = 9\nq_Cz1 = 1.2\nq_Dz1 = 0.1\n";

TEST(Pacejka2006File, ThesisFileLoadsWithAppendixValues) {
  const Pacejka2006File f = load_pacejka2006_file(thesis_path());
  const MfParams& p = f.params;
  EXPECT_EQ(p.version, MfVersion::mf61);
  EXPECT_DOUBLE_EQ(p.UNLOADED_RADIUS, 0.313);
  EXPECT_DOUBLE_EQ(f.effective_rolling_radius_m, 0.305);
  EXPECT_DOUBLE_EQ(f.contour_radius_m, 0.15);
  EXPECT_DOUBLE_EQ(p.FNOMIN, 4000.0);
  EXPECT_DOUBLE_EQ(p.LONGVL, 16.67);
  EXPECT_DOUBLE_EQ(p.LONGITUDINAL_STIFFNESS, 435000.0);
  EXPECT_DOUBLE_EQ(p.LATERAL_STIFFNESS, 166500.0);
  EXPECT_DOUBLE_EQ(p.PCX1, 1.685);
  EXPECT_DOUBLE_EQ(p.PKX1, 21.51);
  EXPECT_DOUBLE_EQ(p.PDY1, -0.990);
  EXPECT_DOUBLE_EQ(p.PKY1, -14.95);
  EXPECT_DOUBLE_EQ(p.PKY4, 2.0);
  EXPECT_DOUBLE_EQ(p.QBZ9, 18.47);
  EXPECT_DOUBLE_EQ(p.QDZ8, -0.296);
  EXPECT_DOUBLE_EQ(p.REX2, -0.0064359);  // written with a trailing ';'
  EXPECT_DOUBLE_EQ(p.RVY4, 35.44);
  EXPECT_DOUBLE_EQ(p.SSZ3, 0.731);
  EXPECT_DOUBLE_EQ(p.QSY1, 0.01);
  // Turn-slip names: p_epsGamPhi1 -> PECP1, q_BrPhi1 -> QBRP1, p_HyPhi4 -> PHYP4.
  EXPECT_DOUBLE_EQ(p.PECP1, 0.7);
  EXPECT_DOUBLE_EQ(p.QBRP1, 0.1);
  EXPECT_DOUBLE_EQ(p.PHYP4, -4.0);
  EXPECT_DOUBLE_EQ(p.QDRP2, -1.5);
  // Scaling factors as the file sets them (shifts switched off, no speed decay).
  EXPECT_DOUBLE_EQ(p.LHX, 0.0);
  EXPECT_DOUBLE_EQ(p.LVY, 0.0);
  EXPECT_DOUBLE_EQ(p.LMUV, 0.0);
  EXPECT_DOUBLE_EQ(p.LMUY, 1.0);
  // Derived: vertical stiffness p_z1 F_z0 / R_0 and the pressure from the header.
  EXPECT_DOUBLE_EQ(p.VERTICAL_STIFFNESS, 15.0 * 4000.0 / 0.313);
  EXPECT_DOUBLE_EQ(f.inflation_pressure_Pa, 2.2e5);
  EXPECT_DOUBLE_EQ(p.INFLPRES, p.NOMPRES);
  EXPECT_TRUE(has_pacejka2006_extension(thesis_path()));
  EXPECT_FALSE(has_pacejka2006_extension("a.tir"));
}

TEST(Pacejka2006File, MalformedFilesNameFileLineAndKey) {
  expect_error(std::string(kMinimal) + "p_Kxx1 = 3\n", "bad.tire:17: p_Kxx1: unknown parameter");
  expect_error(std::string(kMinimal) + "p_Ex1 = 0.3.4\n", "bad.tire:17: p_Ex1: expected a number");
  expect_error(std::string(kMinimal) + "p_Ex1 = nan\n", "bad.tire:17: p_Ex1");
  expect_error(std::string(kMinimal) + "p_Ex1 =\n", "bad.tire:17: p_Ex1: missing value");
  expect_error(std::string(kMinimal) + "p_Kx1 = 21\n",
               "bad.tire:17: p_Kx1: given twice (first on line 10)");
  expect_error(std::string(kMinimal) + "p_Ex1 0.3\n", "bad.tire:17: expected `name = value`");
  expect_error(std::string(kMinimal) + "lambda_muy = -1\n", "lambda_muy: scaling factors");
  expect_error("R_0 = 0.3\n", "bad.tire:1: R_e: required parameter missing");
  std::string bad_re = kMinimal;
  bad_re.replace(bad_re.find("R_e = 0.29"), 10, "R_e = 0.40");
  expect_error(bad_re, "bad.tire:2: R_e: must lie between");
  std::string bad_c = kMinimal;
  bad_c.replace(bad_c.find("C_Fx = 4e5"), 10, "C_Fx = -4e5");
  expect_error(bad_c, "bad.tire:5: C_Fx: must be > 0");
  EXPECT_THROW(load_pacejka2006_file("/nonexistent/x.tire"), TirError);
  // Comments, blank lines and a trailing ';' are fine.
  EXPECT_NO_THROW(parse_pacejka2006_text(
      std::string("% header\n\n") + kMinimal + "p_Ex1 = 0.3; % c\n", "ok.tire"));
}

TEST(Pacejka2006File, DerivedRelationsOfThe2006Form) {
  const Pacejka2006File f = load_pacejka2006_file(thesis_path());
  // A.5.61: rho = (R0 - rl) cos(gamma) + Rc (1 - cos(gamma)); zero when not touching.
  EXPECT_DOUBLE_EQ(pacejka2006_deflection_m(f, 0.293, 0.0), 0.313 - 0.293);
  const double g = 0.1;
  EXPECT_NEAR(pacejka2006_deflection_m(f, 0.293, g), 0.02 * std::cos(g) + 0.15 * (1 - std::cos(g)),
              1e-15);
  EXPECT_EQ(pacejka2006_deflection_m(f, 0.4, 0.0), 0.0);
  // A.5.63 at V_r = V_0: My = -Fz R0 q_sy1 pi/4, opposing forward rolling; odd in V_r.
  const double my = pacejka2006_rolling_resistance_Nm(f, 4000.0, 0.0, 16.67);
  EXPECT_NEAR(my, -4000.0 * 0.313 * 0.01 * std::numbers::pi / 4.0, 1e-12);
  EXPECT_NEAR(pacejka2006_rolling_resistance_Nm(f, 4000.0, 0.0, -16.67), -my, 1e-12);
  EXPECT_EQ(pacejka2006_rolling_resistance_Nm(f, 4000.0, 0.0, 0.0), 0.0);
}

TEST(Pacejka2006File, SteadyStateModelSeesTheMappedParameters) {
  const Pacejka2006File f = load_pacejka2006_file(thesis_path());
  const MfModel m(f.params);
  // Linear vertical spring: Fz = p_z1 F_z0 / R_0 rho.
  MfVerticalInput vin;
  vin.deflection_m = 0.02;
  EXPECT_NEAR(m.vertical_force(vin).Fz_N, 15.0 * 4000.0 / 0.313 * 0.02, 1e-6);
  // Effective rolling radius at the nominal load is the file's R_e.
  EXPECT_NEAR(m.effective_rolling_radius_m(4000.0, 0.0), 0.305, 1e-9);
  // Slip stiffness at nominal load: Kx = F_z0 p_Kx1 (A.5.?; dfz = 0, shifts off).
  MfInput in;
  in.Fz_N = 4000.0;
  in.Vx_mps = 10.0;
  const MfOutput o = m.evaluate(in);
  EXPECT_NEAR(o.Kxk_N, 4000.0 * 21.51, 1e-6 * 4000.0 * 21.51);
  // Relaxation lengths from slip over carcass stiffness (no PTX/PTY in the file).
  EXPECT_NEAR(o.sigmax_m, o.Kxk_N / 435000.0, 1e-9);
  EXPECT_NEAR(o.sigmay_m, std::abs(o.Kya_Nprad) / 166500.0, 1e-9);
  // Peak longitudinal friction mu_x = p_Dx1 at the nominal load.
  EXPECT_NEAR(o.mux, 1.210, 1e-9);
}

// The header pressure in another spelling ("1.8 BAR"), and names that look like
// coefficients but are not: a group without index, an unknown prefix, four letters,
// three digits, a turn-slip name without index.
TEST(Pacejka2006File, ReadsThePressureAndRefusesNearMissNames) {
  std::ifstream in(thesis_path());
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::size_t at = text.find("2.2bar");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 6, "1.8 BAR");
  EXPECT_DOUBLE_EQ(parse_pacejka2006_text(text, "p.tire").inflation_pressure_Pa, 1.8e5);
  for (const char* bad : {"p_Kx = 1", "x_Kx1 = 1", "p_Kxyz1 = 1", "p_Kx123 = 1", "p_KxPhi = 1"}) {
    EXPECT_THROW(parse_pacejka2006_text(text + bad + "\n", "bad.tire"), TirError) << bad;
  }
}

}  // namespace
}  // namespace bt::mf
