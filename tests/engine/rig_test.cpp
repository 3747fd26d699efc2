// The rig on the spring tyre against closed forms: free fall, settling at the static
// deflection (m g + F) / k, the static start, an undamped bounce returning to its drop
// height, constant-torque spin-up, the pulled locked wheel, and the motion laws.
#include "engine/rig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "engine/simulation.h"

#include "tests/test_support.h"

namespace bt::engine {
namespace {

constexpr double g0 = 9.81;

std::unique_ptr<Simulation> make(const std::string& text) {
  ScenarioDocument doc = ScenarioDocument::from_string(text, "rig_test.toml");
  return std::make_unique<Simulation>(doc);
}

void run_to_end(Simulation& s) {
  while (!s.done()) s.step();
}

TEST(Rig, FreeFallBeforeContactIsExact) {
  auto s = make(R"(
[scenario]
kind = "drop"
duration_s = 0.05
[rig.z]
initial_m = 0.35
)");
  // Contact starts when z = 0.305: after sqrt(2 * 0.045 / g) = 0.0958 s.
  while (!s->done()) {
    s->step();
    const double t = s->t();
    ASSERT_NEAR(s->rim().p_W.z(), 0.35 - 0.5 * g0 * t * t, 1e-12);
    ASSERT_NEAR(s->rim().v_W.z(), -g0 * t, 1e-12);
    ASSERT_FALSE(s->tyre_output().in_contact);
  }
}

TEST(Rig, DampedDropSettlesAtStaticDeflection) {
  const double m = 25.0, F = 400.0, k = 2.0e5, r0 = 0.305;
  auto s = make(R"(
[scenario]
kind = "drop"
duration_s = 3.0
[rig]
mass_kg = 25.0
extra_load_N = 400.0
[tyre]
model = "spring"
stiffness_Npm = 2.0e5
damping_Nspm = 1500.0
)");
  run_to_end(*s);
  const double z_static = r0 - (m * g0 + F) / k;
  EXPECT_NEAR(s->rim().p_W.z(), z_static, 1e-9);
  EXPECT_NEAR(s->rim().v_W.z(), 0.0, 1e-7);
  EXPECT_NEAR(s->tyre_output().F_H.z(), m * g0 + F, 1e-4);
}

TEST(Rig, SettledStartIsInEquilibrium) {
  const double m = 30.0, F = 1000.0, k = 1.5e5, r0 = 0.3;
  auto s = make(R"(
[scenario]
kind = "drop"
duration_s = 0.1
[rig]
mass_kg = 30.0
extra_load_N = 1000.0
settle = true
[tyre]
unloaded_radius_m = 0.3
stiffness_Npm = 1.5e5
)");
  const double z_static = r0 - (m * g0 + F) / k;
  EXPECT_NEAR(s->initial_height_m(), z_static, 1e-11);
  run_to_end(*s);
  EXPECT_NEAR(s->rim().p_W.z(), z_static, 1e-10);
}

TEST(Rig, UndampedBounceReturnsToDropHeight) {
  // beta = 1/4, gamma = 1/2 adds no numerical damping; with c = 0 the wheel must climb
  // back to its release height (up to the O(dt^2) error at contact onset and release).
  auto s = make(R"(
[scenario]
kind = "drop"
duration_s = 0.4
dt_s = 0.0001
[tyre]
damping_Nspm = 0.0
)");
  bool touched = false;
  double apex = 0.0;
  while (!s->done()) {
    s->step();
    touched = touched || s->tyre_output().in_contact;
    if (touched && !s->tyre_output().in_contact) apex = std::max(apex, s->rim().p_W.z());
  }
  ASSERT_TRUE(touched);
  EXPECT_NEAR(apex, 0.35, 1e-4);
}

TEST(Rig, ConstantDriveTorqueSpinsUpFreeWheel) {
  // Spring tyre: no tangential force, so the spin obeys I omega' = T exactly.
  auto s = make(R"(
[scenario]
kind = "spin_up"
duration_s = 0.5
[rig]
spin_inertia_kgm2 = 0.8
drive_torque_Nm = 2.0
[rig.phi]
motion = "free"
)");
  run_to_end(*s);
  EXPECT_NEAR(s->rim().omega_radps, 2.0 / 0.8 * 0.5, 1e-12);
  EXPECT_NEAR(s->rim().phi_rad, 0.5 * 2.0 / 0.8 * 0.25, 1e-12);
  EXPECT_NEAR(s->rim().p_W.x(), 0.0, 1e-12);  // no traction: x stays put
}

TEST(Rig, PulledWheelFollowsPrescribedSpeed) {
  auto s = make(R"(
[scenario]
kind = "pull"
duration_s = 0.2
)");
  EXPECT_EQ(s->rig_params().q[0].motion, Motion::rate);
  EXPECT_EQ(s->rig_params().q[3].motion, Motion::free);
  run_to_end(*s);
  EXPECT_NEAR(s->rim().p_W.x(), 0.5 * 0.2, 1e-12);
  EXPECT_NEAR(s->rim().v_W.x(), 0.5, 1e-15);
  EXPECT_NEAR(s->rim().omega_radps, 0.0, 1e-12);  // the spring tyre cannot spin it up
  EXPECT_NEAR(s->tyre_output().slip, -1.0, 1e-12);
  // Settled start: the load stays the weight.
  EXPECT_NEAR(s->tyre_output().F_H.z(), 25.0 * g0, 1e-6);
}

TEST(Rig, KindDefaultsAndOverrides) {
  auto s = make("[scenario]\nkind = \"spin_up\"\nduration_s = 0.01\n");
  const RigParams& p = s->rig_params();
  EXPECT_EQ(p.q[0].motion, Motion::free);
  EXPECT_EQ(p.q[2].motion, Motion::free);
  EXPECT_EQ(p.q[3].motion, Motion::ramp);
  EXPECT_NEAR(p.q[3].rate, 0.5 / 0.295, 1e-12);
  EXPECT_TRUE(p.settle);
  // Choosing another motion for phi drops the kind's ramp defaults.
  auto s2 = make(
      "[scenario]\nkind = \"spin_up\"\nduration_s = 0.01\n[rig.phi]\nmotion = \"rate\"\n"
      "rate_radps = 3.0\n");
  EXPECT_EQ(s2->rig_params().q[3].ramp_duration_s, 0.0);
  EXPECT_EQ(s2->rig_params().q[3].rate, 3.0);
}

TEST(Rig, AnalyticAndFiniteDifferenceJacobiansAgree) {
  const std::string base = R"(
[scenario]
kind = "drop"
duration_s = 0.3
[rig]
extra_load_N = 300
[tyre]
damping_Nspm = 900.0
)";
  auto a = make(base);
  auto b = make(base + "[integrator]\njacobian = \"finite_difference\"\n");
  while (!a->done()) {
    a->step();
    b->step();
    ASSERT_NEAR(a->rim().p_W.z(), b->rim().p_W.z(), 1e-9) << "step " << a->step_index();
  }
  EXPECT_EQ(a->counters().fd_jacobian_steps, 0);
  EXPECT_GT(b->counters().fd_jacobian_steps, 0);
}

TEST(Rig, MotionLawsAreConsistent) {
  CoordinateMotion c;
  c.motion = Motion::ramp;
  c.initial = 0.2;
  c.ramp_from = -1.0;
  c.rate = 3.0;
  c.ramp_start_s = 0.5;
  c.ramp_duration_s = 0.4;
  // Rate is the derivative of position everywhere, including across the ramp ends
  // (where a central difference straddling the kink is off by |a| h / 4).
  for (double t = 0.01; t < 1.5; t += 0.01) {
    const double h = 1e-6;
    EXPECT_NEAR((c.position(t + h) - c.position(t - h)) / (2 * h), c.velocity(t), 1e-5) << t;
  }
  // Closed form after the ramp: area under the velocity profile.
  EXPECT_NEAR(c.position(2.0), 0.2 - 0.5 + 0.5 * (-1.0 + 3.0) * 0.4 + 3.0 * 1.1, 1e-12);
  EXPECT_NEAR(c.acceleration(0.7), 10.0, 1e-12);
  EXPECT_EQ(c.acceleration(1.0), 0.0);
  c.motion = Motion::rate;
  EXPECT_NEAR(c.position(2.0), 0.2 + 6.0, 1e-12);
  c.motion = Motion::fixed;
  EXPECT_EQ(c.velocity(1.0), 0.0);
  EXPECT_EQ(c.position(1.0), 0.2);
}

}  // namespace
}  // namespace bt::engine

namespace bt::engine {
namespace {

// A test-only tyre with a tangential force proportional to the slip velocity at the
// contact point, F_x = C (omega r - V_x), acting at r below the hub: it checks that the
// rig turns a force at the contact point into the right spin torque (T = -r F_x) and
// couples x and phi with the right signs.
class SlipVelocityTyre final : public TyreModel {
 public:
  SlipVelocityTyre(double r, double C) : r_(r), C_(C) {}
  std::string name() const override { return "slip-velocity test tyre"; }
  void evaluate(const RimState& rim, const contact::Ground&, const StepContext&, TyreOutput& out,
                TyreJacobian* jac) override {
    out = TyreOutput{};
    const double Fx = C_ * (rim.omega_radps * r_ - rim.v_W.x());
    out.F_W = Eigen::Vector3d(Fx, 0.0, 0.0);
    out.M_W = Eigen::Vector3d(0.0, 0.0, -r_).cross(out.F_W);
    out.F_H = out.F_W;
    out.in_contact = true;
    if (jac != nullptr) jac->valid = false;  // the rig falls back to finite differences
  }

 private:
  double r_, C_;
};

TEST(Rig, TowedWheelSpinsUpToRollingSpeedWithTheRightSigns) {
  // x prescribed at v, phi free: I omega' = -r F_x = C r (v - omega r), so
  // omega = (v / r) (1 - exp(-t / tau)), tau = I / (C r^2).
  const double r = 0.3, C = 200.0, I = 0.9, v = 0.5;
  RigParams p;
  p.gravity_mps2 = 0.0;
  p.spin_inertia_kgm2 = I;
  p.q[0].motion = Motion::rate;
  p.q[0].rate = v;
  p.q[3].motion = Motion::free;
  SlipVelocityTyre tyre(r, C);
  const contact::PlaneGround ground(Eigen::Vector3d::UnitZ(), -10.0);
  Rig rig(p, tyre, ground);
  ASSERT_EQ(rig.free_count(), 1);
  integrators::NewmarkIntegrator nm(rig.mass_matrix(), {0.25, 0.5});
  nm.initialize(rig, 0.0, rig.initial_q(), rig.initial_v());
  const double dt = 1e-3, tau = I / (C * r * r);
  int fd_steps = 0;
  for (int n = 1; n <= 2000; ++n) {
    rig.set_step(n, dt);
    const integrators::NewmarkStepReport rep = nm.step(rig, dt);
    ASSERT_TRUE(rep.converged);
    fd_steps += rep.used_fd ? 1 : 0;
    const double t = n * dt;
    // Trapezoidal error ~ (dt / tau)^2 / 12 relative.
    ASSERT_NEAR(nm.v()[0], v / r * (1.0 - std::exp(-t / tau)), 1e-4 * v / r) << t;
  }
  // The tyre gives no Jacobian: the matrix comes from finite differences, formed on the
  // first step and reused (the problem is linear, so it stays exact).
  EXPECT_GE(fd_steps, 1);
  EXPECT_EQ(rig.counters().tyre_jacobians, 0);
  // Rolling: the braking force has vanished.
  EXPECT_NEAR(rig.last_output().F_W.x(), 0.0, 1e-3);
}

// Driving instead: x free, a drive torque on a free spin; the traction force pushes the
// hub forward (positive F_x) and, once rolling, m x'' = F_x and I omega' = T - r F_x
// with omega r = v give a = T r / (I + m r^2).
TEST(Rig, DriveTorqueAcceleratesTheWheelForward) {
  const double r = 0.3, C = 5000.0, I = 0.9, m = 20.0, T = 10.0;
  RigParams p;
  p.gravity_mps2 = 0.0;
  p.mass_kg = m;
  p.spin_inertia_kgm2 = I;
  p.drive_torque_Nm = T;
  p.q[0].motion = Motion::free;
  p.q[3].motion = Motion::free;
  SlipVelocityTyre tyre(r, C);
  const contact::PlaneGround ground(Eigen::Vector3d::UnitZ(), -10.0);
  Rig rig(p, tyre, ground);
  ASSERT_EQ(rig.free_count(), 2);
  integrators::NewmarkIntegrator nm(rig.mass_matrix(), {0.25, 0.5});
  nm.initialize(rig, 0.0, rig.initial_q(), rig.initial_v());
  for (int n = 1; n <= 2000; ++n) {
    rig.set_step(n, 1e-3);
    ASSERT_TRUE(nm.step(rig, 1e-3).converged);
  }
  EXPECT_GT(rig.last_output().F_W.x(), 0.0);
  EXPECT_NEAR(nm.a()[0], T * r / (I + m * r * r), 1e-6);
  EXPECT_NEAR(nm.a()[1], nm.a()[0] / r, 1e-5);
}

}  // namespace
}  // namespace bt::engine

// The piecewise-linear rate table of a rig coordinate (motion = "table") against its
// closed-form integral, its input checks, and the thesis's manoeuvre A (Schmid 2011,
// §2.1.4) run as one table-driven run of the Magic Formula tyre.
namespace bt::engine {
namespace table_motion {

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
            "rig_test.toml:5: key 'rig.phi.times_s': must be strictly increasing (element 2)");
  EXPECT_EQ(error_of(head + "times_s = [0.0, 2.0, 1.0]\nrates_radps = [0.0, 1.0, 2.0]\n"),
            "rig_test.toml:5: key 'rig.phi.times_s': must be strictly increasing (element 2)");
  EXPECT_EQ(error_of(head + "times_s = [0.0, 1.0, 2.0]\nrates_radps = [0.0, 1.0]\n"),
            "rig_test.toml:6: key 'rig.phi.rates_radps': must have as many values as times_s "
            "(3), has 2");
  EXPECT_EQ(error_of(head + "times_s = [0.0]\nrates_radps = [1.0]\n"),
            "rig_test.toml:5: key 'rig.phi.times_s': expected an array of at least 2 numbers");
  EXPECT_EQ(error_of(head + "times_s = [0.0, nan]\nrates_radps = [1.0, 2.0]\n"),
            "rig_test.toml:5: key 'rig.phi.times_s': values must be finite");
  EXPECT_EQ(error_of(head + "times_s = [0.0, 1.0]\nrates_radps = [1.0, inf]\n"),
            "rig_test.toml:6: key 'rig.phi.rates_radps': values must be finite");
  EXPECT_EQ(error_of(head + "times_s = [0.0, 1.0]\nrates_radps = [1.0, \"a\"]\n"),
            "rig_test.toml:6: key 'rig.phi.rates_radps': array element is not a number");
  EXPECT_EQ(error_of(head + "times_s = [-1.0, 1.0]\nrates_radps = [1.0, 2.0]\n"),
            "rig_test.toml:5: key 'rig.phi.times_s': must start at t >= 0");
  EXPECT_EQ(error_of(head + "times_s = [0.0, 1.0]\n"),
            "rig_test.toml:3: key 'rig.phi.rates_radps': is required with motion = \"table\"");
  EXPECT_EQ(error_of(head + "times_s = [0.0, 1.0]\nrates_radps = [1.0, 2.0]\nrate_radps = 1.0\n"),
            "rig_test.toml:7: key 'rig.phi.rate_radps': is not used with motion = \"table\" "
            "(use rates_radps)");
  // Table keys on a coordinate that is not tabled are errors, not silently ignored.
  EXPECT_EQ(error_of("[scenario]\nkind = \"drop\"\n[rig.x]\nmotion = \"rate\"\n"
                     "times_s = [0.0, 1.0]\n"),
            "rig_test.toml:5: key 'rig.x.times_s': is only used with motion = \"table\"");
}

// Manoeuvre A in one run (examples/mf_accel_brake.toml): Omega tabled 0 -> 13.3 m/s / R_e
// in 9 s, held, braked to zero in 0.75 s from 18.4 s; x free with the quarter-vehicle mass.
TEST(RigTable, MagicFormulaManoeuvreAInOneRun) {
  const fs::path dir = fs::path(bt::test::source_dir()) / "examples";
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
            "rig_test.toml:4: key 'rig.yaw_deg': is not used with a [rig.yaw] table");
  EXPECT_EQ(error_of(head + "[rig.yaw]\ntimes_s = [0.0, 1.0]\nangles_deg = [0.0, 1.0, 2.0]\n"),
            "rig_test.toml:6: key 'rig.yaw.angles_deg': must have as many values as times_s "
            "(2), has 3");
  EXPECT_EQ(error_of(head + "[rig.yaw]\ntimes_s = [0.0, 1.0]\nangles_deg = [0.0, 95.0]\n"),
            "rig_test.toml:6: key 'rig.yaw.angles_deg': element 1 must be in [-90, 90]");
  EXPECT_NE(error_of(head + "[rig.yaw]\ntimes_s = [0.0, 1.0]\n").find("angles_deg"),
            std::string::npos);
}

// Manoeuvre B with a steering input in one run (examples/mf_manoeuvre_b.toml): the side
// force follows the tabled yaw with the relaxation lag, changes sign with it, and at
// constant yaw settles to the steady-state value of the same slip angle.
TEST(RigYawTable, MagicFormulaManoeuvreBInOneRun) {
  const fs::path dir = fs::path(bt::test::source_dir()) / "examples";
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

}  // namespace table_motion
}  // namespace bt::engine
