// [output] vtk keys: bad values are file:line:key errors (exit 2) before anything is
// written; a run that fails leaves run.pvd only as run.pvd.partial; a finished run
// lists what it wrote, with sizes, and run.json keeps the peaks the summary prints.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "engine/run.h"
#include "engine/scenario_reader.h"

namespace bt::engine {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("bt_output_keys_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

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

}  // namespace
}  // namespace bt::engine
