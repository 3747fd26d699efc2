// The `beamtire` program end to end: a spring scenario into a temporary directory, the
// built-in default, a bad scenario (non-zero exit, no hub.csv), and the help texts.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/test_support.h"

namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  return bt::test::temp_dir("bt_cli_test_", name);
}

using bt::test::slurp;

// Runs the program with arguments; returns the exit status, with stdout and stderr.
int run(const std::string& args, const fs::path& dir, std::string* out = nullptr,
        std::string* err = nullptr) {
  const bt::test::CliResult r = bt::test::run_beamtire(args, dir);
  if (out != nullptr) *out = r.out;
  if (err != nullptr) *err = r.err;
  return r.status;
}

using bt::test::source_path;

TEST(Cli, RunsSpringScenarioIntoOutputDirectory) {
  const fs::path d = temp_dir("spring");
  std::string out, err;
  const int rc = run("run " + source_path("examples/spring_drop.toml") + " --out " +
                         (d / "out").string() + " --set scenario.duration_s=0.2 --threads 1",
                     d, &out, &err);
  ASSERT_EQ(rc, 0) << err;
  EXPECT_TRUE(fs::exists(d / "out" / "hub.csv"));
  EXPECT_TRUE(fs::exists(d / "out" / "run.json"));
  EXPECT_TRUE(fs::exists(d / "out" / "scenario.toml"));
  // The summary: simulated time, steps, wall time, real-time factor, peak forces.
  for (const char* word :
       {"simulated 0.2 s", "200 steps", "wall time", "real-time factor", "peak forces: Fz"}) {
    EXPECT_NE(out.find(word), std::string::npos) << word << "\n" << out;
  }
  // stderr is not a terminal here: no progress bar.
  EXPECT_EQ(err, "");
  // hub.csv: header and 201 rows.
  std::ifstream hub(d / "out" / "hub.csv");
  int lines = 0;
  for (std::string l; std::getline(hub, l);) ++lines;
  EXPECT_EQ(lines, 202);
  fs::remove_all(d);
}

TEST(Cli, BadScenarioExitsNonZeroAndWritesNoHubCsv) {
  const fs::path d = temp_dir("bad");
  std::ofstream(d / "bad.toml") << "[scenario]\nkind = \"drop\"\n[rig]\nmas_kg = 3\n";
  std::string out, err;
  const int rc =
      run("run " + (d / "bad.toml").string() + " --out " + (d / "out").string(), d, &out, &err);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(err.find((d / "bad.toml").string() + ":4: unknown key 'rig.mas_kg'"), std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(d / "out" / "hub.csv"));
  // Missing file and malformed --set.
  EXPECT_EQ(run("run " + (d / "none.toml").string(), d, &out, &err), 2);
  EXPECT_NE(err.find("cannot open scenario file"), std::string::npos) << err;
  EXPECT_EQ(run("run --set nodot=1 --out " + (d / "out").string(), d, &out, &err), 2);
  EXPECT_NE(err.find("key must be section.key"), std::string::npos) << err;
  // A slip-sweep file given to `run` names the command that runs it.
  EXPECT_EQ(run("run " + source_path("examples/slip_sweep.toml") + " --out " + (d / "out").string(),
                d, &out, &err),
            2);
  EXPECT_NE(err.find("beamtire slip-sweep FILE"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d / "out" / "hub.csv"));
  fs::remove_all(d);
}

bool non_empty(const fs::path& p) {
  std::error_code ec;
  return fs::file_size(p, ec) > 0 && !ec;
}

// Ctrl-C of a long run: a message on stderr, exit status 130, run.json with status
// "interrupted", and the streamed hub.csv left as hub.csv.partial (never renamed to
// look complete), holding the rows written up to the interrupt.
TEST(Cli, InterruptedRunSaysSoAndRecordsIt) {
  const fs::path d = temp_dir("sigint");
  const fs::path out = d / "out";
  // 1e8 steps of the spring drop: far longer than the polls below would wait.
  const bt::test::Interrupted r = bt::test::interrupt_beamtire(
      {"run", source_path("examples/spring_drop.toml"), "--out", out.string(), "--threads", "1",
       "--set", "scenario.duration_s=100000", "--set", "output.every_n_steps=10"},
      d / "log.txt", [&]() { return non_empty(out / "hub.csv.partial"); });
  ASSERT_TRUE(r.ready) << r.log;
  ASSERT_TRUE(r.ended) << "did not end after SIGINT\n" << r.log;
  EXPECT_EQ(r.status, 130) << r.log;
  EXPECT_NE(r.log.find("beamtire: interrupted at t = "), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("hub.csv.partial"), std::string::npos) << r.log;
  const std::string json = slurp(out / "run.json");
  EXPECT_NE(json.find("\"status\": \"interrupted\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"exit_code\": 130"), std::string::npos) << json;
  EXPECT_FALSE(fs::exists(out / "hub.csv"));
  EXPECT_FALSE(fs::exists(out / "scenario.toml"));
  // The partial file is whole rows of the header's columns, from t = 0 on.
  std::ifstream hub(out / "hub.csv.partial");
  std::string header, first;
  ASSERT_TRUE(std::getline(hub, header));
  ASSERT_TRUE(std::getline(hub, first));
  EXPECT_EQ(header.rfind("step,t_s,", 0), 0u) << header;
  EXPECT_EQ(first.rfind("0,0,", 0), 0u) << first;
  fs::remove_all(d);
}

TEST(Cli, BuiltInDefaultIsTheExampleFile) {
  const fs::path d = temp_dir("default");
  const std::string fast = " --set scenario.duration_s=0.01";
  std::string out, err;
  ASSERT_EQ(run("run --out " + (d / "a").string() + fast, d, &out, &err), 0) << err;
  EXPECT_NE(out.find("built-in default"), std::string::npos) << out;
  // The same scenario given as a file resolves identically.
  const std::string example = fs::exists(source_path("examples/drop.toml"))
                                  ? "examples/drop.toml"
                                  : "examples/spring_drop.toml";
  ASSERT_EQ(
      run("run " + source_path(example) + " --out " + (d / "b").string() + fast, d, &out, &err), 0)
      << err;
  EXPECT_EQ(slurp(d / "a" / "scenario.toml"), slurp(d / "b" / "scenario.toml"));
  fs::remove_all(d);
}

TEST(Cli, HelpAndVersion) {
  const fs::path d = temp_dir("help");
  std::string out, err;
  EXPECT_EQ(run("--help", d, &out, &err), 0);
  EXPECT_NE(out.find("run"), std::string::npos);
  EXPECT_EQ(run("run --help", d, &out, &err), 0);
  for (const char* opt : {"--out", "--set", "--threads"}) {
    EXPECT_NE(out.find(opt), std::string::npos) << opt;
  }
  EXPECT_EQ(run("--version", d, &out, &err), 0);
  EXPECT_NE(out.find(BT_VERSION), std::string::npos);
  fs::remove_all(d);
}

}  // namespace
