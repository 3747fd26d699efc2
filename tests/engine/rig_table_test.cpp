// The piecewise-linear rate table of a rig coordinate (motion = "table") against its
// closed-form integral, its input checks, and the thesis's manoeuvre A (Schmid 2011,
// §2.1.4) run as one table-driven run of the Magic Formula tyre.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "engine/rig.h"
#include "engine/simulation.h"

namespace bt::engine {
namespace {

namespace fs = std::filesystem;

// The table used below, integrated by hand: q(0) = 0.2; rate 1 until 0.5 s, linear to
// 3 at 1.5 s (a = 2), linear to -1 at 2 s (a = -8), -1 until 3 s and after.
double q_closed(double t) {
  if (t <= 0.5) return 0.2 + t;
  if (t <= 1.5) {
    const double s = t - 0.5;
    return 0.7 + s + s * s;
  }
  if (t <= 2.0) {
    const double s = t - 1.5;
    return 2.7 + 3.0 * s - 4.0 * s * s;
  }
  return 3.2 - (t - 2.0);
}
double v_closed(double t) {
  if (t <= 0.5) return 1.0;
  if (t <= 1.5) return 1.0 + 2.0 * (t - 0.5);
  if (t <= 2.0) return 3.0 - 8.0 * (t - 1.5);
  return -1.0;
}
double a_closed(double t) {
  if (t < 0.5) return 0.0;
  if (t < 1.5) return 2.0;
  if (t < 2.0) return -8.0;
  return 0.0;
}

const char* kTableScenario = R"(
[scenario]
kind = "drop"
duration_s = 3.5
dt_s = 0.01
[rig.phi]
motion = "table"
initial_rad = 0.2
times_s = [0.5, 1.5, 2.0, 3.0]
rates_radps = [1.0, 3.0, -1.0, -1.0]
)";

std::unique_ptr<Simulation> make(const std::string& text) {
  ScenarioDocument doc = ScenarioDocument::from_string(text, "table_test.toml");
  return std::make_unique<Simulation>(doc);
}

std::string error_of(const std::string& text) {
  try {
    make(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RigTable, MatchesClosedFormAtAndBetweenKnots) {
  auto s = make(kTableScenario);
  const CoordinateMotion& c = s->rig_params().q[3];
  ASSERT_EQ(c.motion, Motion::table);
  for (double t : {0.0, 0.25, 0.5, 0.5 + 1e-9, 1.0, 1.5, 1.75, 2.0, 2.5, 3.0, 3.7}) {
    SCOPED_TRACE(t);
    EXPECT_NEAR(c.position(t), q_closed(t), 1e-13);
    EXPECT_NEAR(c.velocity(t), v_closed(t), 1e-13);
    EXPECT_EQ(c.acceleration(t), a_closed(t));
  }
  // The rate is the derivative of the position (central differences, away from knots).
  for (double t = 0.013; t < 3.5; t += 0.1) {
    const double h = 1e-6;
    EXPECT_NEAR((c.position(t + h) - c.position(t - h)) / (2 * h), c.velocity(t), 1e-7);
  }
}

TEST(RigTable, DrivesThePrescribedCoordinateInARun) {
  auto s = make(kTableScenario);
  while (!s->done()) {
    s->step();
    const double t = s->t();
    ASSERT_NEAR(s->rim().phi_rad, q_closed(t), 1e-12) << "t = " << t;
    ASSERT_NEAR(s->rim().omega_radps, v_closed(t), 1e-12) << "t = " << t;
  }
}

TEST(RigTable, LinearCoordinatesUseVelocities) {
  auto s = make(R"(
[scenario]
kind = "drop"
[rig.x]
motion = "table"
times_s = [0.0, 2.0]
velocities_mps = [0.0, 4.0]
)");
  const CoordinateMotion& c = s->rig_params().q[0];
  EXPECT_DOUBLE_EQ(c.position(1.0), 1.0);  // integral of 2 t from 0 to 1
  EXPECT_DOUBLE_EQ(c.position(3.0), 4.0 + 4.0);
}

TEST(RigTable, BadTablesAreErrorsWithFileLineAndKey) {
  const std::string head = "[scenario]\nkind = \"drop\"\n[rig.phi]\nmotion = \"table\"\n";
  EXPECT_EQ(error_of(head + "times_s = [0.0, 1.0, 1.0]\nrates_radps = [0.0, 1.0, 2.0]\n"),
            "table_test.toml:5: key 'rig.phi.times_s': must be strictly increasing (element 2)");
  EXPECT_EQ(error_of(head + "times_s = [0.0, 2.0, 1.0]\nrates_radps = [0.0, 1.0, 2.0]\n"),
            "table_test.toml:5: key 'rig.phi.times_s': must be strictly increasing (element 2)");
  EXPECT_EQ(error_of(head + "times_s = [0.0, 1.0, 2.0]\nrates_radps = [0.0, 1.0]\n"),
            "table_test.toml:6: key 'rig.phi.rates_radps': must have as many values as times_s "
            "(3), has 2");
  EXPECT_EQ(error_of(head + "times_s = [0.0]\nrates_radps = [1.0]\n"),
            "table_test.toml:5: key 'rig.phi.times_s': expected an array of at least 2 numbers");
  EXPECT_EQ(error_of(head + "times_s = [0.0, nan]\nrates_radps = [1.0, 2.0]\n"),
            "table_test.toml:5: key 'rig.phi.times_s': values must be finite");
  EXPECT_EQ(error_of(head + "times_s = [0.0, 1.0]\nrates_radps = [1.0, inf]\n"),
            "table_test.toml:6: key 'rig.phi.rates_radps': values must be finite");
  EXPECT_EQ(error_of(head + "times_s = [0.0, 1.0]\nrates_radps = [1.0, \"a\"]\n"),
            "table_test.toml:6: key 'rig.phi.rates_radps': array element is not a number");
  EXPECT_EQ(error_of(head + "times_s = [-1.0, 1.0]\nrates_radps = [1.0, 2.0]\n"),
            "table_test.toml:5: key 'rig.phi.times_s': must start at t >= 0");
  EXPECT_EQ(error_of(head + "times_s = [0.0, 1.0]\n"),
            "table_test.toml:3: key 'rig.phi.rates_radps': is required with motion = \"table\"");
  EXPECT_EQ(error_of(head + "times_s = [0.0, 1.0]\nrates_radps = [1.0, 2.0]\nrate_radps = 1.0\n"),
            "table_test.toml:7: key 'rig.phi.rate_radps': is not used with motion = \"table\" "
            "(use rates_radps)");
  // Table keys on a coordinate that is not tabled are errors, not silently ignored.
  EXPECT_EQ(error_of("[scenario]\nkind = \"drop\"\n[rig.x]\nmotion = \"rate\"\n"
                     "times_s = [0.0, 1.0]\n"),
            "table_test.toml:5: key 'rig.x.times_s': is only used with motion = \"table\"");
}

// Manoeuvre A in one run (examples/mf_accel_brake.toml): Omega tabled 0 -> 13.3 m/s / R_e
// in 9 s, held, braked to zero in 0.75 s from 18.4 s; x free with the quarter-vehicle mass.
TEST(RigTable, MagicFormulaManoeuvreAInOneRun) {
  const char* env = std::getenv("BT_SOURCE_DIR");
  const fs::path dir = fs::path(env != nullptr ? env : BT_SOURCE_DIR) / "examples";
  ScenarioDocument doc = ScenarioDocument::from_file((dir / "mf_accel_brake.toml").string());
  SimulationOptions opt;
  opt.scenario_dir = dir.string();
  Simulation sim(doc, opt);
  const double m = sim.rig_params().mass_kg, g = sim.rig_params().gravity_mps2;
  double v9 = -1.0, t_lock = -1.0, t_rest = -1.0, min_Fx = 0.0, max_v = 0.0;
  while (!sim.done()) {
    sim.step();
    const double t = sim.t(), v = sim.rim().v_W.x(), w = sim.rim().omega_radps;
    const double Fx = sim.tyre_output().F_W.x();
    if (std::abs(t - 9.0) < 1e-9) v9 = v;
    max_v = std::max(max_v, v);
    if (t > 18.4) {
      min_Fx = std::min(min_Fx, Fx);
      if (t_lock < 0.0 && w == 0.0) t_lock = t;
      if (t_lock > 0.0 && t_rest < 0.0) {
        EXPECT_EQ(w, 0.0) << "t = " << t;  // stays locked
        if (v < 0.05) t_rest = t;
      }
    }
  }
  EXPECT_NEAR(v9, 13.3, 0.03 * 13.3);
  EXPECT_LT(max_v, 13.3 * 1.01);
  EXPECT_NEAR(t_lock, 19.15, 1e-6);
  EXPECT_GT(t_rest, t_lock);
  EXPECT_LT(t_rest, 21.0);
  // The braking force is bounded by the file's friction: |Fx| <= mu_x F_z (a little
  // margin for the load transfer of the rig's free vertical motion).
  EXPECT_GT(-min_Fx, 0.5 * m * g);
  EXPECT_LT(-min_Fx, 1.3 * m * g);
  EXPECT_LT(std::abs(sim.rim().v_W.x()), 0.05);
}

// [rig.yaw]: the heading of the wheel plane as a piecewise-linear table of time.
TEST(RigYawTable, InterpolatesHoldsAndDrivesTheRim) {
  auto s = make(R"(
[scenario]
kind = "drop"
duration_s = 1.0
dt_s = 0.01
[rig.yaw]
times_s = [0.2, 0.4, 0.8]
angles_deg = [0.0, 2.0, -4.0]
)");
  const RigParams& p = s->rig_params();
  const double d = M_PI / 180.0;
  EXPECT_DOUBLE_EQ(p.yaw_at(0.0), 0.0);
  EXPECT_NEAR(p.yaw_at(0.3), 1.0 * d, 1e-15);
  EXPECT_NEAR(p.yaw_at(0.6), -1.0 * d, 1e-15);
  EXPECT_NEAR(p.yaw_at(5.0), -4.0 * d, 1e-15);
  while (!s->done()) {
    s->step();
    ASSERT_NEAR(s->rim().yaw_rad, p.yaw_at(s->t()), 1e-15) << "t = " << s->t();
  }
}

TEST(RigYawTable, BadTablesAreErrorsWithFileLineAndKey) {
  const std::string head = "[scenario]\nkind = \"drop\"\n[rig]\n";
  EXPECT_EQ(error_of(head + "yaw_deg = 1.0\n[rig.yaw]\ntimes_s = [0.0, 1.0]\nangles_deg = [0.0, "
                            "1.0]\n"),
            "table_test.toml:4: key 'rig.yaw_deg': is not used with a [rig.yaw] table");
  EXPECT_EQ(error_of(head + "[rig.yaw]\ntimes_s = [0.0, 1.0]\nangles_deg = [0.0, 1.0, 2.0]\n"),
            "table_test.toml:6: key 'rig.yaw.angles_deg': must have as many values as times_s "
            "(2), has 3");
  EXPECT_EQ(error_of(head + "[rig.yaw]\ntimes_s = [0.0, 1.0]\nangles_deg = [0.0, 95.0]\n"),
            "table_test.toml:6: key 'rig.yaw.angles_deg': element 1 must be in [-90, 90]");
  EXPECT_NE(error_of(head + "[rig.yaw]\ntimes_s = [0.0, 1.0]\n").find("angles_deg"),
            std::string::npos);
}

// Manoeuvre B with a steering input in one run (examples/mf_manoeuvre_b.toml): the side
// force follows the tabled yaw with the relaxation lag, changes sign with it, and at
// constant yaw settles to the steady-state value of the same slip angle.
TEST(RigYawTable, MagicFormulaManoeuvreBInOneRun) {
  const char* env = std::getenv("BT_SOURCE_DIR");
  const fs::path dir = fs::path(env != nullptr ? env : BT_SOURCE_DIR) / "examples";
  ScenarioDocument doc = ScenarioDocument::from_file((dir / "mf_manoeuvre_b.toml").string());
  SimulationOptions opt;
  opt.scenario_dir = dir.string();
  Simulation sim(doc, opt);
  double fy_ramp = 0, fy_hold = 0, fy_hold_early = 0, fy_neg = 0, fy_end = 0;
  while (!sim.done()) {
    sim.step();
    const double t = sim.t(), fy = sim.tyre_output().F_W.y();
    if (std::abs(t - 2.25) < 1e-9) fy_ramp = fy;       // yaw 1.5 deg, rising
    if (std::abs(t - 2.6) < 1e-9) fy_hold_early = fy;  // 0.1 s after reaching 3 deg
    if (std::abs(t - 3.45) < 1e-9) fy_hold = fy;       // 0.95 s at 3 deg
    if (std::abs(t - 4.0) < 1e-9) fy_neg = fy;         // at -3 deg
    if (std::abs(t - 6.0) < 1e-9) fy_end = fy;         // back at 0 for 1.5 s
  }
  EXPECT_GT(fy_hold, 1500.0);  // yaw +3 deg: alpha = -3 deg, side force toward +y
  EXPECT_LT(fy_ramp, 0.6 * fy_hold);
  EXPECT_LT(fy_hold_early, fy_hold);         // still building up (relaxation)
  EXPECT_LT(fy_neg, -0.5 * fy_hold);         // reversed with the steering
  EXPECT_NEAR(fy_end, 0.0, 0.01 * fy_hold);  // relaxed back to zero
}

}  // namespace
}  // namespace bt::engine
