// The per-element ground forces users get in elements.csv add up to the hub wrench in
// hub.csv: read back from the written files (what users get) for the example
// scenarios: drop (frictionless), pull with each friction law, cleat (box on a
// half-space) and heightfield.
//
// Tolerance: 1e-9 relative to the hub's load (|F| for forces, |M| + r_ref |F| for
// moments, so a near-zero moment component is not compared with itself), plus the
// bound that the printed digits allow: elements.csv has 9 decimals (0.5 nN, 0.5 nm per
// value) and hub.csv 10 significant digits.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "engine/run.h"
#include "engine/scenario_reader.h"

#include "tests/test_support.h"

namespace bt::engine {
namespace {

namespace fs = std::filesystem;

using bt::test::source_dir;

// A CSV file with a header: column index by name, rows as numbers.
struct Csv {
  std::map<std::string, int> col;
  std::vector<std::vector<double>> rows;
  double at(std::size_t r, const std::string& name) const { return rows[r][col.at(name)]; }
};

Csv read_csv(const fs::path& p) {
  Csv c;
  std::ifstream in(p);
  EXPECT_TRUE(in.good()) << p;
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  std::string name;
  int k = 0;
  while (std::getline(hs, name, ',')) c.col[name] = k++;
  while (std::getline(in, line)) {
    std::vector<double> v;
    v.reserve(static_cast<std::size_t>(k));
    const char* s = line.c_str();
    char* end = nullptr;
    while (*s != '\0') {
      v.push_back(std::strtod(s, &end));
      s = *end == ',' ? end + 1 : end;
      if (end == s && *s != '\0') break;
    }
    EXPECT_EQ(static_cast<int>(v.size()), k) << line;
    c.rows.push_back(std::move(v));
  }
  return c;
}

struct Case {
  const char* example;
  std::vector<std::string> sets;
};

struct SumStats {
  int steps_compared = 0;
  int loaded_steps = 0;  // steps with |F| > 10 N
  double worst_F_rel = 0.0, worst_M_rel = 0.0;
};

SumStats check_sums(const Case& c) {
  const fs::path out = fs::temp_directory_path() / ("bt_force_sum_" + std::to_string(getpid()) +
                                                    "_" + fs::path(c.example).stem().string());
  fs::remove_all(out);
  const std::string file = source_dir() + "/examples/" + c.example;
  ScenarioDocument doc = ScenarioDocument::from_file(file);
  for (const std::string& s : c.sets) doc.apply_override(s);
  doc.apply_override("output.elements=true");
  RunOptions opt;
  opt.out_dir = out.string();
  opt.scenario_label = file;
  opt.scenario_dir = fs::path(file).parent_path().string();
  std::ostringstream o, e;
  const RunResult r = run_scenario(doc, opt, o, e);
  EXPECT_EQ(r.exit_code, 0) << e.str();

  const Csv hub = read_csv(out / "hub.csv");
  const Csv el = read_csv(out / "elements.csv");
  std::map<long, std::size_t> hub_row;
  for (std::size_t k = 0; k < hub.rows.size(); ++k) hub_row[std::lround(hub.at(k, "step"))] = k;

  // Per step: force sum, moment about the hub, and the printed-digit bounds.
  struct Acc {
    Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
    double dF = 0.0, dM = 0.0;
  };
  std::map<long, Acc> acc;
  const double dv = 0.5e-9 * std::sqrt(3.0);  // |rounding| of a printed 3-vector
  for (std::size_t k = 0; k < el.rows.size(); ++k) {
    const long step = std::lround(el.at(k, "step"));
    const auto h = hub_row.find(step);
    EXPECT_NE(h, hub_row.end()) << "element step " << step << " has no hub row";
    if (h == hub_row.end()) continue;
    const Eigen::Vector3d hub_p(hub.at(h->second, "x_m"), hub.at(h->second, "y_m"),
                                hub.at(h->second, "z_m"));
    const Eigen::Vector3d F(el.at(k, "Fx_world_N"), el.at(k, "Fy_world_N"), el.at(k, "Fz_world_N"));
    const Eigen::Vector3d p(el.at(k, "px_world_m"), el.at(k, "py_world_m"), el.at(k, "pz_world_m"));
    // The element-frame columns are components of the same vector.
    EXPECT_NEAR(std::hypot(el.at(k, "F_theta_N"), el.at(k, "F_z_N"), el.at(k, "F_r_N")), F.norm(),
                2e-9 + 1e-12 * F.norm());
    Acc& a = acc[step];
    a.F += F;
    a.M += (p - hub_p).cross(F);
    a.dF += dv;
    a.dM += dv * (p - hub_p).norm() + (dv + 1e-10 * hub_p.norm()) * F.norm();
  }
  SumStats st;
  for (const auto& [step, a] : acc) {
    const std::size_t h = hub_row.at(step);
    const Eigen::Vector3d F(hub.at(h, "Fx_world_N"), hub.at(h, "Fy_world_N"),
                            hub.at(h, "Fz_world_N"));
    const Eigen::Vector3d M(hub.at(h, "Mx_world_Nm"), hub.at(h, "My_world_Nm"),
                            hub.at(h, "Mz_world_Nm"));
    const double r_ref = 0.305;  // every example's unloaded radius
    const double scale_F = F.norm(), scale_M = M.norm() + r_ref * F.norm();
    // hub.csv: 10 significant digits per component.
    const double hub_F = 1e-10 * F.lpNorm<1>(), hub_M = 1e-10 * M.lpNorm<1>();
    const double errF = (a.F - F).norm(), errM = (a.M - M).norm();
    EXPECT_LE(errF, 1e-9 * scale_F + a.dF + hub_F)
        << c.example << " step " << step << ": sum " << a.F.transpose() << " hub " << F.transpose();
    EXPECT_LE(errM, 1e-9 * scale_M + a.dM + hub_M)
        << c.example << " step " << step << ": sum " << a.M.transpose() << " hub " << M.transpose();
    ++st.steps_compared;
    if (scale_F > 10.0) {
      ++st.loaded_steps;
      st.worst_F_rel = std::max(st.worst_F_rel, errF / scale_F);
      st.worst_M_rel = std::max(st.worst_M_rel, errM / scale_M);
    }
  }
  fs::remove_all(out);
  return st;
}

void expect_loaded(const SumStats& s, int min_loaded) {
  EXPECT_GE(s.loaded_steps, min_loaded);
  // Printed resolution is ~1e-12 of these loads: the sums are far inside 1e-9.
  EXPECT_LT(s.worst_F_rel, 1e-9);
  std::cout << "  " << s.loaded_steps << " loaded steps; worst relative error: force "
            << s.worst_F_rel << ", moment " << s.worst_M_rel << "\n";
}

TEST(ElementForceSum, DropFrictionless) {
  // The whole net every 5 steps, over the first impact and rebound.
  const SumStats s = check_sums({"drop.toml",
                                 {"scenario.duration_s=0.4", "output.elements_every_n_steps=5",
                                  "output.elements_contact_only=false"}});
  expect_loaded(s, 10);
}

TEST(ElementForceSum, PullEachFrictionLaw) {
  for (const char* law : {"kinematic", "coulomb", "stick_slip"}) {
    SCOPED_TRACE(law);
    const SumStats s =
        check_sums({"pull.toml",
                    {"scenario.duration_s=0.3", std::string("friction.law=\"") + law + "\"",
                     "output.elements_every_n_steps=10"}});
    expect_loaded(s, 25);
  }
}

TEST(ElementForceSum, CleatEdgesAndTop) {
  // While the tyre climbs the cleat (front edge at x = 0.40 m): inclined normals.
  const SumStats s = check_sums({"cleat.toml",
                                 {"scenario.duration_s=0.95", "output.elements_t_start_s=0.6",
                                  "output.elements_every_n_steps=5"}});
  expect_loaded(s, 60);
}

TEST(ElementForceSum, Heightfield) {
  const SumStats s = check_sums(
      {"heightfield.toml", {"scenario.duration_s=0.6", "output.elements_every_n_steps=10"}});
  expect_loaded(s, 55);
}

}  // namespace
}  // namespace bt::engine
