// [ground] from scenario text: every ground type and shape, relative paths, errors
// that name the scenario's file:line:key (and the data file's line), and the drop test
// on a flat heightfield (both back-ends) against the same drop on a plane.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "contact/scene_ground.h"
#include "contact_test_util.h"
#include "engine/ground_factory.h"
#include "engine/simulation.h"

namespace bt::engine {
namespace {

using contact::testing_util::ray;

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << (msg)

const std::string kExamples = std::string(BT_SOURCE_DIR) + "/examples";

std::unique_ptr<contact::Ground> build(const std::string& text, const std::string& dir,
                                       const std::string& name = "test.toml") {
  ScenarioDocument doc = ScenarioDocument::from_string(text, name);
  SectionReader g = doc.section("ground");
  auto ground = make_ground(g, dir);
  g.finish();
  return ground;
}

std::string error_of(const std::string& text, const std::string& dir = kExamples) {
  try {
    build(text, dir);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(GroundFactory, SceneWithEveryShapeType) {
  const std::string csv = contact::testing_util::write_file("flat.csv", "0,0,0\n0,0,0\n0,0,0\n");
  const auto g = build(R"(
[ground]
type = "scene"
[[ground.shape]]
type = "halfspace"
height_m = -0.5
[[ground.shape]]
type = "box"
name = "cleat"
size_m = [0.02, 0.6, 0.02]
position_m = [0.41, 0.0, 0.01]
[[ground.shape]]
type = "cylinder"
radius_m = 0.05
length_m = 1.0
position_m = [1.0, 0.0, 0.05]
rpy_deg = [90.0, 0.0, 0.0]
[[ground.shape]]
type = "sphere"
radius_m = 0.1
position_m = [2.0, 0.0, 0.0]
[[ground.shape]]
type = "convex"
file = "geometry/rock.obj"
position_m = [3.0, 0.0, 0.0]
[[ground.shape]]
type = "mesh"
file = "geometry/ramp.stl"
position_m = [4.0, 0.0, 0.0]
[[ground.shape]]
type = "heightfield"
file = ")" + csv + R"("
origin_m = [5.0, -0.5]
cell_size_m = 0.5
)",
                       kExamples);
  const Eigen::Vector3d down(0, 0, -1);
  EXPECT_NEAR(g->cast_ray(ray({0.41, 0.0, 0.5}, down)).t_m, 0.48, 1e-12);     // cleat top
  EXPECT_NEAR(g->cast_ray(ray({1.0, 0.2, 0.5}, down)).t_m, 0.4, 1e-12);       // log top
  EXPECT_NEAR(g->cast_ray(ray({2.0, 0.0, 0.5}, down)).t_m, 0.4, 1e-12);       // sphere top
  EXPECT_NEAR(g->cast_ray(ray({3.0, 0.0, 0.5}, down)).t_m, 0.42, 1e-12);      // rock top
  EXPECT_NEAR(g->cast_ray(ray({4.25, 0.0, 0.5}, down)).t_m, 0.45, 1e-12);     // mid-ramp
  EXPECT_NEAR(g->cast_ray(ray({5.5, 0.0, 0.5}, down)).t_m, 0.5, 1e-12);       // heightfield
  EXPECT_NEAR(g->cast_ray(ray({0.0, 0.0, 0.5}, down, 2.0)).t_m, 1.0, 1e-12);  // floor
  EXPECT_EQ(g->cast_ray(ray({0.41, 0.0, 0.5}, down)).object, 1);
  EXPECT_NE(g->describe().find("box 'cleat (ground.shape[1])'"), std::string::npos)
      << g->describe();
}

TEST(GroundFactory, HeightfieldBackendsAndMesh) {
  const std::string base = "[ground]\ntype = \"heightfield\"\nfile = \"rough_track.asc\"\n";
  const auto grid = build(base, kExamples);
  const auto fcl = build(base + "contact_backend = \"fcl\"\n", kExamples);
  EXPECT_NE(grid->describe().find("grid back-end"), std::string::npos);
  EXPECT_NE(fcl->describe().find("FCL"), std::string::npos);
  for (double x : {0.0, 0.5, 1.13, 2.2}) {
    const auto r = ray({x, 0.05, 0.3}, {0.1, 0.0, -1.0});
    EXPECT_NEAR(grid->cast_ray(r).t_m, fcl->cast_ray(r).t_m, 1e-9);
  }
  // offset_m shifts the grid.
  const auto up = build(base + "offset_m = [0.0, 0.0, 0.1]\n", kExamples);
  EXPECT_NEAR(up->cast_ray(ray({0.0, 0.0, 0.3}, {0, 0, -1})).t_m,
              grid->cast_ray(ray({0.0, 0.0, 0.3}, {0, 0, -1})).t_m - 0.1, 1e-12);
  const auto mesh = build(
      "[ground]\ntype = \"mesh\"\nfile = \"geometry/ramp.stl\"\n"
      "position_m = [1.0, 0.0, 0.0]\nscale = 2.0\n",
      kExamples);
  EXPECT_NEAR(mesh->cast_ray(ray({1.5, 0.0, 1.0}, {0, 0, -1})).t_m, 0.9, 1e-12);
  const auto plane = build("[ground]\ncontact_backend = \"fcl\"\nheight_m = 0.1\n", "");
  EXPECT_NEAR(plane->cast_ray(ray({0.0, 0.0, 1.0}, {0, 0, -1})).t_m, 0.9, 1e-12);
}

TEST(GroundFactory, ErrorsNameFileLineAndKey) {
  std::string e = error_of("[ground]\ntype = \"scene\"\n[[ground.shape]]\ntype = \"cone\"\n");
  EXPECT_HAS(e, "test.toml:4");
  EXPECT_HAS(e, "ground.shape[0].type");
  e = error_of("[ground]\ntype = \"scene\"\n[[ground.shape]]\ntype = \"box\"\n");
  EXPECT_HAS(e, "ground.shape[0].size_m");
  e = error_of(
      "[ground]\ntype = \"scene\"\n[[ground.shape]]\ntype = \"box\"\n"
      "size_m = [1, 1, 1]\ncolour = \"red\"\n");
  EXPECT_HAS(e, "test.toml:6");
  EXPECT_HAS(e, "unknown key 'ground.shape[0].colour'");
  e = error_of("[ground]\ntype = \"scene\"\n");
  EXPECT_HAS(e, "at least one");
  e = error_of("[ground]\ntype = \"scene\"\ncontact_backend = \"grid\"\n");
  EXPECT_HAS(e, "test.toml:3");
  EXPECT_HAS(e, "ground.contact_backend");
  // A broken data file: the scenario key and the data file's own line.
  const std::string bad = contact::testing_util::write_file("bad.obj", "v 0 0 0\nv 1 1\n");
  e = error_of("[ground]\ntype = \"mesh\"\nfile = \"" + bad + "\"\n");
  EXPECT_HAS(e, "test.toml:3");
  EXPECT_HAS(e, "ground.file");
  EXPECT_HAS(e, bad + ":2");
  e = error_of("[ground]\ntype = \"heightfield\"\nfile = \"missing.asc\"\n");
  EXPECT_HAS(e, "cannot open");
  EXPECT_HAS(e, kExamples + "/missing.asc");  // resolved against the scenario directory
  const std::string csv = contact::testing_util::write_file("nan.csv", "0,0\n0,nan\n");
  e = error_of("[ground]\ntype = \"heightfield\"\nfile = \"" + csv + "\"\n");
  EXPECT_HAS(e, "origin_m");
  e = error_of("[ground]\ntype = \"heightfield\"\nfile = \"" + csv +
               "\"\norigin_m = [0, 0]\ncell_size_m = 0.1\n");
  EXPECT_HAS(e, csv + ":2");
  EXPECT_HAS(e, "not finite");
  e = error_of("[ground]\ntype = \"heightfield\"\nfile = \"" + csv +
               "\"\norigin_m = [0, 0]\ncell_size_m = 0.0\n");
  EXPECT_HAS(e, "ground.cell_size_m");
  e = error_of("[ground]\ntype = \"heightfield\"\nfile = \"rough_track.asc\"\norigin_m = [0, 0]\n");
  EXPECT_HAS(e, "header");
  // Two separate tetrahedra are not one convex rock.
  const std::string two = contact::testing_util::write_file(
      "two.obj",
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 5 0 0\nv 6 0 0\nv 5 1 0\nv 5 0 1\n"
      "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 5 7 6\nf 5 6 8\nf 5 8 7\nf 6 7 8\n");
  e = error_of("[ground]\ntype = \"scene\"\n[[ground.shape]]\ntype = \"convex\"\nfile = \"" + two +
               "\"\n");
  EXPECT_HAS(e, "not convex");
}

// The thesis drop (examples/drop.toml's beam tyre), shortened, on a plane and on a
// flat heightfield at the same height: the same hub motion and loads step by step.
std::string drop_text(const std::string& ground) {
  std::ifstream in(kExamples + "/drop.toml");
  std::stringstream buf;
  buf << in.rdbuf();
  std::string s = buf.str();
  s = s.substr(0, s.find("[ground]")) + ground;
  const auto d = s.find("duration_s = 1.8");
  if (d != std::string::npos) s.replace(d, 16, "duration_s = 0.4");
  return s;
}

std::vector<std::array<double, 2>> run_drop(const std::string& ground, const std::string& dir) {
  ScenarioDocument doc = ScenarioDocument::from_string(drop_text(ground), "drop_test.toml");
  SimulationOptions opt;
  opt.threads = 1;
  opt.scenario_dir = dir;
  Simulation sim(doc, opt);
  std::vector<std::array<double, 2>> out;
  while (!sim.done()) {
    sim.step();
    out.push_back({sim.rim().p_W.z(), sim.tyre_output().F_W.z()});
  }
  return out;
}

TEST(GroundFactory, DropOnFlatHeightfieldEqualsDropOnPlane) {
  if (!std::ifstream(kExamples + "/drop.toml")) GTEST_SKIP() << "examples/drop.toml missing";
  std::string rows;
  for (int j = 0; j < 21; ++j) {
    for (int i = 0; i < 21; ++i) rows += std::string(i ? "," : "") + "0.02";
    rows += "\n";
  }
  const std::string csv = contact::testing_util::write_file("flat_drop.csv", rows);
  const std::string hf = "[ground]\ntype = \"heightfield\"\nfile = \"" + csv +
                         "\"\norigin_m = [-1.0, -1.0]\ncell_size_m = 0.1\n";
  const auto plane = run_drop("[ground]\ntype = \"plane\"\nheight_m = 0.02\n", "");
  const auto grid = run_drop(hf, "");
  const auto fcl = run_drop(hf + "contact_backend = \"fcl\"\n", "");
  ASSERT_EQ(plane.size(), grid.size());
  ASSERT_EQ(plane.size(), fcl.size());
  double peak = 0.0;
  for (std::size_t k = 0; k < plane.size(); ++k) {
    peak = std::max(peak, plane[k][1]);
    EXPECT_NEAR(grid[k][0], plane[k][0], 1e-9) << k;
    EXPECT_NEAR(fcl[k][0], plane[k][0], 1e-9) << k;
    EXPECT_NEAR(grid[k][1], plane[k][1], 1e-6 * (1.0 + std::abs(plane[k][1]))) << k;
    EXPECT_NEAR(fcl[k][1], plane[k][1], 1e-6 * (1.0 + std::abs(plane[k][1]))) << k;
  }
  EXPECT_GT(peak, 1000.0);  // the wheel did land (thesis: ~1.7 kN peak)
}

}  // namespace
}  // namespace bt::engine

namespace bt::engine {
namespace {

// The obstacle scenarios as shipped: the hub rises by about the obstacle's height
// (a rigid 20 mm cleat: less than 20 mm plus a little bounce; a 50 mm step: the hub
// ends 50 mm higher, within the tyre's change of deflection).
std::array<double, 3> hub_heights(const std::string& scenario, double t_end_s) {
  ScenarioDocument doc = ScenarioDocument::from_file(kExamples + "/" + scenario);
  SimulationOptions opt;
  opt.threads = 1;
  opt.scenario_dir = kExamples;
  Simulation sim(doc, opt);
  const double z0 = sim.rim().p_W.z();
  double z_max = z0;
  while (!sim.done() && sim.t() < t_end_s) {
    sim.step();
    z_max = std::max(z_max, sim.rim().p_W.z());
  }
  return {z0, z_max, sim.rim().p_W.z()};
}

TEST(ObstacleScenarios, CleatLiftsTheHubByAboutItsHeight) {
  const auto [z0, z_max, z_end] = hub_heights("cleat.toml", 1.4);
  EXPECT_GT(z_max - z0, 0.010);
  EXPECT_LT(z_max - z0, 0.025);
  EXPECT_NEAR(z_end, z0, 0.003);  // back on the floor after the cleat
}

TEST(ObstacleScenarios, StepRaisesTheHubBy50mm) {
  const auto [z0, z_max, z_end] = hub_heights("step.toml", 1.6);
  EXPECT_NEAR(z_end - z0, 0.05, 0.004);
  EXPECT_LT(z_max - z0, 0.06);
}

}  // namespace
}  // namespace bt::engine

namespace bt::engine {
namespace {

// A grid the FCL back-end would need more than the memory limit for (160 k cells at
// ~1.3 kB: about 210 MB, against 0.1 GiB) is refused before anything is built, with the
// numbers and the way out; the same grid on the grid back-end (8 B per node) is built.
TEST(GroundFactory, FclHeightfieldPastTheMemoryLimitIsRefusedWithTheNumbers) {
  std::string row;
  for (int i = 0; i < 401; ++i) row += i == 0 ? "0" : ",0";
  std::string csv;
  for (int j = 0; j < 401; ++j) csv += row + "\n";
  const std::string path = contact::testing_util::write_file("huge.csv", csv);
  const terrain::MemoryBudget limit = terrain::MemoryBudget::gib(0.1, "test limit");
  auto ground_of = [&](const std::string& backend) {
    ScenarioDocument doc = ScenarioDocument::from_string(
        "[ground]\ntype = \"heightfield\"\ncontact_backend = \"" + backend + "\"\nfile = \"" +
            path + "\"\norigin_m = [0.0, 0.0]\ncell_size_m = 0.01\n",
        "test.toml");
    SectionReader g = doc.section("ground");
    return make_ground(g, kExamples, nullptr, nullptr, nullptr, limit);
  };
  std::string e = "(no error)";
  try {
    ground_of("fcl");
  } catch (const ScenarioError& x) {
    e = x.what();
  }
  EXPECT_HAS(e,
             "test.toml: ground.contact_backend (test.toml:3) = \"fcl\" on the 401 x 401-node "
             "grid of ground.file (test.toml:4): (nx - 1) × (ny - 1) = 160000 cells need about");
  EXPECT_HAS(e, " B per cell) — more than the 0.1 GiB limit (test limit;");
  EXPECT_HAS(e, "contact_backend = \"grid\"");
  EXPECT_NE(ground_of("grid"), nullptr);
}

}  // namespace
}  // namespace bt::engine
