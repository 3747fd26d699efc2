// The thesis scenarios A (pull) and B (spin-up) with the friction laws, run through the
// engine's Simulation on the shipped example files (examples/pull.toml, spin_up.toml).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "engine/scenario_reader.h"
#include "engine/simulation.h"
#include "engine/slip_sweep.h"
#include "tests/test_support.h"

namespace bt::engine {
namespace {

ScenarioDocument example(const std::string& name) {
  return ScenarioDocument::from_file(std::string(BT_SOURCE_DIR) + "/examples/" + name);
}

TEST(FrictionScenario, PullSpinsUpToVOverR) {
  // Thesis Figs 3.9-3.10: omega -> v / r = 0.5 / 0.295 = 1.695 rad/s, F_x -> 0.
  ScenarioDocument doc = example("pull.toml");
  doc.apply_override("scenario.duration_s=0.4");
  Simulation sim(doc);
  double Fx0 = 0.0;
  while (!sim.done()) {
    sim.step();
    if (sim.step_index() == 1) Fx0 = sim.tyre_output().F_H.x();
  }
  const double w_free = 0.5 / 0.295;
  EXPECT_NEAR(sim.rim().omega_radps, w_free, 0.01 * w_free);
  EXPECT_LT(Fx0, -100.0);  // braking force at the start (locked wheel, s = 1)
  EXPECT_LT(std::abs(sim.tyre_output().F_H.x()), 0.01 * std::abs(Fx0));
}

TEST(FrictionScenario, SpinUpAcceleratesWhileSlipFalls) {
  // Thesis Figs 3.11-3.12: from standstill with omega = 0.4 rad/s the hub's forward
  // speed rises monotonically towards r omega while the drive slip falls.
  ScenarioDocument doc = example("spin_up.toml");
  doc.apply_override("scenario.duration_s=0.2");
  Simulation sim(doc);
  const double r = 0.295;
  double v_prev = sim.rim().v_W.x(), s_prev = 1.0;
  while (!sim.done()) {
    sim.step();
    const double v = sim.rim().v_W.x(), w = sim.rim().omega_radps;
    const double s = 1.0 - v / (r * w);  // thesis drive slip, eq. (3.21)
    ASSERT_GE(v, v_prev) << "t = " << sim.t();
    ASSERT_LE(s, s_prev + 1e-12) << "t = " << sim.t();
    ASSERT_GT(sim.tyre_output().F_H.x(), -1e-6);  // traction forward
    v_prev = v;
    s_prev = s;
  }
  EXPECT_NEAR(v_prev, r * 0.4, 1e-3 * r * 0.4);
  EXPECT_LT(s_prev, 1e-3);
}

TEST(FrictionScenario, EveryLawRunsBothScenariosFromStandstill) {
  for (const char* law : {"kinematic", "coulomb", "stick_slip"}) {
    for (const char* file : {"pull.toml", "spin_up.toml"}) {
      SCOPED_TRACE(std::string(law) + " " + file);
      ScenarioDocument doc = example(file);
      doc.apply_override("scenario.duration_s=0.15");
      doc.apply_override(std::string("friction.law=\"") + law + "\"");
      try {
        Simulation sim(doc);
        while (!sim.done()) sim.step();  // throws RunError on NaN or Newton failure
        EXPECT_TRUE(sim.tyre_output().F_W.allFinite());
        // The free coordinate has moved forward: the towed wheel (pull, v_x prescribed)
        // is spun up by the ground, the driven wheel (spin_up, omega prescribed) rolls on.
        if (file[0] == 'p') {
          EXPECT_GT(sim.rim().omega_radps, 0.0);
        } else {
          EXPECT_GT(sim.rim().v_W.x(), 0.0);
        }
      } catch (const ScenarioError& e) {
        ADD_FAILURE() << e.what();
      }
    }
  }
}

// A small net so the sweep runs in well under a second.
const char* kSweep = R"(
[slip_sweep]
laws = "kinematic, stick_slip"
load_N = 1500.0
speed_mps = 1.0
kappa_min = -0.2
kappa_max = 0.2
kappa_points = 5
alpha_max_deg = 4.0
alpha_points = 5
dt_s = 0.004
settle_m = 0.4
average_m = 0.1

[tyre]
model = "beam"
n_circ = 120
n_lat = 3

[friction]
rolling_radius = "loaded"

[ground]
type = "plane"
)";

TEST(FrictionScenario, SlipSweepWritesMonotoneCurves) {
  ScenarioDocument doc = ScenarioDocument::from_string(kSweep, "<sweep>");
  const std::string dir = bt::test::scratch_path("bt_friction_sweep_test").string();
  SlipSweepOptions opt;
  opt.out_dir = dir;
  std::ostringstream out, err;
  ASSERT_EQ(run_slip_sweep(doc, opt, out, err), 0) << err.str();
  std::ifstream csv(dir + "/slip_sweep.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "sweep,law,kappa,alpha_deg,Fx_N,Fy_N,Fz_N,Mz_Nm,sinkage_m");
  // law -> sweep -> (slip, Fx, Fy, Mz) rows in order
  std::map<std::string, std::map<std::string, std::vector<std::vector<double>>>> rows;
  int n = 0;
  while (std::getline(csv, line)) {
    std::stringstream ls(line);
    std::string sweep, law, cell;
    std::getline(ls, sweep, ',');
    std::getline(ls, law, ',');
    std::vector<double> v;
    while (std::getline(ls, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 7u);
    EXPECT_EQ(v[6], 0.0);                      // sinkage: rigid ground
    EXPECT_NEAR(v[4], 1500.0, 0.03 * 1500.0);  // F_z held near the load
    rows[law][sweep].push_back({sweep == "kappa" ? v[0] : v[1], v[2], v[3], v[5]});
    ++n;
  }
  EXPECT_EQ(n, 2 * (5 + 5));
  for (const auto& [law, sw] : rows) {
    SCOPED_TRACE(law);
    const auto& k = sw.at("kappa");
    for (std::size_t i = 1; i < k.size(); ++i) EXPECT_GT(k[i][1], k[i - 1][1]);  // F_x up
    const auto& a = sw.at("alpha");
    for (std::size_t i = 1; i < a.size(); ++i) EXPECT_LT(a[i][2], a[i - 1][2]);  // F_y down
    EXPECT_LT(a.back()[2], 0.0);  // alpha > 0: F_y < 0
    if (law == "stick_slip") {
      EXPECT_GT(a.back()[3], 0.0);  // aligning moment
    }
  }
}

TEST(FrictionScenario, BadFrictionKeysNameFileLineAndKey) {
  const std::string base = "[scenario]\nkind = \"pull\"\n[tyre]\nmodel = \"beam\"\n";
  for (const char* bad :
       {"[friction]\nlaw = \"sticky\"\n", "[friction]\nmu = -0.1\n",
        "[friction]\nrolling_radius_m = 0.3\n", "[friction]\nmu = 0.5\nmu_static = 0.4\n",
        "[friction]\nkappa = 0.25\n"}) {
    SCOPED_TRACE(bad);
    ScenarioDocument doc = ScenarioDocument::from_string(base + bad, "bad.toml");
    try {
      Simulation sim(doc);
      ADD_FAILURE() << "accepted";
    } catch (const ScenarioError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("bad.toml:"), std::string::npos) << m;
      EXPECT_NE(m.find("friction"), std::string::npos) << m;
    }
  }
}

}  // namespace
}  // namespace bt::engine
