// Whole runs with outputs: the resolved scenario survives a round trip through run.json
// and through the resolved TOML beside it; a failed run leaves no complete-looking
// file; hub.csv has the promised columns and rows.
#include "engine/run.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/outputs.h"
#include "engine/scenario_reader.h"
#include "engine/simulation.h"

#include "tests/test_support.h"

namespace bt::engine {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  return bt::test::temp_dir("bt_run_test_", name, false);
}

using bt::test::slurp;

RunResult run_text(const std::string& text, const fs::path& out) {
  ScenarioDocument doc = ScenarioDocument::from_string(text, "run_test.toml");
  RunOptions opt;
  opt.out_dir = out.string();
  opt.scenario_label = "run_test.toml";
  std::ostringstream o, e;
  return run_scenario(doc, opt, o, e);
}

// JSON (as written by toml++'s JSON formatter) back to a TOML table: integers stay
// integers, floats stay floats.
toml::table to_toml(const nlohmann::json& j);
toml::array to_toml_array(const nlohmann::json& j) {
  toml::array a;
  for (const auto& e : j) {
    if (e.is_object()) {
      a.push_back(to_toml(e));
    } else if (e.is_number_integer()) {
      a.push_back(e.get<int64_t>());
    } else if (e.is_number_float()) {
      a.push_back(e.get<double>());
    } else if (e.is_boolean()) {
      a.push_back(e.get<bool>());
    } else if (e.is_string()) {
      a.push_back(e.get<std::string>());
    } else if (e.is_array()) {
      a.push_back(to_toml_array(e));
    }
  }
  return a;
}
toml::table to_toml(const nlohmann::json& j) {
  toml::table t;
  for (const auto& [k, v] : j.items()) {
    if (v.is_object()) {
      t.insert(k, to_toml(v));
    } else if (v.is_array()) {
      t.insert(k, to_toml_array(v));
    } else if (v.is_number_integer()) {
      t.insert(k, v.get<int64_t>());
    } else if (v.is_number_float()) {
      t.insert(k, v.get<double>());
    } else if (v.is_boolean()) {
      t.insert(k, v.get<bool>());
    } else if (v.is_string()) {
      t.insert(k, v.get<std::string>());
    }
  }
  return t;
}

const char* kScenario = R"(
[scenario]
kind = "pull"
duration_s = 0.05
dt_s = 0.0005
description = "round trip"
[integrator]
gamma = 0.6
beta = 0.3025
[rig]
mass_kg = 27.5
camber_deg = 1.5
[rig.phi]
initial_rad = 0.25
[tyre]
stiffness_Npm = 1.8e5
[output]
every_n_steps = 10
)";

TEST(Run, ResolvedScenarioRoundTripsThroughRunJsonAndToml) {
  const fs::path out = temp_dir("roundtrip");
  ScenarioDocument doc = ScenarioDocument::from_string(kScenario, "run_test.toml");
  RunOptions opt;
  opt.out_dir = out.string();
  std::ostringstream o, e;
  const RunResult r = run_scenario(doc, opt, o, e);
  ASSERT_EQ(r.exit_code, 0) << e.str();
  const toml::table& resolved = doc.resolved();
  // Every key of every section is there, defaults included.
  ASSERT_NE(resolved.at_path("rig.z.motion").as_string(), nullptr);
  EXPECT_EQ(resolved.at_path("tyre.model").value_or(std::string()), "spring");
  EXPECT_EQ(resolved.at_path("rig.x.velocity_mps").value_or(0.0), 0.5);

  // run.json holds the same tree.
  const nlohmann::json j = nlohmann::json::parse(slurp(out / kRunJson));
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_EQ(j.at("version"), BT_VERSION);
  EXPECT_EQ(j.at("steps"), 100);
  const toml::table from_json = to_toml(j.at("scenario"));
  EXPECT_EQ(from_json, resolved);

  // Re-loading what run.json holds resolves to the same scenario again.
  std::ostringstream text;
  text << toml::toml_formatter{from_json};
  ScenarioDocument again = ScenarioDocument::from_string(text.str(), "from_run_json.toml");
  Simulation sim(again);
  EXPECT_EQ(again.resolved(), resolved);

  // So does the resolved TOML written beside it.
  ScenarioDocument beside = ScenarioDocument::from_file((out / kResolvedToml).string());
  Simulation sim2(beside);
  EXPECT_EQ(beside.resolved(), resolved);
  fs::remove_all(out);
}

TEST(Run, HubCsvHasHeaderWithUnitsAndOneRowPerOutputStep) {
  const fs::path out = temp_dir("hub");
  ASSERT_EQ(run_text(kScenario, out).exit_code, 0);
  std::ifstream in(out / kHubCsv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header + "\n", HubCsvWriter::header());
  for (const char* col : {"t_s", "x_m", "y_m", "z_m", "phi_rad", "vx_mps", "vz_mps", "omega_radps",
                          "slip", "Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm"}) {
    std::string padded = ",";
    padded += header;
    padded += ",";
    std::string key = ",";
    key += col;
    key += ",";
    EXPECT_NE(padded.find(key), std::string::npos) << col;
  }
  int rows = 0;
  std::string last;
  for (std::string line; std::getline(in, line); ++rows) last = line;
  EXPECT_EQ(rows, 100 / 10 + 1);  // step 0 and every 10th of 100
  EXPECT_EQ(last.rfind("100,0.05,", 0), 0u) << last;
  EXPECT_FALSE(fs::exists(out / (std::string(kHubCsv) + ".partial")));
  fs::remove_all(out);
}

TEST(Run, NonFiniteStateStopsTheRunAndLeavesNoCompleteFiles) {
  const fs::path out = temp_dir("blowup");
  // Stale outputs of an earlier run must not survive as if they were this run's.
  fs::create_directories(out);
  std::ofstream(out / kHubCsv) << "stale\n";
  // The implicit integrator is too stable to blow up on physical input, so overflow a
  // prescribed coordinate: x = v t passes the largest double at t = 1.8 s.
  ScenarioDocument doc = ScenarioDocument::from_string(
      "[scenario]\nduration_s = 2.0\ndt_s = 0.01\n[rig.x]\nmotion = \"rate\"\n"
      "velocity_mps = 1e308\n",
      "blowup.toml");
  RunOptions opt;
  opt.out_dir = out.string();
  std::ostringstream o, e;
  const RunResult r = run_scenario(doc, opt, o, e);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.error.rfind("non-finite x_m (inf) at step 180 (t = 1.8 s)", 0), 0u) << r.error;
  EXPECT_NE(e.str().find("run failed"), std::string::npos);
  EXPECT_FALSE(fs::exists(out / kHubCsv));
  EXPECT_FALSE(fs::exists(out / kResolvedToml));
  EXPECT_TRUE(fs::exists(out / (std::string(kHubCsv) + ".partial")));
  const nlohmann::json j = nlohmann::json::parse(slurp(out / kRunJson));
  EXPECT_EQ(j.at("status"), "failed");
  EXPECT_EQ(j.at("exit_code"), 1);
  EXPECT_EQ(j.at("error"), r.error);
  fs::remove_all(out);
}

TEST(Run, NewtonFailureIsAnErrorByDefault) {
  const fs::path out = temp_dir("newton");
  const RunResult r = run_text(
      "[scenario]\nduration_s = 0.2\n[tyre]\nstiffness_Npm = 1e305\n[integrator]\n"
      "newton_max_iterations = 1\n",
      out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.error.rfind("Newton iterations did not converge at step ", 0), 0u) << r.error;
  EXPECT_FALSE(fs::exists(out / kHubCsv));
  fs::remove_all(out);
}

// run.json's tyre_stages_s: the beam tyre's stage timers, every stage present, the
// ones the thesis pull exercises positive, soil 0 (no soil), and together not more
// than the tyre's evaluation time the rig measured around them (plus commit, which may
// re-evaluate); a model without stages writes none.
TEST(Run, BeamTyreStageTimesAreInRunJson) {
  const fs::path out = temp_dir("stages");
  const fs::path file = fs::path(bt::test::source_dir()) / "examples" / "pull.toml";
  ScenarioDocument doc = ScenarioDocument::from_file(file.string());
  doc.apply_override("scenario.duration_s=0.05");
  RunOptions opt;
  opt.out_dir = out.string();
  std::ostringstream o, e;
  ASSERT_EQ(run_scenario(doc, opt, o, e).exit_code, 0) << e.str();
  const nlohmann::json j = nlohmann::json::parse(slurp(out / kRunJson));
  const nlohmann::json& st = j.at("tyre_stages_s");
  double sum = 0.0;
  for (const char* k :
       {"rays", "radial_solve", "tangential_solve", "friction_law", "wrench", "jacobian", "soil"}) {
    ASSERT_TRUE(st.contains(k)) << k;
    const double v = st.at(k).get<double>();
    EXPECT_GE(v, 0.0) << k;
    if (std::string(k) != "soil") {
      EXPECT_GT(v, 0.0) << k;
    }
    sum += v;
  }
  EXPECT_EQ(st.at("soil").get<double>(), 0.0);
  const nlohmann::json& tm = j.at("timings_s");
  EXPECT_LE(sum, tm.at("tyre_evaluate").get<double>() + tm.at("commit").get<double>());
  fs::remove_all(out);

  ASSERT_EQ(run_text("[scenario]\nduration_s = 0.05\n", out).exit_code, 0);  // spring tyre
  EXPECT_FALSE(nlohmann::json::parse(slurp(out / kRunJson)).contains("tyre_stages_s"));
  fs::remove_all(out);
}

// A run on deformable soil names the soil, its preset (or "custom" when a soil
// parameter differs from the preset's) and its cell size, not just the undisturbed
// surface, in the summary's first line and in run.json's "ground".
// The thesis pull (examples/pull.toml, 0.2 s). Defaults: the Jacobian is computed only
// when Newton forms a matrix (at most once per step, so fewer times than the tyre is
// evaluated) and one correction per step suffices (at most two evaluations: predictor
// and corrected state; commit() evaluates nothing). With newton_rel_tol = 1e-6 most
// steps end on the linear step: at most 1.5 evaluations per step.
struct PullCounts {
  double evaluations_per_step = 0.0, jacobians_per_step = 0.0;
  long failures = 0;
};
PullCounts pull_counts(const std::string& rel_tol) {
  const fs::path file = fs::path(bt::test::source_dir()) / "examples" / "pull.toml";
  ScenarioDocument doc = ScenarioDocument::from_file(file.string());
  doc.apply_override("scenario.duration_s=0.2");
  if (!rel_tol.empty()) doc.apply_override("integrator.newton_rel_tol=" + rel_tol);
  Simulation sim(doc);
  const long evals0 = sim.counters().tyre_evaluations;  // the initial acceleration
  const long jac0 = sim.counters().tyre_jacobians;
  while (!sim.done()) sim.step();
  const SimulationCounters c = sim.counters();
  const auto steps = static_cast<double>(sim.step_index());
  EXPECT_EQ(sim.step_index(), 200);
  PullCounts p;
  p.evaluations_per_step = static_cast<double>(c.tyre_evaluations - evals0) / steps;
  p.jacobians_per_step = static_cast<double>(c.tyre_jacobians - jac0) / steps;
  p.failures = c.newton_failures;
  return p;
}

TEST(Run, ThesisPullEvaluatesTheJacobianOnlyWhenNewtonFormsAMatrix) {
  const PullCounts d = pull_counts("");
  EXPECT_EQ(d.failures, 0);
  EXPECT_LE(d.evaluations_per_step, 2.0);
  EXPECT_GT(d.jacobians_per_step, 0.0);
  EXPECT_LE(d.jacobians_per_step, 1.0);
  EXPECT_LT(d.jacobians_per_step, d.evaluations_per_step);
  const PullCounts loose = pull_counts("1e-6");
  EXPECT_EQ(loose.failures, 0);
  EXPECT_LE(loose.evaluations_per_step, 1.5);
  EXPECT_LE(loose.jacobians_per_step, 1.0);
}

// The Magic Formula pull (examples/mf_pull.toml, 0.5 s): the tyre has no analytic
// Jacobian, so Newton's matrix comes from finite differences (two columns, then one
// more evaluation at the accepted iterate); reused from the last step, a step takes the
// predictor and about one correction: at most 2.5 evaluations per step.
TEST(Run, MagicFormulaPullReusesTheFiniteDifferenceMatrix) {
  const fs::path dir = fs::path(bt::test::source_dir()) / "examples";
  ScenarioDocument doc = ScenarioDocument::from_file((dir / "mf_pull.toml").string());
  doc.apply_override("scenario.duration_s=0.5");
  SimulationOptions opt;
  opt.scenario_dir = dir.string();  // the property file is beside it
  Simulation sim(doc, opt);
  const long evals0 = sim.counters().tyre_evaluations;  // the initial acceleration
  while (!sim.done()) sim.step();
  const SimulationCounters c = sim.counters();
  ASSERT_EQ(sim.step_index(), 500);
  EXPECT_EQ(c.newton_failures, 0);
  EXPECT_EQ(c.tyre_jacobians, 0);
  EXPECT_GT(c.fd_jacobian_steps, 0);
  EXPECT_LE(static_cast<double>(c.tyre_evaluations - evals0) / 500.0, 2.5);
}

TEST(Run, SoilRunSaysSoilWithPresetAndCellSize) {
  const std::string base = R"(
[scenario]
kind = "drop"
duration_s = 0.002
dt_s = 0.001
[rig]
mass_kg = 20.0
[rig.z]
motion = "free"
initial_m = 0.35
[tyre]
model = "beam"
n_circ = 24
n_lat = 1
[ground]
type = "soil"
[soil]
preset = "chrono_soft"
cell_m = 0.02
)";
  const struct {
    std::string extra, ground;
  } cases[] = {{"", "soil (preset chrono_soft, cell 20 mm) over plane n=(0,0,1) offset=0 m"},
               // k_phi differs from chrono_soft's 2e5.
               {"k_phi = 3e5\n",
                "soil (custom, from preset chrono_soft, cell 20 mm) over plane n=(0,0,1) "
                "offset=0 m"},
               // The preset's own value written out is still the preset.
               {"k_phi = 2e5\nheight_m = -0.01\n",
                "soil (preset chrono_soft, cell 20 mm) over plane n=(0,0,1) offset=-0.01 m"}};
  for (const auto& c : cases) {
    const fs::path out = temp_dir("soil_ground");
    ScenarioDocument doc = ScenarioDocument::from_string(base + c.extra, "soil.toml");
    RunOptions opt;
    opt.out_dir = out.string();
    opt.scenario_label = "soil.toml";
    std::ostringstream o, e;
    ASSERT_EQ(run_scenario(doc, opt, o, e).exit_code, 0) << e.str();
    const std::string summary = o.str();
    const std::string first = summary.substr(0, summary.find('\n'));
    EXPECT_NE(first.find("beam tyre on " + c.ground + " (soil.toml)"), std::string::npos) << first;
    std::ifstream in(out / "run.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j.at("ground").get<std::string>(), c.ground);
    fs::remove_all(out);
  }
}

TEST(Run, BadInputExitsWithTwoAndWritesOnlyAFailedRunJson) {
  const fs::path out = temp_dir("badinput");
  const RunResult r = run_text("[rig]\nmass_kg = -3\n", out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.error, "run_test.toml:2: key 'rig.mass_kg': value -3 is outside (0, inf)");
  EXPECT_FALSE(fs::exists(out / kHubCsv));
  const nlohmann::json j = nlohmann::json::parse(slurp(out / kRunJson));
  EXPECT_EQ(j.at("status"), "failed");
  fs::remove_all(out);
}

}  // namespace
}  // namespace bt::engine

namespace bt::engine {
namespace {

// The example files that `beamtire run` takes: those with a [scenario] section (other
// sub-commands, e.g. slip-sweep, have their own inputs in examples/ too).
bool is_run_scenario(const fs::path& p) {
  if (p.extension() != ".toml") return false;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("[scenario]", 0) == 0) return true;
  }
  return false;
}

// Every example scenario must load: all its keys known, typed and in range.
TEST(Examples, EveryExampleScenarioLoads) {
  const fs::path dir = fs::path(bt::test::source_dir()) / "examples";
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!is_run_scenario(entry.path())) continue;
    SCOPED_TRACE(entry.path().string());
    try {
      ScenarioDocument doc = ScenarioDocument::from_file(entry.path().string());
      SimulationOptions opt;
      opt.scenario_dir = dir.string();
      Simulation sim(doc, opt);
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
    ++n;
  }
  EXPECT_GE(n, 3);
}

}  // namespace
}  // namespace bt::engine

namespace bt::engine {
namespace {

// The state after N steps as raw numbers, for bit-for-bit comparison.
std::vector<double> trajectory(const fs::path& file, int threads, long max_steps) {
  ScenarioDocument doc = ScenarioDocument::from_file(file.string());
  SimulationOptions opt;
  opt.threads = threads;
  opt.scenario_dir = file.parent_path().string();
  Simulation sim(doc, opt);
  std::vector<double> out;
  for (long n = 0; n < max_steps && !sim.done(); ++n) {
    sim.step();
    const RimState& r = sim.rim();
    const TyreOutput& o = sim.tyre_output();
    for (double v : {r.p_W.x(), r.p_W.z(), r.v_W.z(), r.omega_radps, o.F_W.x(), o.F_W.y(),
                     o.F_W.z(), o.M_W.y(), o.M_H.z()}) {
      out.push_back(v);
    }
  }
  return out;
}

// Style habit from Box2D: a worker count must not change a single bit of the result.
TEST(Examples, OneAndTwoThreadsGiveBitIdenticalRuns) {
  const fs::path dir = fs::path(bt::test::source_dir()) / "examples";
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!is_run_scenario(entry.path())) continue;
    SCOPED_TRACE(entry.path().string());
    try {
      const std::vector<double> a = trajectory(entry.path(), 1, 300);
      const std::vector<double> b = trajectory(entry.path(), 2, 300);
      ASSERT_EQ(a.size(), b.size());
      EXPECT_TRUE(a == b) << "results differ between 1 and 2 threads";
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

}  // namespace
}  // namespace bt::engine

namespace bt::engine {
namespace {

// elements.csv: rows only every n steps inside the time window, through the tyre's own
// element rows (the beam tyre's first column is the step).
TEST(Run, ElementRowsFollowTheOutputWindow) {
  const fs::path out = temp_dir("elements");
  const RunResult r = run_text(R"(
[scenario]
duration_s = 0.03
[tyre]
model = "beam"
[output]
elements = true
elements_every_n_steps = 5
elements_contact_only = false
elements_t_start_s = 0.01
elements_t_end_s = 0.02
)",
                               out);
  ASSERT_EQ(r.exit_code, 0) << r.error;
  std::ifstream in(out / kElementsCsv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("step,", 0), 0u) << line;
  std::set<long> steps;
  long rows = 0;
  for (; std::getline(in, line); ++rows) steps.insert(std::stol(line.substr(0, line.find(','))));
  EXPECT_EQ(steps, (std::set<long>{10, 15, 20}));
  EXPECT_EQ(rows % 3, 0);
  EXPECT_GT(rows, 3);
  fs::remove_all(out);
}

}  // namespace
}  // namespace bt::engine

// [output] vtk keys: bad values are file:line:key errors (exit 2) before anything is
// written; a run that fails leaves run.pvd only as run.pvd.partial; a finished run
// lists what it wrote, with sizes, and run.json keeps the peaks the summary prints.
namespace bt::engine {
namespace output_keys {

namespace fs = std::filesystem;

// A short drop of a small beam tyre.
const char* kDrop = R"([scenario]
kind = "drop"
duration_s = 0.05
dt_s = 0.001
[rig]
mass_kg = 20.0
[rig.z]
motion = "free"
initial_m = 0.30
[tyre]
model = "beam"
n_circ = 60
n_lat = 4
[output]
)";

RunResult run_text(const std::string& output_keys, const fs::path& out, std::string* summary,
                   std::string* errors = nullptr) {
  ScenarioDocument doc = ScenarioDocument::from_string(kDrop + output_keys, "case.toml");
  RunOptions opt;
  opt.out_dir = out.string();
  opt.scenario_label = "case.toml";
  std::ostringstream o, e;
  RunResult r = run_scenario(doc, opt, o, e);
  if (summary) *summary = o.str();
  if (errors) *errors = e.str();
  return r;
}

TEST(OutputKeys, BadVtkKeysNameFileLineAndKey) {
  const fs::path out = temp_dir("bad");
  std::string s;
  RunResult r = run_text("vtk = \"yes\"\n", out, &s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.error.find("case.toml:15"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("output.vtk"), std::string::npos) << r.error;
  r = run_text("vtk = true\nvtk_every_n_steps = 0\n", out, &s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.error.find("case.toml:16"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("output.vtk_every_n_steps"), std::string::npos) << r.error;
  r = run_text("vtk_every_n_step = 5\n", out, &s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.error.find("case.toml:15: unknown key 'output.vtk_every_n_step'"), std::string::npos)
      << r.error;
  EXPECT_FALSE(fs::exists(out / "run.pvd"));
  EXPECT_FALSE(fs::exists(out / "vtk"));
  fs::remove_all(out);
}

TEST(OutputKeys, FailedRunLeavesNoCompletePvd) {
  const fs::path out = temp_dir("failed");
  // A complete run first: its run.pvd must not survive the failed run below.
  std::string s, e;
  ASSERT_EQ(run_text("vtk = true\n", out, &s).exit_code, 0);
  ASSERT_TRUE(fs::exists(out / "run.pvd"));
  // 3 t on a 60 x 4 tyre compresses the tread through the rim: the run stops.
  ScenarioDocument doc = ScenarioDocument::from_string(
      std::string(kDrop) + "vtk = true\nvtk_every_n_steps = 1\n", "case.toml");
  doc.apply_override("rig.mass_kg=3000");
  doc.apply_override("scenario.duration_s=0.4");
  RunOptions opt;
  opt.out_dir = out.string();
  std::ostringstream o, err;
  const RunResult r = run_scenario(doc, opt, o, err);
  EXPECT_EQ(r.exit_code, 1) << err.str();
  EXPECT_FALSE(fs::exists(out / "run.pvd"));
  ASSERT_TRUE(fs::exists(out / "run.pvd.partial"));
  std::ifstream in(out / "run.pvd.partial");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str().find("</VTKFile>"), std::string::npos) << "partial collection is closed";
  EXPECT_NE(text.str().find("tyre_000001.vtp"), std::string::npos);
  fs::remove_all(out);
}

// The number right after the first `prefix` in s that is followed by one.
std::optional<double> number_after(const std::string& s, const std::string& prefix) {
  for (auto at = s.find(prefix); at != std::string::npos; at = s.find(prefix, at + 1)) {
    std::istringstream in(s.substr(at + prefix.size()));
    double v = 0.0;
    if (in >> v) return v;
  }
  return std::nullopt;
}

// "<file> 12.3 kB" in the summary: the size in bytes.
std::optional<double> size_after(const std::string& s, const std::string& file) {
  const std::string prefix = file + " ";
  for (auto at = s.find(prefix); at != std::string::npos; at = s.find(prefix, at + 1)) {
    std::istringstream in(s.substr(at + prefix.size()));
    double v = 0.0;
    std::string unit;
    if (!(in >> v >> unit)) continue;
    if (!unit.empty() && unit.back() == ',') unit.pop_back();
    if (unit == "B") return v;
    if (unit == "kB") return v * 1e3;
    if (unit == "MB") return v * 1e6;
  }
  return std::nullopt;
}

TEST(OutputKeys, SummaryListsFilesWithSizesAndRunJsonKeepsItsPeaks) {
  const fs::path out = temp_dir("summary");
  std::string s;
  ASSERT_EQ(run_text("vtk = true\nvtk_every_n_steps = 10\nelements = true\n", out, &s).exit_code,
            0);
  // Every file named with its size as on disk (3 significant digits).
  for (const char* f : {"hub.csv", "elements.csv", "run.pvd", "scenario.toml", "run.json"}) {
    const auto size = size_after(s, f);
    ASSERT_TRUE(size) << f << " not in: " << s;
    const double bytes = static_cast<double>(fs::file_size(out / f));
    EXPECT_NEAR(*size, bytes, 0.006 * bytes) << f;
  }
  // vtk/: steps 0, 10, ..., 50 -> 6 tyre + 6 hub files + ground.vtp.
  EXPECT_NE(s.find("vtk/ (13 files)"), std::string::npos) << s;
  // Peaks: the summary's numbers are run.json's (4 significant digits printed).
  std::ifstream in(out / "run.json");
  std::stringstream j;
  j << in.rdbuf();
  const auto fz_summary = number_after(s, "peak forces: Fz ");
  ASSERT_TRUE(fz_summary) << s;
  const std::string js = j.str();
  const auto fz_json = number_after(js, "\"Fz_max_N\": ");
  ASSERT_TRUE(fz_json) << js;
  EXPECT_NEAR(*fz_json, *fz_summary, 5e-4 * *fz_summary);
  EXPECT_GT(*fz_summary, 100.0);
  EXPECT_NE(js.find("\"output_bytes\""), std::string::npos);
  fs::remove_all(out);
}

}  // namespace output_keys
}  // namespace bt::engine
