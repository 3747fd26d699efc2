// Impossible sizes are refused before anything is allocated (engine/size_checks.h): every
// case runs `beamtire` as a child under a 2 GB address-space limit (ulimit -v), so a
// regression that allocates first fails fast (a bad_alloc message, not the refusal)
// instead of eating the machine's memory. The refusal is exit status 2 with a message
// naming the keys, the count and the estimate.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "beamtire/beam_tyre_memory.h"
#include "engine/size_checks.h"
#include "tests/test_support.h"

#if defined(__SANITIZE_ADDRESS__)
#define BT_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BT_UNDER_ASAN 1
#endif
#endif

namespace {

namespace fs = std::filesystem;
using bt::test::source_path;

fs::path temp_dir(const std::string& name) {
  return bt::test::temp_dir("bt_budget_test_", name);
}

// `beamtire args` under a 2 GB address-space limit (not under ASan, whose shadow memory
// alone reserves terabytes of address space; its allocator refuses huge requests itself).
bt::test::CliResult run_limited(const std::string& args, const fs::path& dir) {
#ifdef BT_UNDER_ASAN
  return bt::test::run_beamtire(args, dir);
#else
  return bt::test::run_beamtire(args, dir, "ulimit -v 2000000; exec ");
#endif
}

void expect_has(const std::string& text, const std::string& needle) {
  EXPECT_NE(text.find(needle), std::string::npos) << "missing: " << needle << "\nin: " << text;
}

const std::string kPull = source_path("examples/pull.toml");

TEST(MemoryBudget, ImpossibleTyreRefusedWithKeysCountAndEstimate) {
  const fs::path d = temp_dir("tyre");
  const std::string sets = " --set tyre.n_circ=100000000 --set tyre.n_lat=100000";
  const auto r = run_limited("run " + kPull + sets + " --out " + (d / "out").string(), d);
  EXPECT_EQ(r.status, 2) << r.err;
  expect_has(r.err, kPull +
                        ": tyre.n_circ (--set) × tyre.n_lat (--set) = 100000000 × 100000 = "
                        "1e13 elements need about ");
  expect_has(r.err, " B per element) — more than the ");
  expect_has(r.err,
             "GiB limit (physical memory; raise with --max-memory-gb or [scenario] "
             "max_memory_gb)");
  EXPECT_FALSE(fs::exists(d / "out" / "hub.csv"));
  // --print-scenario refuses the same way instead of building the tyre.
  const auto p = run_limited("run " + kPull + sets + " --print-scenario", d);
  EXPECT_EQ(p.status, 2) << p.err;
  expect_has(p.err, "= 1e13 elements need about ");
  EXPECT_EQ(p.out, "");
  fs::remove_all(d);
}

TEST(MemoryBudget, LongAndWideTyresRefusedUnderTheLimitGiven) {
  const fs::path d = temp_dir("long");
  // 1e8 x 1 and 360 x 1e5: counts that fit in int, estimates past 1 GiB.
  auto a = run_limited("run " + kPull +
                           " --set tyre.n_circ=100000000 --set tyre.n_lat=1 --max-memory-gb 1"
                           " --print-scenario",
                       d);
  EXPECT_EQ(a.status, 2) << a.err;
  expect_has(a.err, "= 100000000 × 1 = 100000000 elements need about ");
  expect_has(a.err, "limit (--max-memory-gb 1;");
  auto b = run_limited(
      "run " + kPull + " --set tyre.n_lat=100000 --max-memory-gb 1 --print-scenario", d);
  EXPECT_EQ(b.status, 2) << b.err;
  expect_has(b.err, "tyre.n_circ (" + kPull +
                        ":49) × tyre.n_lat (--set) = 360 × 100000 = "
                        "36000000 elements need about ");
  fs::remove_all(d);
}

TEST(MemoryBudget, NormalExamplesPassTheCheck) {
  const fs::path d = temp_dir("normal");
  for (const char* ex : {"examples/pull.toml", "examples/soil_pull.toml", "examples/cleat.toml"}) {
    const auto r = run_limited("run " + source_path(ex) + " --print-scenario", d);
    EXPECT_EQ(r.status, 0) << ex << ": " << r.err;
  }
  fs::remove_all(d);
}

// A limit below a normal tyre refuses it with the same message form, and the estimate in
// the message is the documented sum of the state's terms (beamtire/beam_tyre_memory.h).
TEST(MemoryBudget, OptionAndKeyLowerTheLimit) {
  const fs::path d = temp_dir("lower");
  const auto r = run_limited("run " + kPull + " --max-memory-gb 0.0001 --print-scenario", d);
  EXPECT_EQ(r.status, 2) << r.err;
  expect_has(r.err, kPull + ": tyre.n_circ (" + kPull + ":49) × tyre.n_lat (" + kPull +
                        ":50) = 360 × 3 = 1080 elements need about ");
  expect_has(r.err, "0.0001 GiB limit (--max-memory-gb 0.0001;");
  bt::beamtire::BeamMemoryOptions mo;
  mo.friction = true;  // pull.toml has [friction]
  const double per = bt::beamtire::beam_tyre_memory(mo).total_B(360, 3) / 1080.0;
  char buf[64];
  std::snprintf(buf, sizeof buf,
                per >= 100.0 ? "(estimate %.0f B per element)" : "(estimate %.3g B per element)",
                per);
  expect_has(r.err, buf);
  // The scenario key does the same; the command line wins over it.
  const auto k =
      run_limited("run " + kPull + " --set scenario.max_memory_gb=0.0001 --print-scenario", d);
  EXPECT_EQ(k.status, 2) << k.err;
  expect_has(k.err, "(scenario.max_memory_gb (--set) = 0.0001; raise with");
  const auto w = run_limited(
      "run " + kPull + " --set scenario.max_memory_gb=0.0001 --max-memory-gb 1 --print-scenario",
      d);
  EXPECT_EQ(w.status, 0) << w.err;
  fs::remove_all(d);
}

// Peak RSS of a child (getrusage over the waited-for children: the largest so far, so the
// smaller net runs first).
long children_peak_rss_kB() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return u.ru_maxrss;
}

// The estimate against the real allocation: the RSS slope between two net sizes (the
// fixed costs cancel) must lie within a factor of the estimate's bytes per element.
TEST(MemoryBudget, EstimateWithinAFactorOfTheMeasuredSlope) {
#ifdef BT_UNDER_ASAN
  GTEST_SKIP() << "ASan's redzones and quarantine change the resident size per allocation";
#endif
  const fs::path d = temp_dir("rss");
  const long n1 = 20000L * 3, n2 = 100000L * 3;
  ASSERT_EQ(run_limited("run " + kPull + " --set tyre.n_circ=20000 --print-scenario", d).status, 0);
  const long rss1 = children_peak_rss_kB();
  ASSERT_EQ(run_limited("run " + kPull + " --set tyre.n_circ=100000 --print-scenario", d).status,
            0);
  const long rss2 = children_peak_rss_kB();
  const double slope_B = 1024.0 * static_cast<double>(rss2 - rss1) / static_cast<double>(n2 - n1);
  bt::beamtire::BeamMemoryOptions mo;
  mo.friction = true;
  const double est_B = bt::beamtire::beam_tyre_memory(mo).per_element_B;
  RecordProperty("measured_B_per_element", std::to_string(slope_B));
  RecordProperty("estimate_B_per_element", std::to_string(est_B));
  EXPECT_GT(slope_B, 0.0);
  EXPECT_LE(est_B, 3.0 * slope_B) << "measured " << slope_B << " B per element";
  EXPECT_GE(est_B, slope_B / 1.5) << "measured " << slope_B << " B per element";
  fs::remove_all(d);
}

TEST(MemoryBudget, SoilRutRefused) {
  const fs::path d = temp_dir("soil");
  const std::string ex = source_path("examples/soil_pull.toml");
  const auto r = run_limited("run " + ex +
                                 " --set soil.cell_m=0.0001 --max-memory-gb 0.1"
                                 " --print-scenario",
                             d);
  EXPECT_EQ(r.status, 2) << r.err;
  expect_has(r.err, ex + ": a rut of ");
  expect_has(r.err, "at soil.cell_m (--set) = 0.0001 m: ");
  expect_has(r.err, " soil cells need about ");
  expect_has(r.err, " B per cell) — more than the 0.1 GiB limit");
  fs::remove_all(d);
}

// With bulldozing the estimate also counts the berms beside the rut: at 40 degrees
// sqrt(r_ref width / tan 40) + a cell = sqrt(0.305 * 0.2 / 0.8391) + 0.0001 = 0.2697 m each.
TEST(MemoryBudget, SoilRutWithBermsRefused) {
  const fs::path d = temp_dir("soil_berms");
  const std::string ex = source_path("examples/soil_bulldozing.toml");
  const auto r = run_limited("run " + ex +
                                 " --set soil.cell_m=0.0001 --max-memory-gb 0.1"
                                 " --print-scenario",
                             d);
  EXPECT_EQ(r.status, 2) << r.err;
  expect_has(r.err, ex + ": a rut of ");
  expect_has(r.err, " × 0.739648 m (tyre width + 2 cells + 2 berms of 0.269724 m) at soil.cell_m");
  fs::remove_all(d);
}

TEST(MemoryBudget, HeightfieldGridAndFclMeshRefused) {
  const fs::path d = temp_dir("hf");
  const std::string ex = source_path("examples/heightfield.toml");
  // 151 x 30 nodes: the reader's 16 B per node fits in 1 MB, FCL's ~1 kB per cell does not.
  const auto f = run_limited(
      "run " + ex + " --set ground.contact_backend=fcl --max-memory-gb 0.001 --print-scenario", d);
  EXPECT_EQ(f.status, 2) << f.err;
  expect_has(f.err,
             "ground.contact_backend (--set) = \"fcl\" on the 151 x 30-node grid of "
             "ground.file (" +
                 ex + ":50): (nx - 1) × (ny - 1) = 4350 cells need about ");
  // Below the reader's estimate the grid file itself is refused, naming its header.
  const auto g = run_limited("run " + ex + " --max-memory-gb 0.00001 --print-scenario", d);
  EXPECT_EQ(g.status, 2) << g.err;
  expect_has(g.err, "key 'ground.file'");
  expect_has(g.err, "rough_track.asc:1: ncols × nrows = 151 × 30 = 4530 nodes need about ");
  fs::remove_all(d);
}

TEST(MemoryBudget, MeshFileRefused) {
  const fs::path d = temp_dir("mesh");
  std::ifstream base(kPull);
  std::string text((std::istreambuf_iterator<char>(base)), std::istreambuf_iterator<char>());
  const auto g = text.find("[ground]");
  ASSERT_NE(g, std::string::npos);
  const auto next = text.find("\n[", g + 1);
  text = text.substr(0, g) + "[ground]\ntype = \"mesh\"\nfile = \"" +
         source_path("examples/geometry/ramp.stl") + "\"\n" + text.substr(next + 1);
  std::ofstream(d / "mesh.toml") << text;
  const auto r = run_limited(
      "run " + (d / "mesh.toml").string() + " --max-memory-gb 1e-7 --print-scenario", d);
  EXPECT_EQ(r.status, 2) << r.err;
  expect_has(r.err, "ground.file (" + (d / "mesh.toml").string());
  expect_has(r.err, " triangles need about ");
  fs::remove_all(d);
}

std::string axis(const std::string& key, int n) {
  std::string s = "[[sweep.axis]]\nkey = \"" + key + "\"\nvalues = [";
  for (int k = 0; k < n; ++k) s += (k ? ", " : "") + std::to_string(1.0 + k);
  return s + "]\n";
}

TEST(MemoryBudget, SweepCaseCountsRefusedBeforeAnyCase) {
  const fs::path d = temp_dir("sweep");
  const std::string head = "[sweep]\nbase = \"" + kPull + "\"\n";
  // 101^3 = 1030301 cases: past the documented maximum.
  std::ofstream(d / "big.toml") << head + axis("rig.mass_kg", 101) + axis("friction.mu", 101) +
                                       axis("rig.x.velocity_mps", 101);
  auto r = run_limited("sweep " + (d / "big.toml").string() + " --out " + (d / "o").string(), d);
  EXPECT_EQ(r.status, 2) << r.err;
  expect_has(r.err, "= 101 × 101 × 101 = 1030301 cases: more than the 1000000 cases a sweep");
  EXPECT_FALSE(fs::exists(d / "o"));
  // 100^10 overflows 64 bits: saturated, not wrapped to a small count.
  std::string many = head;
  for (int k = 0; k < 10; ++k) many += axis("rig.k" + std::to_string(k), 100);
  std::ofstream(d / "many.toml") << many;
  r = run_limited("sweep " + (d / "many.toml").string() + " --out " + (d / "o").string(), d);
  EXPECT_EQ(r.status, 2) << r.err;
  expect_has(r.err, "= more than 1.8e19 cases need about ");
  // Under a tiny limit a two-case sweep is refused by its estimate, axes named with lines.
  std::ofstream(d / "two.toml") << head + axis("rig.mass_kg", 2);
  r = run_limited("sweep " + (d / "two.toml").string() + " --out " + (d / "o").string() +
                      " --max-memory-gb 1e-8",
                  d);
  EXPECT_EQ(r.status, 2) << r.err;
  expect_has(r.err, "rig.mass_kg (" + (d / "two.toml").string() + ":3) = 2 cases need about ");
  // A cases table the same, at its first row.
  std::ofstream(d / "cases.csv") << "rig.mass_kg\n20\n30\n";
  std::ofstream(d / "table.toml") << head + "cases = \"cases.csv\"\n";
  r = run_limited("sweep " + (d / "table.toml").string() + " --out " + (d / "o").string() +
                      " --max-memory-gb 1e-8",
                  d);
  EXPECT_EQ(r.status, 2) << r.err;
  expect_has(r.err, "cases.csv:2: rows of the cases table");
  expect_has(r.err, "= 1 cases need about ");
  EXPECT_FALSE(fs::exists(d / "o"));
  fs::remove_all(d);
}

TEST(MemoryBudget, SlipSweepPointsRefused) {
  const fs::path d = temp_dir("slip");
  const std::string ex = source_path("examples/slip_sweep.toml");
  const auto r =
      run_limited("slip-sweep " + ex + " --out " + (d / "o").string() + " --max-memory-gb 1e-6", d);
  EXPECT_EQ(r.status, 2) << r.err;
  expect_has(r.err, "slip_sweep.laws (" + ex + ":15) × (slip_sweep.kappa_points (" + ex +
                        ":20) + slip_sweep.alpha_points (" + ex +
                        ":22)) = 3 × (13 + 9) = 66 "
                        "points need about ");
  fs::remove_all(d);
}

}  // namespace
