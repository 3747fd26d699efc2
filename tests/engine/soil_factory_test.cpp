// The soil examples through the engine (scenario -> soil -> beam tyre -> rig -> Newmark),
// against Bekker's closed forms, refinement and the expected qualitative physics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "engine/run.h"
#include "engine/scenario_reader.h"
#include "engine/simulation.h"
#include "engine/slip_sweep.h"
#include "terrain/grid_io.h"

#include "tests/test_support.h"

namespace bt::engine {
namespace {

std::string example(const std::string& name) {
  return bt::test::source_path("examples/" + name);
}

ScenarioDocument load(const std::string& name, const std::vector<std::string>& sets = {}) {
  ScenarioDocument d = ScenarioDocument::from_file(example(name));
  for (const std::string& s : sets) d.apply_override(s);
  return d;
}

// A wheel near the rigid limit on soil (K_r = 1e10 N/m^3, brush law) with the default
// Newton settings: every one of the first 40 steps converges (the default
// newton_failure = "error" would throw otherwise).
TEST(SoilScenario, StiffWheelConvergesEveryStepWithDefaultNewton) {
  ScenarioDocument doc =
      load("soil_pull.toml", {"scenario.duration_s=0.04", "tyre.K_r_axial_Npm3=1e10",
                              "tyre.K_r_lateral_Npm3=1e10", "friction.law=\"stick_slip\""});
  Simulation sim(doc);
  while (!sim.done()) {
    ASSERT_NO_THROW(sim.step()) << "step " << sim.step_index() + 1;
    ASSERT_TRUE(sim.last_report().converged) << "step " << sim.step_index();
  }
  EXPECT_EQ(sim.step_index(), 40);
  EXPECT_EQ(sim.counters().newton_failures, 0);
}

TEST(SoilScenario, DropSettlesWithoutGrowingOscillationAndKeepsItsDent) {
  ScenarioDocument doc = load("soil_drop.toml");
  Simulation sim(doc);
  double vmax_early = 0.0, vmax_late = 0.0, peak = 0.0;
  while (!sim.done()) {
    sim.step();  // commit() refuses an element through the rim
    peak = std::max(peak, sim.tyre_output().F_W.z());
    const double v = std::abs(sim.rim().v_W.z());
    if (sim.t() > 0.3 && sim.t() <= 0.6) vmax_early = std::max(vmax_early, v);
    if (sim.t() > 0.6) vmax_late = std::max(vmax_late, v);
  }
  EXPECT_GT(peak, 2.0 * 20.0 * 9.81);  // an impact, not a gentle landing
  EXPECT_LT(vmax_late, vmax_early);    // motion dies out
  EXPECT_LT(vmax_late, 5e-3);
  EXPECT_NEAR(sim.tyre_output().F_W.z(), 20.0 * 9.81, 0.01 * 20.0 * 9.81);
  // The plastic dent stays: the deepest column under the wheel.
  const terrain::SoilGrid& g = *sim.soil();
  EXPECT_GT(g.touched_cells(), 10u);
  const double dent = g.plastic_sinkage_m(g.cell_x(0.0), g.cell_y(0.0));
  EXPECT_GT(dent, 0.02);
  EXPECT_NEAR(dent, sim.tyre_output().sinkage_m, 0.3 * dent);
}

TEST(SoilScenario, SecondPassOverTheRutSinksLessAndTheRutIsInTheFinalSurface) {
  const std::string dir = bt::test::scratch_path("bt_soil_two_pass_test").string();
  ScenarioDocument doc = load("soil_two_pass.toml");
  RunOptions opt;
  opt.out_dir = dir;
  opt.scenario_dir = std::filesystem::path(example("soil_two_pass.toml")).parent_path().string();
  std::ostringstream out, err;
  // First pass only (to the stop at 1.1 s), then both passes.
  ScenarioDocument first = load("soil_two_pass.toml", {"scenario.duration_s=1.1"});
  Simulation s1(first, {0, opt.scenario_dir});
  while (!s1.done()) s1.step();
  const terrain::SoilGrid& g1 = *s1.soil();
  const long ix = g1.cell_x(0.2), iy = g1.cell_y(0.0);
  const double rut1 = g1.plastic_sinkage_m(ix, iy);
  const RunResult r = run_scenario(doc, opt, out, err);
  ASSERT_EQ(r.exit_code, 0) << err.str();
  const terrain::HeightGrid fin = terrain::load_esri_ascii(dir + "/soil_final.asc");
  const double rut2 = -fin.height(g1.cell_center_x(ix), g1.cell_center_y(iy));
  std::printf("rut depth at x = 0.2 m: %.4f m after one pass, %.4f m after two\n", rut1, rut2);
  EXPECT_GT(rut1, 0.02);
  EXPECT_GT(rut2, rut1);               // the second pass compacts further...
  EXPECT_LT(rut2 - rut1, 0.5 * rut1);  // ...but sinks much less than the first
  // Beside the rut the surface is undisturbed.
  EXPECT_NEAR(fin.height(g1.cell_center_x(ix), 0.2), 0.0, 1e-9);
}

// Bekker's towed rigid wheel (front half loaded): z0 = [3W / ((3 - n)(k_c + b k_phi)
// sqrt(D))]^(2 / (2n + 1)) and compaction resistance R_c = b k z0^(n+1) / (n + 1).
TEST(SoilScenario, TowedStiffWheelAgainstBekkerClosedForms) {
  ScenarioDocument doc = load(
      "soil_pull.toml", {"scenario.duration_s=0.6", "tyre.stiffness=\"distributed\"",
                         "tyre.K_r_axial_Npm3=1e9", "tyre.n_lat=5", "soil.damping_Pa_s_per_m=0.0",
                         "soil.cell_m=0.005", "friction.law=\"stick_slip\""});
  // Remove the per-element stiffness keys of the example (distributed takes over).
  Simulation sim(doc);
  double zsum = 0.0, fsum = 0.0, wsum = 0.0;
  int n = 0;
  while (!sim.done()) {
    sim.step();
    if (sim.t() > 0.35) {
      zsum += sim.tyre_output().sinkage_m;
      fsum += -sim.tyre_output().F_W.x();
      wsum += sim.tyre_output().F_W.z();
      ++n;
    }
  }
  const double W = wsum / n, sink = zsum / n, Rm = fsum / n;
  const double kphi = 2e6, nn = 1.1, b = 0.2, D = 2 * 0.305;
  const double z0 = std::pow(3.0 * W / ((3.0 - nn) * b * kphi * std::sqrt(D)), 2.0 / (2 * nn + 1));
  const double Rc = b * kphi * std::pow(z0, nn + 1) / (nn + 1);
  std::printf(
      "towed stiff wheel: W %.1f N, sinkage %.4f m (Bekker %.4f, ratio %.3f), "
      "resistance %.1f N (Bekker %.1f, ratio %.3f)\n",
      W, sink, z0, sink / z0, Rm, Rc, Rm / Rc);
  // The mean sinkage is load-weighted over the patch (below the deepest point) and the
  // soil rebounds elastically behind the bottom; see docs/soil.md for the comparison.
  EXPECT_GT(sink / z0, 0.6);
  EXPECT_LT(sink / z0, 1.2);
  EXPECT_GT(Rm / Rc, 0.6);
  EXPECT_LT(Rm / Rc, 1.6);
}

TEST(SoilScenario, StaticSinkageConvergesWithRefinement) {
  // One physical tyre (distributed stiffness) at three resolutions, cells halved with it.
  std::vector<double> sink;
  for (int level = 0; level < 3; ++level) {
    const int f = 1 << level;
    ScenarioDocument doc =
        load("soil_pull.toml",
             {"scenario.duration_s=0.001", "tyre.stiffness=\"distributed\"",
              "tyre.n_circ=" + std::to_string(180 * f), "tyre.n_lat=" + std::to_string(3 * f),
              "soil.cell_m=" + std::to_string(0.01 / f)});
    Simulation sim(doc);
    sink.push_back(sim.tyre_output().sinkage_m);
  }
  std::printf("static sinkage with refinement: %.5f %.5f %.5f m\n", sink[0], sink[1], sink[2]);
  EXPECT_LT(std::abs(sink[1] - sink[0]), 0.05 * sink[2]);
  EXPECT_LT(std::abs(sink[2] - sink[1]), 0.05 * sink[2]);
}

TEST(SoilScenario, TowedSinkageAndResistanceConvergeWithRefinement) {
  // Columns no wider than the elements (docs/soil.md): 360 x 3 on 5 mm columns, then
  // twice the elements on half the column size (on level soil the net is uniform across
  // the width, so doubling n_circ doubles the element count at half the cost).
  std::vector<double> sink, res;
  for (int level = 0; level < 2; ++level) {
    const int f = 1 << level;
    ScenarioDocument doc =
        load("soil_pull.toml",
             {"scenario.duration_s=0.5", "tyre.n_circ=" + std::to_string(360 * f), "tyre.n_lat=3",
              "soil.cell_m=" + std::to_string(0.005 / f), "friction.law=\"stick_slip\""});
    Simulation sim(doc);
    double zs = 0.0, fs = 0.0;
    int n = 0;
    while (!sim.done()) {
      sim.step();
      if (sim.t() > 0.3) {
        zs += sim.tyre_output().sinkage_m;
        fs += -sim.tyre_output().F_W.x();
        ++n;
      }
    }
    sink.push_back(zs / n);
    res.push_back(fs / n);
  }
  std::printf("towed, refined: sinkage %.5f -> %.5f m, resistance %.2f -> %.2f N\n", sink[0],
              sink[1], res[0], res[1]);
  EXPECT_LT(std::abs(sink[1] - sink[0]), 0.05 * sink[1]);
  EXPECT_LT(std::abs(res[1] - res[0]), 0.05 * res[1]);
}

// Wong-Reece's towed rigid wheel (front half loaded, vertical pressure k z^n as the
// columns give it, Janosi-Hanamoto shear with j(theta) = R[(theta1 - theta) - (1 - i)
// (sin theta1 - sin theta)]): at sinkage z0, the slip i = 1 - v / (omega R) at which the
// shear's torque balances the pressure's moment about the axle (no driving torque).
double wong_reece_towed_slip(double z0) {
  const double R = 0.305, k = 2e6, n = 1.1, K = 0.01, tan_phi = std::tan(std::numbers::pi / 6.0);
  const double th1 = std::acos(1.0 - z0 / R);
  auto net_torque = [&](double i) {  // shear torque + pressure moment (per unit width)
    double T = 0.0;
    const int N = 2000;
    for (int q = 0; q < N; ++q) {
      const double th = th1 * (q + 0.5) / N, dth = th1 / N;
      const double p = k * std::pow(R * std::cos(th) - (R - z0), n);
      const double j = R * ((th1 - th) - (1.0 - i) * (std::sin(th1) - std::sin(th)));
      const double tau = p * tan_phi * (1.0 - std::exp(-std::abs(j) / K)) * (j < 0 ? -1.0 : 1.0);
      T += tau * R * R * dth + p * R * std::sin(th) * R * std::cos(th) * dth;
    }
    return T;
  };
  double lo = -0.9, hi = 0.0;  // net torque rises with i
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (net_torque(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// A stiff wheel (soil_pull.toml's tyre, its real-tyre tangential tread, K_r = 1e9 N/m^3,
// SCM default soil without damping) run to a steady state; means over the last third.
struct SteadyRoll {
  double sinkage_m = 0.0;  // R - z_hub: the rigid wheel's sinkage below the surface
  double Fx_N = 0.0, Fz_N = 0.0;
  double omega_radps = 0.0;
};
SteadyRoll steady_roll(double cell_m, int n_circ, double duration_s) {
  std::vector<std::string> sets = {"scenario.duration_s=" + std::to_string(duration_s),
                                   "tyre.K_r_axial_Npm3=1e9",
                                   "tyre.n_circ=" + std::to_string(n_circ),
                                   "soil.damping_Pa_s_per_m=0.0",
                                   "soil.cell_m=" + std::to_string(cell_m),
                                   "friction.law=\"stick_slip\""};
  const double R = 0.305;
  ScenarioDocument doc = load("soil_pull.toml", sets);
  Simulation sim(doc);
  SteadyRoll m;
  int n = 0;
  while (!sim.done()) {
    sim.step();
    if (sim.t() > duration_s * 2.0 / 3.0) {
      m.sinkage_m += R - sim.rim().p_W.z();
      m.Fx_N += sim.tyre_output().F_W.x();
      m.Fz_N += sim.tyre_output().F_W.z();
      m.omega_radps += sim.rim().omega_radps;
      ++n;
    }
  }
  m.sinkage_m /= n;
  m.Fx_N /= n;
  m.Fz_N /= n;
  m.omega_radps /= n;
  return m;
}

TEST(SoilScenario, TowedStiffWheelConvergesAcrossCellAndElementSizes) {
  // Cells h_c / 2, h_c and 2 h_c under 360 x 3 (h_c = 5.3 mm), and 2.66 mm cells (h_c)
  // under 720 x 3: steady sinkage and motion resistance within 5 % of the 720 x 3 run,
  // reported against Bekker's z0 and R_c and Wong-Reece's towed slip (docs/soil.md).
  const double R = 0.305, v = 0.5, kphi = 2e6, nn = 1.1, b = 0.2, D = 2 * R;
  std::vector<SteadyRoll> runs;
  for (double cell : {0.00266, 0.0053, 0.0106}) runs.push_back(steady_roll(cell, 360, 0.75));
  runs.push_back(steady_roll(0.00266, 720, 0.75));
  const SteadyRoll& ref = runs[3];
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const SteadyRoll& r = runs[k];
    const double W = r.Fz_N;
    const double z0 =
        std::pow(3.0 * W / ((3.0 - nn) * b * kphi * std::sqrt(D)), 2.0 / (2 * nn + 1));
    const double Rc = b * kphi * std::pow(z0, nn + 1) / (nn + 1);
    const double slip = 1.0 - v / (r.omega_radps * R), slip_wr = wong_reece_towed_slip(r.sinkage_m);
    std::printf(
        "towed, %s: sinkage %.2f mm (Bekker z0 %.2f, %.3f), resistance %.1f N (Bekker R_c "
        "%.1f, %.3f), slip %.4f (Wong-Reece %.4f)\n",
        k == 3 ? "720 x 3, 2.66 mm"
               : (k == 0 ? "360 x 3, 2.66 mm" : (k == 1 ? "360 x 3, 5.3 mm" : "360 x 3, 10.6 mm")),
        1e3 * r.sinkage_m, 1e3 * z0, r.sinkage_m / z0, -r.Fx_N, Rc, -r.Fx_N / Rc, slip, slip_wr);
    EXPECT_NEAR(r.sinkage_m, ref.sinkage_m, 0.05 * ref.sinkage_m);
    EXPECT_NEAR(r.Fx_N, ref.Fx_N, 0.05 * std::abs(ref.Fx_N));
    // Against the closed forms (rear rebound and vertical columns: not exact).
    EXPECT_NEAR(r.sinkage_m / z0, 1.0, 0.15);
    EXPECT_NEAR(-r.Fx_N / Rc, 1.0, 0.2);
    // The skid of the towed wheel is Wong-Reece's (well resolved columns).
    if (k < 2) {
      EXPECT_NEAR(slip / slip_wr, 1.0, 0.3);
    }
  }
}

// The skid of the towed stiff wheel under the stick-slip law (the shear along each tread
// point's own slip) does not depend on the discretisation: 360 and 720 around, on
// columns of h_c / 2 and h_c, within 10 % of each other, and within 30 % of Wong-Reece's
// towed slip at the run's own sinkage (the columns' shear displacement follows the
// interpolated tread surface, so no element loses its shear as the tread turns over the
// grid).
TEST(SoilScenario, TowedStiffWheelStickSlipSkidConvergesAcrossCellAndElementSizes) {
  const double R = 0.305, v = 0.5;
  std::vector<double> slips;
  for (int n_circ : {360, 720}) {
    const double h_c = 2.0 * std::numbers::pi * R / n_circ;
    for (double ratio : {0.5, 1.0}) {
      // 1.2 s: the skid builds up for about 1 s (the wheel's spin inertia).
      const SteadyRoll r = steady_roll(ratio * h_c, n_circ, 1.2);
      const double slip = 1.0 - v / (r.omega_radps * R),
                   slip_wr = wong_reece_towed_slip(r.sinkage_m);
      std::printf("towed stick-slip, %d around, cell %.2f h_c: slip %.4f (Wong-Reece %.4f)\n",
                  n_circ, ratio, slip, slip_wr);
      EXPECT_NEAR(slip / slip_wr, 1.0, 0.3) << n_circ << " " << ratio;
      slips.push_back(slip);
    }
  }
  const auto [lo, hi] = std::minmax_element(slips.begin(), slips.end());
  EXPECT_LT(*hi - *lo, 0.1 * std::abs(*lo)) << *lo << " .. " << *hi;
}

// examples/soil_pull.toml as shipped (the thesis's flexible tread, kinematic law, towed
// at 1500 N) for 0.6 s: the mean sinkage and motion resistance over t > 0.4 s (within
// 1 % of the 2 s run's steady values).
struct FlexiblePull {
  double sinkage_m = 0.0, resistance_N = 0.0;
};
FlexiblePull flexible_pull(int n_circ, double cell_over_hc) {
  const double h_c = 2.0 * std::numbers::pi * 0.305 / n_circ;
  char cell[64];  // every digit: 2 h_c is the largest column size allowed
  std::snprintf(cell, sizeof cell, "soil.cell_m=%.17g", cell_over_hc * h_c);
  ScenarioDocument doc = load(
      "soil_pull.toml", {"scenario.duration_s=0.6", "tyre.n_circ=" + std::to_string(n_circ), cell});
  Simulation sim(doc);
  FlexiblePull m;
  int n = 0;
  while (!sim.done()) {
    sim.step();
    if (sim.t() > 0.4) {
      m.sinkage_m += sim.tyre_output().sinkage_m;
      m.resistance_N += -sim.tyre_output().F_W.x();
      ++n;
    }
  }
  m.sinkage_m /= n;
  m.resistance_N /= n;
  return m;
}

// The flexible tread deflects under each element's own load, so its answers depend on
// how the columns' forces reach the elements: with the continuous tread surface
// (soil_contact.h) they are the same within 5 % for columns from a quarter of the element
// spacing to twice it (the ratios where the owner rule resonated), and with twice the
// elements at the same ratio.
TEST(SoilScenario, FlexibleTreadTowedConvergesAcrossColumnSizes) {
  const FlexiblePull ref = flexible_pull(720, 0.45);
  for (double ratio : {0.23, 0.41, 0.45, 1.0, 2.0}) {
    const FlexiblePull r = flexible_pull(360, ratio);
    std::printf(
        "flexible towed, 360 around, cell %.2f h_c: sinkage %.2f mm, resistance %.1f N "
        "(720 around, 0.45 h_c: %.2f mm, %.1f N)\n",
        ratio, 1e3 * r.sinkage_m, r.resistance_N, 1e3 * ref.sinkage_m, ref.resistance_N);
    EXPECT_NEAR(r.sinkage_m, ref.sinkage_m, 0.05 * ref.sinkage_m) << ratio;
    EXPECT_NEAR(r.resistance_N, ref.resistance_N, 0.05 * ref.resistance_N) << ratio;
  }
}

// Every friction law allowed on soil rolls a towed free wheel: the example's tyre (a
// real tyre's tangential tread) with the kinematic and Coulomb laws rolls at |kappa| below
// 5 % (hub.csv's slip); the stick-slip law skids as Wong-Reece's towed wheel does (the
// shear follows each tread point's slip; TowedStiffWheelConverges... checks it).
TEST(SoilScenario, TowedFreeWheelRollsWithTheKinematicAndCoulombLaws) {
  for (const char* law : {"kinematic", "coulomb"}) {
    ScenarioDocument doc = load(
        "soil_pull.toml", {"scenario.duration_s=0.6", std::string("friction.law=\"") + law + "\""});
    Simulation sim(doc);
    double slip = 0.0, omega = 0.0;
    int n = 0;
    while (!sim.done()) {
      sim.step();
      if (sim.t() > 0.4) {
        slip += sim.tyre_output().slip;
        omega += sim.rim().omega_radps;
        ++n;
      }
    }
    slip /= n;
    omega /= n;
    std::printf("%s: towed free wheel on soil, slip %.4f, omega %.3f rad/s\n", law, slip, omega);
    EXPECT_LT(std::abs(slip), 0.05) << law;
    EXPECT_GT(omega, 0.9 * 0.5 / 0.305) << law;  // it turns: at least 90 % of v / R
  }
}

TEST(SoilScenario, DrawbarPullRisesWithSlipAndStaysBelowTheShearStrength) {
  ScenarioDocument doc =
      load("soil_slip_sweep.toml", {"slip_sweep.kappa_min=0.0", "slip_sweep.kappa_max=0.6",
                                    "slip_sweep.kappa_points=4", "slip_sweep.settle_m=0.25"});
  const std::string dir = bt::test::scratch_path("bt_soil_sweep_test").string();
  SlipSweepOptions opt;
  opt.out_dir = dir;
  std::ostringstream out, err;
  ASSERT_EQ(run_slip_sweep(doc, opt, out, err), 0) << err.str();
  std::ifstream csv(dir + "/slip_sweep.csv");
  std::string line;
  std::getline(csv, line);
  ASSERT_EQ(line, "sweep,law,kappa,alpha_deg,Fx_N,Fy_N,Fz_N,Mz_Nm,sinkage_m");
  std::vector<double> fx, fz, sk;
  while (std::getline(csv, line)) {
    std::stringstream ls(line);
    std::string c[9];
    for (auto& x : c) std::getline(ls, x, ',');
    fx.push_back(std::stod(c[4]));
    fz.push_back(std::stod(c[6]));
    sk.push_back(std::stod(c[8]));
  }
  ASSERT_EQ(fx.size(), 4u);
  for (std::size_t i = 1; i < fx.size(); ++i) EXPECT_GT(fx[i], fx[i - 1]);
  for (std::size_t i = 0; i < fx.size(); ++i) {
    EXPECT_NEAR(fz[i], 1500.0, 1.0);  // the load is held
    EXPECT_GT(sk[i], 0.01);
    // SCM default soil: c = 0, phi = 30 deg: the thrust cannot exceed W tan(phi).
    EXPECT_LT(fx[i], fz[i] * std::tan(30.0 * 3.14159265358979 / 180.0));
  }
}

TEST(SoilScenario, LateralForceAtASlipAngleFollowsTydexAndStaysBelowTheShearStrength) {
  // Free rolling (kappa = 0) at slip angles -5, -2.5, 0, 2.5, 5 deg, 1500 N held.
  ScenarioDocument doc =
      load("soil_slip_sweep.toml", {"slip_sweep.kappa_points=0", "slip_sweep.alpha_points=5",
                                    "slip_sweep.alpha_max_deg=5.0", "slip_sweep.settle_m=0.25"});
  const std::string dir = bt::test::scratch_path("bt_soil_alpha_test").string();
  SlipSweepOptions opt;
  opt.out_dir = dir;
  std::ostringstream out, err;
  ASSERT_EQ(run_slip_sweep(doc, opt, out, err), 0) << err.str();
  std::ifstream csv(dir + "/slip_sweep.csv");
  std::string line;
  std::getline(csv, line);
  std::vector<double> alpha, fy, fz;
  while (std::getline(csv, line)) {
    std::stringstream ls(line);
    std::string c[9];
    for (auto& x : c) std::getline(ls, x, ',');
    alpha.push_back(std::stod(c[3]));
    fy.push_back(std::stod(c[5]));
    fz.push_back(std::stod(c[6]));
  }
  ASSERT_EQ(fy.size(), 5u);
  std::printf("F_y at alpha -5, -2.5, 0, 2.5, 5 deg: %.1f %.1f %.1f %.1f %.1f N\n", fy[0], fy[1],
              fy[2], fy[3], fy[4]);
  // TYDEX/ISO: a positive slip angle gives a negative lateral force, growing with alpha.
  EXPECT_DOUBLE_EQ(alpha[4], 5.0);
  EXPECT_LT(fy[3], 0.0);
  EXPECT_LT(fy[4], fy[3]);
  EXPECT_GT(fy[1], 0.0);
  EXPECT_GT(fy[0], fy[1]);
  EXPECT_LT(std::abs(fy[2]), 0.1 * std::abs(fy[4]));
  for (std::size_t i = 0; i < fy.size(); ++i) {
    EXPECT_NEAR(fz[i], 1500.0, 1.0);
    // SCM default soil: c = 0, phi = 30 deg: |F_y| < c A + W tan(phi).
    EXPECT_LT(std::abs(fy[i]), fz[i] * std::tan(30.0 * 3.14159265358979 / 180.0));
  }
}

TEST(SoilScenario, FinalSurfaceReadsBackAsTheNextRunsSurface) {
  // Run 1: the drop dents the soil; run 2 drops again onto soil_final.asc as its surface
  // (a new, virgin soil on the dented shape): it comes to rest lower than run 1 did.
  const std::string d1 = bt::test::scratch_path("bt_soil_surface_1").string();
  const std::string d2 = bt::test::scratch_path("bt_soil_surface_2").string();
  RunOptions opt;
  opt.scenario_dir = std::filesystem::path(example("soil_drop.toml")).parent_path().string();
  std::ostringstream out, err;
  ScenarioDocument a = load("soil_drop.toml", {"scenario.duration_s=0.4"});
  opt.out_dir = d1;
  ASSERT_EQ(run_scenario(a, opt, out, err).exit_code, 0) << err.str();
  ScenarioDocument b = load(
      "soil_drop.toml", {"scenario.duration_s=0.4", "soil.surface=\"" + d1 + "/soil_final.asc\""});
  opt.out_dir = d2;
  ASSERT_EQ(run_scenario(b, opt, out, err).exit_code, 0) << err.str();
  auto last_z = [](const std::string& dir) {
    std::ifstream f(dir + "/hub.csv");
    std::string line, last;
    while (std::getline(f, line)) last = line;
    std::stringstream ls(last);
    std::string c;
    for (int k = 0; k < 5; ++k) std::getline(ls, c, ',');
    return std::stod(c);  // z_m
  };
  const terrain::HeightGrid dent = terrain::load_esri_ascii(d1 + "/soil_final.asc");
  EXPECT_LT(dent.min_height_m(), -0.02);
  EXPECT_LT(last_z(d2), last_z(d1) - 0.01);
}

TEST(SoilScenario, WheelSinkingToTheRimStopsTheRunWithAMessage) {
  // 2 t on very soft soil: the tread alone cannot carry it; the run must stop, not bury
  // the wheel silently.
  const std::string dir = bt::test::scratch_path("bt_soil_rim_test").string();
  ScenarioDocument doc = load("soil_drop.toml", {"rig.mass_kg=2000.0", "soil.k_phi=5e4"});
  RunOptions opt;
  opt.out_dir = dir;
  std::ostringstream out, err;
  const RunResult r = run_scenario(doc, opt, out, err);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.error.find("rim sank into the soil"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("t = "), std::string::npos) << r.error;
  EXPECT_FALSE(std::filesystem::exists(dir + "/hub.csv"));  // only the .partial
  EXPECT_FALSE(std::filesystem::exists(dir + "/soil_final.asc"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/soil_final.tif"));
}

// Each soil key has one range; values on either side of its bounds get the same
// message, which states the interval docs/soil.md documents.
TEST(SoilScenario, RangeMessagesStateTheDocumentedInterval) {
  const std::string base = "[tyre]\nmodel = \"beam\"\n[ground]\ntype = \"soil\"\n[soil]\n";
  auto error_of = [&](const std::string& line) -> std::string {
    try {
      ScenarioDocument doc = ScenarioDocument::from_string(base + line + "\n", "r.toml");
      Simulation sim(doc);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of("friction_angle_deg = 95.0"),
            "r.toml:6: key 'soil.friction_angle_deg': value 95 is outside [0, 90)");
  EXPECT_EQ(error_of("friction_angle_deg = 90.0"),
            "r.toml:6: key 'soil.friction_angle_deg': value 90 is outside [0, 90)");
  EXPECT_EQ(error_of("friction_angle_deg = -1.0"),
            "r.toml:6: key 'soil.friction_angle_deg': value -1 is outside [0, 90)");
  EXPECT_EQ(error_of("cell_m = 0.0"),
            "r.toml:6: key 'soil.cell_m': value 0 is outside [0.0001, 1]");
  EXPECT_EQ(error_of("cell_m = 5.0"),
            "r.toml:6: key 'soil.cell_m': value 5 is outside [0.0001, 1]");
  EXPECT_EQ(error_of("cell_m = 0.00005"),
            "r.toml:6: key 'soil.cell_m': value 5e-05 is outside [0.0001, 1]");
  // The interval's ends: 0 and 1 are members where the brackets say so.
  EXPECT_EQ(error_of("bulldozing_erosion_angle_deg = 90.0"),
            "r.toml:6: key 'soil.bulldozing_erosion_angle_deg': value 90 is outside (0, 90)");
  EXPECT_EQ(error_of("bulldozing_flow_factor = 1.5"),
            "r.toml:6: key 'soil.bulldozing_flow_factor': value 1.5 is outside [0, 1]");
  EXPECT_EQ(error_of("bulldozing_smoothing_passes = 101"),
            "r.toml:6: key 'soil.bulldozing_smoothing_passes': value 101 is outside [0, 100]");
  EXPECT_EQ(error_of("bulldozing_flow_factor = 0.0\nbulldozing_smoothing_passes = 100"), "");
  EXPECT_EQ(error_of("friction_angle_deg = 0.0\ncohesion_Pa = 100.0"), "");
  // 1 m is inside the interval; under the default tyre (60 around, h_c = 32 mm) it is
  // refused as wider than 2 h_c, not as out of range.
  const std::string wide = error_of("cell_m = 1.0");
  EXPECT_EQ(wide.find("is outside"), std::string::npos) << wide;
  EXPECT_NE(wide.find("wider than twice the tread's element spacing"), std::string::npos) << wide;
}

// Columns wider than 2 h_c are refused before the run (on the thesis tread the wheel then
// turns backwards; docs/soil.md): exit 2, the message names both keys where they were set.
TEST(SoilScenario, ColumnsWiderThanTwiceTheElementSpacingAreRefused) {
  const std::string path = bt::test::scratch_path("bt_soil_wide_cells.toml").string();
  std::ofstream(path) << "[tyre]\nmodel = \"beam\"\nn_circ = 360\nn_lat = 3\n"
                         "[ground]\ntype = \"soil\"\n[soil]\ncell_m = 0.0107\n";
  ScenarioDocument doc = ScenarioDocument::from_file(path);
  RunOptions opt;
  opt.out_dir = bt::test::scratch_path("bt_soil_wide_cells").string();
  std::ostringstream out, err;
  const RunResult r = run_scenario(doc, opt, out, err);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.error.find(path + ": soil.cell_m (" + path +
                         ":8) = 0.0107 m is wider than twice the tread's element spacing"),
            std::string::npos)
      << r.error;
  EXPECT_NE(r.error.find("tyre.n_circ (" + path + ":3) = 360"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("use soil.cell_m <= 0.01064"), std::string::npos) << r.error;
  // 2 h_c itself runs (SoilScenario.TowedStiffWheelConverges... rolls on it).
  ScenarioDocument ok = ScenarioDocument::from_file(path);
  ok.apply_override("soil.cell_m=0.0106");
  ok.apply_override("scenario.duration_s=0.002");
  EXPECT_NO_THROW(Simulation sim(ok));
  std::filesystem::remove(path);
}

TEST(SoilScenario, BadSoilInputNamesFileLineAndKey) {
  const std::string base = R"(
[scenario]
kind = "drop"
duration_s = 0.01
[tyre]
model = "beam"
[ground]
type = "soil"
[soil]
)";
  struct Case {
    std::string text, key;
  };
  const std::vector<Case> cases = {
      {"n = 0.0", "soil.n"},
      {"k_phi = -1.0", "soil.k_phi"},
      {"friction_angle_deg = 90.0", "soil.friction_angle_deg"},
      {"cell_m = 0.0", "soil.cell_m"},
      {"janosi_k_m = 0.0", "soil.janosi_k_m"},
      {"elastic_k_Pa_per_m = 0.0", "soil.elastic_k_Pa_per_m"},
      {"damping_Pa_s_per_m = -1.0", "soil.damping_Pa_s_per_m"},
      {"preset = \"quicksand\"", "soil.preset"},
      {"surface = \"no_such_file.asc\"", "soil.surface"},
      {"surface = \"grid.csv\"", "soil.surface"},
      {"k_c = 0.0\nk_phi = 0.0", "soil.k_phi"},
      {"wrong_key = 1.0", "soil.wrong_key"},
      {"bulldozing = 1", "soil.bulldozing"},
      {"bulldozing_erosion_angle_deg = 0.0", "soil.bulldozing_erosion_angle_deg"},
      {"bulldozing_erosion_angle_deg = 90.0", "soil.bulldozing_erosion_angle_deg"},
      {"bulldozing_flow_factor = -0.1", "soil.bulldozing_flow_factor"},
      {"bulldozing_flow_factor = 1.2", "soil.bulldozing_flow_factor"},
      {"bulldozing_smoothing_passes = -1", "soil.bulldozing_smoothing_passes"},
      {"bulldozing_smoothing_passes = 101", "soil.bulldozing_smoothing_passes"},
      {"bulldozing_smoothing_passes = 2.5", "soil.bulldozing_smoothing_passes"},
  };
  for (const Case& c : cases) {
    ScenarioDocument doc = ScenarioDocument::from_string(base + c.text + "\n", "bad.toml");
    try {
      Simulation sim(doc);
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const ScenarioError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("bad.toml:1"), std::string::npos) << m;  // line 10 or later
      EXPECT_NE(m.find(c.key), std::string::npos) << m;
    }
  }
  // Only the beam tyre runs on soil.
  ScenarioDocument spring = ScenarioDocument::from_string(
      "[tyre]\nmodel = \"spring\"\n[ground]\ntype = \"soil\"\n", "spring.toml");
  try {
    Simulation sim(spring);
    ADD_FAILURE() << "spring tyre accepted on soil";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("tyre.model"), std::string::npos) << e.what();
  }
}

// Bulldozing through the engine: a short towed pass of soil_pull.toml (0.3 s, 15 cm).
struct BulldozedPass {
  double rut_m3 = 0.0, berm_m3 = 0.0;  // below and above the undisturbed surface
  double rut_depth_m = 0.0, berm_height_m = 0.0;
  double beside_m = 0.0;  // highest column beside the rut (|y| > width / 2), above z = 0
  int exit_code = -1;
};
BulldozedPass bulldozed_pass(const std::string& name, const std::vector<std::string>& sets) {
  const std::string dir = bt::test::scratch_path(name).string();
  // 5 mm columns: the berms' shape, not the converged resistance, is under test.
  std::vector<std::string> all = {"scenario.duration_s=0.3", "output.every_n_steps=100",
                                  "soil.cell_m=0.005"};
  all.insert(all.end(), sets.begin(), sets.end());
  ScenarioDocument doc = load("soil_pull.toml", all);
  RunOptions opt;
  opt.out_dir = dir;
  std::ostringstream out, err;
  BulldozedPass r;
  r.exit_code = run_scenario(doc, opt, out, err).exit_code;
  if (r.exit_code != 0) return r;
  // From the written surface (soil_final.asc: z0 - s_p on the plane z0 = 0).
  const terrain::HeightGrid fin = terrain::load_esri_ascii(dir + "/soil_final.asc");
  const double a = fin.dx_m() * fin.dy_m();
  for (int j = 0; j < fin.ny(); ++j) {
    for (int i = 0; i < fin.nx(); ++i) {
      const double h = fin.node(i, j);
      (h < 0.0 ? r.rut_m3 : r.berm_m3) += std::abs(h) * a;
      r.rut_depth_m = std::max(r.rut_depth_m, -h);
      r.berm_height_m = std::max(r.berm_height_m, h);
      if (std::abs(fin.y0_m() + j * fin.dy_m()) > 0.11) r.beside_m = std::max(r.beside_m, h);
    }
  }
  std::filesystem::remove_all(dir);
  return r;
}

TEST(SoilBulldozing, RollingPassConservesSoilVolumeAndRaisesBermsBesideTheRut) {
  const BulldozedPass r = bulldozed_pass("bt_bulldoze_volume", {"soil.bulldozing=true"});
  ASSERT_EQ(r.exit_code, 0);
  std::printf("rut %.4g m^3 (%.1f mm deep), berms %.4g m^3 (%.1f mm high)\n", r.rut_m3,
              1e3 * r.rut_depth_m, r.berm_m3, 1e3 * r.berm_height_m);
  EXPECT_GT(r.rut_depth_m, 0.02);
  EXPECT_NEAR(r.berm_m3, r.rut_m3, 0.01 * r.rut_m3);  // flow factor 1: all of it moved
  EXPECT_GT(r.beside_m, 0.002);                       // a berm beside the rut
  // Flow factor 0.5: half of each step's displaced volume is compacted (a heap loaded
  // again is displaced again, so the berms hold less than half the rut in the end).
  const BulldozedPass h = bulldozed_pass(
      "bt_bulldoze_half", {"soil.bulldozing=true", "soil.bulldozing_flow_factor=0.5"});
  ASSERT_EQ(h.exit_code, 0);
  EXPECT_GT(h.berm_m3, 0.05 * h.rut_m3);
  EXPECT_LT(h.berm_m3, 0.5 * h.rut_m3);
}

TEST(SoilBulldozing, BermHeightGrowsWithSinkage) {
  // 800 N and 1500 N on the same soil: the heavier wheel sinks deeper and heaps higher.
  const BulldozedPass light =
      bulldozed_pass("bt_bulldoze_light", {"soil.bulldozing=true", "rig.extra_load_N=554.75"});
  const BulldozedPass heavy = bulldozed_pass("bt_bulldoze_heavy", {"soil.bulldozing=true"});
  ASSERT_EQ(light.exit_code, 0);
  ASSERT_EQ(heavy.exit_code, 0);
  std::printf("800 N: rut %.1f mm, berm %.1f mm; 1500 N: rut %.1f mm, berm %.1f mm\n",
              1e3 * light.rut_depth_m, 1e3 * light.berm_height_m, 1e3 * heavy.rut_depth_m,
              1e3 * heavy.berm_height_m);
  EXPECT_GT(heavy.rut_depth_m, light.rut_depth_m * 1.1);
  EXPECT_GT(heavy.berm_height_m, light.berm_height_m * 1.1);
  EXPECT_GT(heavy.berm_m3, light.berm_m3 * 1.1);
}

TEST(SoilBulldozing, OffLeavesEveryColumnAndTheRunExactlyAsWithoutTheKeys) {
  auto run = [](const std::vector<std::string>& sets, std::vector<double>& hub) {
    std::vector<std::string> all = {"scenario.duration_s=0.1"};
    all.insert(all.end(), sets.begin(), sets.end());
    ScenarioDocument doc = load("soil_pull.toml", all);
    auto sim = std::make_unique<Simulation>(doc);
    while (!sim->done()) {
      sim->step();
      for (double v : {sim->rim().p_W.z(), sim->rim().omega_radps, sim->tyre_output().F_W.x(),
                       sim->tyre_output().F_W.z()})
        hub.push_back(v);
    }
    return sim;
  };
  std::vector<double> hub_a, hub_b;
  const auto a = run({}, hub_a);
  const auto b =
      run({"soil.bulldozing=false", "soil.bulldozing_flow_factor=0.5",
           "soil.bulldozing_erosion_angle_deg=20.0", "soil.bulldozing_smoothing_passes=9"},
          hub_b);
  EXPECT_TRUE(hub_a == hub_b);
  const terrain::SoilGrid& ga = *a->soil();
  const terrain::SoilGrid& gb = *b->soil();
  ASSERT_EQ(ga.touched_cells(), gb.touched_cells());
  long ix0, iy0, ix1, iy1;
  ASSERT_TRUE(ga.touched_bounds(ix0, iy0, ix1, iy1));
  long differ = 0, below = 0;
  for (long ix = ix0 - 2; ix <= ix1 + 2; ++ix) {
    for (long iy = iy0 - 2; iy <= iy1 + 2; ++iy) {
      const terrain::SoilCell* ca = ga.find(ix, iy);
      const terrain::SoilCell* cb = gb.find(ix, iy);
      if ((ca == nullptr) != (cb == nullptr)) {
        ++differ;
        continue;
      }
      if (ca == nullptr) continue;
      if (ca->plastic_sinkage_m != cb->plastic_sinkage_m ||
          ca->max_sinkage_m != cb->max_sinkage_m || ca->shear_disp_m != cb->shear_disp_m)
        ++differ;
      if (ca->plastic_sinkage_m < 0.0f) ++below;
    }
  }
  EXPECT_EQ(differ, 0);
  EXPECT_EQ(below, 0);  // no heap anywhere without bulldozing
}

TEST(SoilBulldozing, BadValuesExitWithStatus2NamingFileLineAndKey) {
  const std::string path = bt::test::scratch_path("bt_bulldoze_bad.toml").string();
  std::ofstream(path) << "[tyre]\nmodel = \"beam\"\n[ground]\ntype = \"soil\"\n[soil]\n"
                         "bulldozing = true\nbulldozing_flow_factor = 2.0\n";
  ScenarioDocument doc = ScenarioDocument::from_file(path);
  RunOptions opt;
  opt.out_dir = bt::test::scratch_path("bt_bulldoze_bad").string();
  std::ostringstream out, err;
  const RunResult r = run_scenario(doc, opt, out, err);
  std::filesystem::remove(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.error.find(std::filesystem::path(path).filename().string() +
                         ":7: key 'soil.bulldozing_flow_factor'"),
            std::string::npos)
      << r.error;
}

}  // namespace
}  // namespace bt::engine
