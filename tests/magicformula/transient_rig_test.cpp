// The Magic Formula tyre on the rig (engine/tyre_mf.h) with the thesis's 205/60R15
// file, against closed forms: a damped drop settles at the static deflection m g / C_z
// of the linear vertical spring F_z = p_z1 F_z0/R_0 rho; a free-rolling towed wheel
// settles where the tyre's F_x balances the rolling-resistance moment (F_x r_l = M_y,
// M_y from A.5.63); a towed wheel at a slip angle builds its side force over the
// relaxation length and ends at the steady-state value; start-up from standstill
// stays finite.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/scenario_reader.h"
#include "engine/simulation.h"
#include "engine/tyre_mf.h"
#include "magicformula/mf_model.h"
#include "magicformula/pacejka2006_file.h"

namespace bt::engine {
namespace {

std::string tire_path() {
  return std::string(BT_SOURCE_DIR) + "/examples/thesis_205_60R15.tire";
}

std::string tyre_section(const std::string& extra = "") {
  return "[tyre]\nmodel = \"magic_formula\"\nproperty_file = \"" + tire_path() + "\"\n" + extra +
         "\n[ground]\ntype = \"plane\"\n";
}

void run_to_end(Simulation& sim) {
  while (!sim.done()) sim.step();
}

TEST(MfTyreOnRig, DropSettlesAtStaticDeflection) {
  ScenarioDocument doc = ScenarioDocument::from_string(
      "[scenario]\nkind = \"drop\"\nduration_s = 2.0\ndt_s = 0.001\n"
      "[rig]\nmass_kg = 25.0\n[rig.z]\nmotion = \"free\"\ninitial_m = 0.35\n" +
          tyre_section("vertical_damping_Nspm = 800.0"),
      "drop.toml");
  Simulation sim(doc);
  double fz_max = 0.0;
  while (!sim.done()) {
    sim.step();
    fz_max = std::max(fz_max, sim.tyre_output().F_H.z());
  }
  const double cz = 15.0 * 4000.0 / 0.313;  // p_z1 F_z0 / R_0
  const double rho_static = 25.0 * 9.81 / cz;
  EXPECT_NEAR(sim.rim().p_W.z(), 0.313 - rho_static, 2e-6);
  EXPECT_NEAR(sim.tyre_output().F_H.z(), 25.0 * 9.81, 0.5);
  // The fall from 0.35 m (3.7 cm above touch-down) hits far harder than the weight:
  // undamped estimate m g + sqrt(2 m g h cz) ~ 1.4 kN.
  EXPECT_GT(fz_max, 1000.0);
  EXPECT_LT(fz_max, 2000.0);
}

TEST(MfTyreOnRig, FreeRollingGivesRollingResistanceOnly) {
  // Quarter-car load (F_z = 4000 N), towed at 10 m/s, spin free, starting at the
  // free-rolling spin rate.
  const double m = 4000.0 / 9.81;
  ScenarioDocument doc = ScenarioDocument::from_string(
      "[scenario]\nkind = \"pull\"\nduration_s = 2.0\ndt_s = 0.001\n"
      "[rig]\nmass_kg = " +
          std::to_string(m) +
          "\nsettle = true\n[rig.x]\nmotion = \"rate\"\nvelocity_mps = 10.0\n"
          "[rig.phi]\nmotion = \"free\"\nrate_radps = 32.7868852\n" +
          tyre_section(),
      "free_rolling.toml");
  Simulation sim(doc);
  run_to_end(sim);
  const TyreOutput& o = sim.tyre_output();
  const mf::Pacejka2006File f = mf::load_pacejka2006_file(tire_path());
  const mf::MfModel model(f.params);
  EXPECT_NEAR(o.F_H.z(), 4000.0, 1.0);
  // Torque balance of the free wheel: F_x r_l = M_y.
  const double rl = o.loaded_radius_m;
  const double omega = sim.rim().omega_radps;
  const double re = model.effective_rolling_radius_m(o.F_H.z(), omega);
  const double my = -o.F_H.z() * 0.313 * 0.01 * std::atan(re * omega / 16.67);  // A.5.63
  EXPECT_NEAR(o.M_H.y(), my, 1e-3 * std::abs(my));
  EXPECT_NEAR(o.F_H.x(), my / rl, 0.01 * std::abs(my / rl));
  EXPECT_LT(o.F_H.x(), 0.0);  // a resistance
  EXPECT_LT(std::abs(o.F_H.x()), 30.0);
  // Side force: only the kappa-induced ply-steer term S_Vykappa of the combined-slip
  // F_y (r_Vy*) at this small resistance slip, exactly as the steady-state MF gives it.
  mf::MfInput in;
  in.Fz_N = o.F_H.z();
  in.kappa = o.slip;
  in.Vx_mps = 10.0;
  in.omega_radps = omega;
  EXPECT_NEAR(o.F_H.y(), model.evaluate(in).Fy_N, 1e-6);
  EXPECT_LT(std::abs(o.F_H.y()), 5.0);
  // Nearly free rolling: Omega Re = V up to the slip that makes the resistance force.
  EXPECT_NEAR(omega * re, 10.0, 0.01);
}

TEST(MfTyreOnRig, SideForceBuildsOverRelaxationLength) {
  // Towed at 10 m/s with 2 deg of yaw: alpha = -2 deg (the wheel points left of its
  // path), the side force points left (+y) and builds as 1 - exp(-s/sigma_alpha).
  const double m = 4000.0 / 9.81;
  ScenarioDocument doc = ScenarioDocument::from_string(
      "[scenario]\nkind = \"pull\"\nduration_s = 0.5\ndt_s = 0.0005\n"
      "[rig]\nmass_kg = " +
          std::to_string(m) +
          "\nsettle = true\nyaw_deg = 2.0\n[rig.x]\nmotion = \"rate\"\nvelocity_mps = 10.0\n"
          "[rig.phi]\nmotion = \"free\"\nrate_radps = 32.7668\n" +
          tyre_section(),
      "yawed.toml");
  Simulation sim(doc);
  const mf::Pacejka2006File f = mf::load_pacejka2006_file(tire_path());
  const mf::MfModel model(f.params);
  mf::MfInput in;
  in.Fz_N = 4000.0;
  in.Vx_mps = 10.0 * std::cos(2.0 * M_PI / 180.0);
  const mf::MfOutput nominal = model.evaluate(in);
  const double sigma = nominal.sigmay_m;
  in.alpha_rad = -2.0 * M_PI / 180.0;
  const double fy_ss = model.evaluate(in).Fy_N;
  ASSERT_GT(fy_ss, 0.0);
  double fy_at_sigma = 0.0;
  const double t_sigma = sigma / in.Vx_mps;
  while (!sim.done()) {
    sim.step();
    if (fy_at_sigma == 0.0 && sim.t() >= t_sigma) fy_at_sigma = sim.tyre_output().F_H.y();
  }
  // After one relaxation length: 1 - 1/e of the final force (the load and the lateral
  // velocity are constant; the small lag of the first step aside).
  EXPECT_NEAR(fy_at_sigma / fy_ss, 1.0 - std::exp(-1.0), 0.03);
  // After 5 m (> 15 sigma): the steady-state force.
  EXPECT_NEAR(sim.tyre_output().F_H.y(), fy_ss, 0.002 * fy_ss);
}

TEST(MfTyreOnRig, SteadyStateModeAgreesWhenRolling) {
  // transient = false uses the kinematic slips directly: free rolling ends at the same
  // force balance F_x r_l = M_y as the transient model.
  const double m = 4000.0 / 9.81;
  for (bool transient : {true, false}) {
    ScenarioDocument doc = ScenarioDocument::from_string(
        "[scenario]\nkind = \"pull\"\nduration_s = 1.0\ndt_s = 0.001\n"
        "[rig]\nmass_kg = " +
            std::to_string(m) +
            "\nsettle = true\n[rig.x]\nmotion = \"rate\"\nvelocity_mps = 15.0\n"
            "[rig.phi]\nmotion = \"free\"\nrate_radps = 49.0\n" +
            tyre_section(std::string("transient = ") + (transient ? "true" : "false")),
        "free_rolling.toml");
    Simulation sim(doc);
    run_to_end(sim);
    const TyreOutput& o = sim.tyre_output();
    EXPECT_NEAR(o.F_H.x() * o.loaded_radius_m, o.M_H.y(), 1e-3 * std::abs(o.M_H.y()))
        << "transient = " << transient;
  }
}

TEST(MfTyreOnRig, CamberThrustMatchesSteadyState) {
  // A towed wheel at 3 deg camber (top toward -y): gamma = asin(y_C . n) = 3 deg, the
  // camber thrust points toward -y and equals the steady-state MF at that gamma; the
  // crown-contour deflection of A.5.61 carries the load.
  const double m = 4000.0 / 9.81;
  ScenarioDocument doc = ScenarioDocument::from_string(
      "[scenario]\nkind = \"pull\"\nduration_s = 1.0\ndt_s = 0.001\n"
      "[rig]\nmass_kg = " +
          std::to_string(m) +
          "\nsettle = true\ncamber_deg = 3.0\n[rig.x]\nmotion = \"rate\"\nvelocity_mps = 10.0\n"
          "[rig.phi]\nmotion = \"free\"\nrate_radps = 32.8\n" +
          tyre_section(),
      "camber.toml");
  Simulation sim(doc);
  run_to_end(sim);
  const TyreOutput& o = sim.tyre_output();
  const mf::Pacejka2006File f = mf::load_pacejka2006_file(tire_path());
  const mf::MfModel model(f.params);
  const double g = 3.0 * M_PI / 180.0;
  mf::MfInput in;
  in.Fz_N = o.F_H.z();
  in.kappa = o.slip;
  in.gamma_rad = g;
  in.Vx_mps = 10.0;
  in.omega_radps = sim.rim().omega_radps;
  const double fy = model.evaluate(in).Fy_N;
  EXPECT_LT(fy, 0.0);
  EXPECT_NEAR(o.F_H.y(), fy, 1e-3 * std::abs(fy));
  EXPECT_NEAR(o.F_H.z(), 4000.0, 1.0);
  // F_z = C_z rho with rho from A.5.61 at the loaded radius along the wheel plane.
  const double cz = 15.0 * 4000.0 / 0.313;
  EXPECT_NEAR(mf::pacejka2006_deflection_m(f, o.loaded_radius_m, g) * cz, o.F_H.z(), 1e-6 * 4000.0);
}

TEST(MfTyreOnRig, StartUpFromStandstillStaysFinite) {
  // Spin-up: the spin rate is ramped from 0 to 10 rad/s in 0.5 s, forward motion free.
  ScenarioDocument doc = ScenarioDocument::from_string(
      "[scenario]\nkind = \"spin_up\"\nduration_s = 3.0\ndt_s = 0.001\n"
      "[rig]\nmass_kg = 100.0\nsettle = true\n"
      "[rig.phi]\nmotion = \"ramp\"\nrate_radps = 10.0\nramp_duration_s = 0.5\n" +
          tyre_section(),
      "spin_up.toml");
  Simulation sim(doc);
  double fx_max = 0.0;
  while (!sim.done()) {
    sim.step();
    const TyreOutput& o = sim.tyre_output();
    ASSERT_TRUE(std::isfinite(o.F_H.x()) && std::isfinite(o.slip)) << sim.t();
    fx_max = std::max(fx_max, o.F_H.x());
  }
  // Traction pushed the wheel forward, and the hub ends close to Omega Re (small slip).
  EXPECT_GT(fx_max, 0.0);
  const mf::MfModel model(mf::load_pacejka2006_file(tire_path()).params);
  const double re = model.effective_rolling_radius_m(sim.tyre_output().F_H.z(), 10.0);
  EXPECT_NEAR(sim.rim().v_W.x(), 10.0 * re, 0.01);
  // The traction the wheel needed is bounded by friction (mu_x ~ 1.2).
  EXPECT_LT(fx_max, 1.25 * 100.0 * 9.81 * 1.25);
}

TEST(MfTyreOnRig, BadKeysNameTheKey) {
  ScenarioDocument doc = ScenarioDocument::from_string(
      "[scenario]\nkind = \"drop\"\n[tyre]\nmodel = \"magic_formula\"\n"
      "property_file = \"/nonexistent.tire\"\n",
      "bad.toml");
  try {
    Simulation sim(doc);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("property_file"), std::string::npos) << e.what();
  }
}

// USE_MODE's dynamics digit chooses the default of `transient`: 124 (MF 6.1 file) steady
// state, 14 (MF 5.2 file) relaxation; the scenario's key overrides; rigid ring refused.
TEST(MfTyreOnRig, UseModeDynamicsDigitChoosesTransient) {
  auto settings_of = [](const std::string& file, const std::string& extra) {
    ScenarioDocument doc = ScenarioDocument::from_string(
        "[scenario]\nkind = \"drop\"\nduration_s = 0.01\n[tyre]\nmodel = \"magic_formula\"\n"
        "property_file = \"" +
            std::string(BT_SOURCE_DIR) + "/examples/tir/" + file + "\"\n" + extra +
            "\n[ground]\ntype = \"plane\"\n",
        "use_mode.toml");
    Simulation sim(doc);
    return dynamic_cast<const MfTyreModel&>(sim.tyre()).settings();
  };
  EXPECT_FALSE(settings_of("MagicFormula61_Parameters.tir", "").transient);
  EXPECT_TRUE(settings_of("MagicFormula52_Parameters.tir", "").transient);
  EXPECT_TRUE(settings_of("MagicFormula61_Parameters.tir", "transient = true").transient);
  EXPECT_TRUE(settings_of("../thesis_205_60R15.tire", "").transient);  // no USE_MODE
  // A rigid-ring USE_MODE (424) without an explicit choice is refused.
  std::ifstream in(std::string(BT_SOURCE_DIR) + "/examples/tir/MagicFormula61_Parameters.tir");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  text.replace(text.find("USE_MODE                 =    124"), 33, "USE_MODE = 424");
  const std::string tmp = ::testing::TempDir() + "/rigid_ring.tir";
  std::ofstream(tmp) << text;
  ScenarioDocument doc = ScenarioDocument::from_string(
      "[scenario]\nkind = \"drop\"\n[tyre]\nmodel = \"magic_formula\"\nproperty_file = \"" + tmp +
          "\"\n[ground]\ntype = \"plane\"\n",
      "rr.toml");
  try {
    Simulation sim(doc);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("rigid-ring"), std::string::npos) << e.what();
  }
}

// [tyre] strict_tir: a .tir file without PCX1 and PDX1 is refused under property_file
// with the keys named; without it the tyre runs and reports them for run.json.
TEST(MfTyreOnRig, StrictTirRefusesAFileMissingCoefficients) {
  std::ifstream in(std::string(BT_SOURCE_DIR) + "/examples/tir/MagicFormula61_Parameters.tir");
  std::ostringstream text;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("PCX1 ", 0) != 0 && line.rfind("PDX1 ", 0) != 0) text << line << "\n";
  }
  const std::string tmp = ::testing::TempDir() + "/no_pcx1.tir";
  std::ofstream(tmp) << text.str();
  auto doc_with = [&](const std::string& extra) {
    return ScenarioDocument::from_string(
        "[scenario]\nkind = \"drop\"\nduration_s = 0.01\n[tyre]\nmodel = \"magic_formula\"\n"
        "property_file = \"" +
            tmp + "\"\n" + extra + "\n[ground]\ntype = \"plane\"\n",
        "strict.toml");
  };
  {
    ScenarioDocument doc = doc_with("");
    Simulation sim(doc);
    const std::vector<std::string> d = sim.tyre().defaulted_coefficients();
    ASSERT_GE(d.size(), 2u);
    EXPECT_EQ(d[0], "[LONGITUDINAL_COEFFICIENTS] PCX1 = 0");
    EXPECT_EQ(d[1], "[LONGITUDINAL_COEFFICIENTS] PDX1 = 0");
  }
  try {
    ScenarioDocument doc = doc_with("strict_tir = true");
    Simulation sim(doc);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("property_file"), std::string::npos) << m;
    EXPECT_NE(m.find("no_pcx1.tir: strict: 2 coefficient(s)"), std::string::npos) << m;
    EXPECT_NE(m.find("PCX1 = 0, [LONGITUDINAL_COEFFICIENTS] PDX1 = 0"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace bt::engine
