// Whole runs with outputs: the resolved scenario survives a round trip through run.json
// and through the resolved TOML beside it; a failed run leaves no complete-looking
// file; hub.csv has the promised columns and rows.
#include "engine/run.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "engine/outputs.h"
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
  const char* env = std::getenv("BT_SOURCE_DIR");
  const fs::path file = fs::path(env != nullptr ? env : BT_SOURCE_DIR) / "examples" / "pull.toml";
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

TEST(Run, BadInputExitsWithTwoAndWritesOnlyAFailedRunJson) {
  const fs::path out = temp_dir("badinput");
  const RunResult r = run_text("[rig]\nmass_kg = -3\n", out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.error, "run_test.toml:2: key 'rig.mass_kg': value -3 is outside (0, inf]");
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
  const char* env = std::getenv("BT_SOURCE_DIR");
  const fs::path dir = fs::path(env != nullptr ? env : BT_SOURCE_DIR) / "examples";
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
  const char* env = std::getenv("BT_SOURCE_DIR");
  const fs::path dir = fs::path(env != nullptr ? env : BT_SOURCE_DIR) / "examples";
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
