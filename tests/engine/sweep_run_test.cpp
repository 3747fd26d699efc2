// `beamtire sweep` end to end through the program: a 3 x 3 sweep gives the same results
// with --jobs 1, --jobs 2 and mpirun -n 2, each case equal to the single run with the same
// --set; a case whose time step makes Newton fail is recorded while the others complete;
// --resume re-runs exactly the deleted cases; bad sweep files are file:line:key errors
// and nothing runs.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "engine/sweep_case.h"

#include "tests/test_support.h"

namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  return bt::test::temp_dir("bt_sweep_test_", name);
}

using bt::test::slurp;

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

using bt::test::source_path;

// Runs `prefix beamtire args`; returns the exit status, with stderr.
int run(const std::string& args, const fs::path& dir, std::string* err = nullptr,
        const std::string& prefix = "") {
  const bt::test::CliResult r = bt::test::run_beamtire(args, dir, prefix);
  if (err != nullptr) *err = r.err;
  return r.status;
}

// One CSV record with RFC 4180 quoting ("a, b" and "" inside quotes).
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// sweep.csv as header -> column of values, rows in file order.
struct Table {
  std::vector<std::string> head;
  std::vector<std::vector<std::string>> rows;
  std::string at(std::size_t row, const std::string& col) const {
    for (std::size_t k = 0; k < head.size(); ++k) {
      if (head[k] == col) return rows.at(row).at(k);
    }
    ADD_FAILURE() << "no column " << col;
    return {};
  }
  // The rows without the columns that differ between equal sweeps (wall time, worker).
  std::vector<std::string> results() const {
    std::vector<std::string> out;
    for (const auto& r : rows) {
      std::string line;
      for (std::size_t k = 0; k < head.size(); ++k) {
        if (head[k] == "wall_time_s" || head[k] == "worker") continue;
        line += r.at(k) + ",";
      }
      out.push_back(line);
    }
    return out;
  }
};

Table read_table(const fs::path& p) {
  std::ifstream in(p);
  Table t;
  std::string line;
  std::getline(in, line);
  t.head = split(line);
  while (std::getline(in, line)) {
    t.rows.push_back(split(line));
    EXPECT_EQ(t.rows.back().size(), t.head.size()) << line;
  }
  return t;
}

// A 3 x 3 sweep of the beam tyre pull (examples/pull.toml), shortened to 0.1 s.
fs::path pull_sweep(const fs::path& d, const std::string& mu_values = "[0.3, 0.4, 0.5]") {
  write(d / "sweep.toml", "[sweep]\nbase = \"" + source_path("examples/pull.toml") +
                              "\"\n"
                              "[[sweep.axis]]\nkey = \"rig.x.velocity_mps\"\n"
                              "values = [0.25, 0.5, 1.0]\n"
                              "[[sweep.axis]]\nkey = \"friction.mu\"\nvalues = " +
                              mu_values + "\n");
  return d / "sweep.toml";
}
const char* kShort = " --set scenario.duration_s=0.1";

std::set<std::string> workers(const Table& t) {
  std::set<std::string> w;
  for (std::size_t r = 0; r < t.rows.size(); ++r) w.insert(t.at(r, "worker"));
  return w;
}

TEST(Sweep, SameResultsWithOneTwoJobsAndMpiAndEqualToSingleRuns) {
  const fs::path d = temp_dir("3x3");
  const fs::path sweep = pull_sweep(d);
  std::string err;
  ASSERT_EQ(run("sweep " + sweep.string() + " --out " + (d / "j1").string() + " --jobs 1" + kShort,
                d, &err),
            0)
      << err;
  ASSERT_EQ(run("sweep " + sweep.string() + " --out " + (d / "j2").string() + " --jobs 2" + kShort,
                d, &err),
            0)
      << err;
  const Table j1 = read_table(d / "j1" / "sweep.csv");
  const Table j2 = read_table(d / "j2" / "sweep.csv");
  ASSERT_EQ(j1.rows.size(), 9u);
  EXPECT_EQ(j1.results(), j2.results());
  // Both workers of --jobs 2 ran cases (the parallel path ran).
  EXPECT_EQ(workers(j1), std::set<std::string>{"job 0"});
  EXPECT_EQ(workers(j2), (std::set<std::string>{"job 0", "job 1"}));

  // Columns: the index, the swept values (first axis slowest), status, results.
  const std::vector<std::string> v = {"0.25", "0.5", "1.0"}, mu = {"0.3", "0.4", "0.5"};
  for (std::size_t r = 0; r < 9; ++r) {
    EXPECT_EQ(j1.at(r, "case"), std::to_string(r));
    EXPECT_EQ(j1.at(r, "rig.x.velocity_mps"), v[r / 3]);
    EXPECT_EQ(j1.at(r, "friction.mu"), mu[r % 3]);
    EXPECT_EQ(j1.at(r, "status"), "completed");
    // Closed form: x prescribed at constant speed, z fixed at 0.295 m.
    EXPECT_NEAR(std::stod(j1.at(r, "x_final_m")), std::stod(v[r / 3]) * 0.1, 1e-12);
    EXPECT_DOUBLE_EQ(std::stod(j1.at(r, "z_final_m")), 0.295);
    // The kinematic law's force is bounded by mu F_z: the peak |F_x| scales with mu.
    EXPECT_LE(std::stod(j1.at(r, "Fx_absmax_N")),
              std::stod(mu[r % 3]) * std::stod(j1.at(r, "Fz_max_N")) * (1 + 1e-9));
    EXPECT_EQ(j1.at(r, "sinkage_mean_m"), "");  // rigid ground: no sinkage_m column
    EXPECT_GT(std::stod(j1.at(r, "evaluations_per_step")), 1.0);
  }

  // Each case equals the single run with the same --set values.
  for (int r = 0; r < 9; ++r) {
    const std::string out = (d / ("single" + std::to_string(r))).string();
    ASSERT_EQ(run("run " + source_path("examples/pull.toml") + " --out " + out + kShort +
                      " --set rig.x.velocity_mps=" + v[r / 3] + " --set friction.mu=" + mu[r % 3],
                  d, &err),
              0)
        << err;
    const std::string name = "case_000" + std::to_string(r);
    const std::string single = slurp(fs::path(out) / "hub.csv");
    EXPECT_FALSE(single.empty());
    EXPECT_EQ(slurp(d / "j1" / name / "hub.csv"), single) << name;
    EXPECT_EQ(slurp(d / "j2" / name / "hub.csv"), single) << name;
    // The final values in sweep.csv are those of hub.csv's last row.
    std::stringstream lines(single);
    std::string line, last;
    while (std::getline(lines, line)) last = line;
    const std::vector<std::string> cells = split(last);
    EXPECT_NEAR(std::stod(j1.at(static_cast<std::size_t>(r), "omega_final_radps")),
                std::stod(cells[9]), 1e-8 * (1 + std::abs(std::stod(cells[9]))));
  }

#ifdef BT_MPIEXEC
  // The MPI form: rank 0 hands out cases; both ranks run some.
  ASSERT_EQ(run("sweep " + sweep.string() + " --out " + (d / "mpi").string() + kShort, d, &err,
                std::string(BT_MPIEXEC) + " -n 2 --oversubscribe --allow-run-as-root "),
            0)
      << err;
  const Table mpi = read_table(d / "mpi" / "sweep.csv");
  EXPECT_EQ(j1.results(), mpi.results());
  std::set<std::string> ranks;
  for (const std::string& w : workers(mpi)) ranks.insert(w.substr(0, w.find(" on ")));
  EXPECT_EQ(ranks, (std::set<std::string>{"rank 0", "rank 1"}));
  for (int r = 0; r < 9; ++r) {
    const std::string name = "case_000" + std::to_string(r);
    EXPECT_EQ(slurp(d / "mpi" / name / "hub.csv"),
              slurp(d / ("single" + std::to_string(r)) / "hub.csv"))
        << name;
  }
#else
  GTEST_SKIP() << "built without MPI (BEAMTIRE_MPI=OFF): the mpirun part did not run";
#endif
}

TEST(Sweep, FailingCaseIsRecordedAndTheOthersComplete) {
  const fs::path d = temp_dir("fail");
  // dt = 0.1 s is far too long for the spring tyre's drop: Newton does not converge.
  write(d / "sweep.toml", "[sweep]\nbase = \"" + source_path("examples/spring_drop.toml") +
                              "\"\n[[sweep.axis]]\nkey = \"scenario.dt_s\"\n"
                              "values = [0.001, 0.1, 0.002]\n");
  std::string err;
  EXPECT_EQ(run("sweep " + (d / "sweep.toml").string() + " --out " + (d / "out").string() +
                    " --jobs 2 --set scenario.duration_s=0.2",
                d, &err),
            1)
      << err;
  const Table t = read_table(d / "out" / "sweep.csv");
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.at(0, "status"), "completed");
  EXPECT_EQ(t.at(1, "status"), "failed");
  EXPECT_EQ(t.at(2, "status"), "completed");
  EXPECT_NE(t.at(1, "message").find("Newton iterations did not converge"), std::string::npos)
      << t.at(1, "message");
  EXPECT_EQ(t.at(1, "Fz_final_N"), "");
  EXPECT_TRUE(fs::exists(d / "out" / "case_0000" / "hub.csv"));
  EXPECT_TRUE(fs::exists(d / "out" / "case_0001" / "run.json"));
  EXPECT_FALSE(fs::exists(d / "out" / "case_0001" / "hub.csv"));
  EXPECT_NE(err.find("case_0001 failed"), std::string::npos) << err;
}

TEST(Sweep, ResumeRerunsExactlyTheDeletedCases) {
  const fs::path d = temp_dir("resume");
  const fs::path sweep = pull_sweep(d);
  const std::string args = "sweep " + sweep.string() + " --out " + (d / "out").string() + kShort;
  std::string err;
  ASSERT_EQ(run(args + " --jobs 2", d, &err), 0) << err;
  const Table first = read_table(d / "out" / "sweep.csv");
  std::map<int, std::string> json;
  for (int i = 0; i < 9; ++i) {
    json[i] = slurp(d / "out" / ("case_000" + std::to_string(i)) / "run.json");
  }
  fs::remove_all(d / "out" / "case_0002");
  fs::remove_all(d / "out" / "case_0006");
  // Without --resume the folder is refused, not overwritten.
  EXPECT_EQ(run(args, d, &err), 2);
  EXPECT_NE(err.find("--resume"), std::string::npos) << err;

  ASSERT_EQ(run(args + " --resume --jobs 2", d, &err), 0) << err;
  const Table second = read_table(d / "out" / "sweep.csv");
  EXPECT_EQ(first.results(), second.results());
  for (std::size_t r = 0; r < 9; ++r) {
    const bool rerun = r == 2 || r == 6;
    EXPECT_EQ(second.at(r, "worker") == "earlier", !rerun) << r;
    if (!rerun) {
      EXPECT_EQ(slurp(d / "out" / ("case_000" + std::to_string(r)) / "run.json"),
                json[static_cast<int>(r)]);
    }
  }
  EXPECT_NE(err.find("2 cases to run"), std::string::npos) << err;

  // A changed sweep (a different duration) does not resume into the same folder.
  EXPECT_EQ(run("sweep " + sweep.string() + " --out " + (d / "out").string() +
                    " --resume --set scenario.duration_s=0.2",
                d, &err),
            2);
  EXPECT_NE(err.find("different scenario"), std::string::npos) << err;
  // The refusal names the key that differs and both values.
  EXPECT_NE(err.find("key 'scenario.duration_s' was 0.1, is now 0.2"), std::string::npos) << err;
}

// Ctrl-C of a sweep: the case running stops (its run.json says "interrupted"), no new
// case starts, stderr counts the complete cases and names --resume, exit status 130,
// and the rows so far are left as sweep.csv.partial (no sweep.csv posing as complete).
TEST(Sweep, InterruptedSweepCountsCompleteCasesAndNamesResume) {
  const fs::path d = temp_dir("sigint");
  // Case 0 is short, case 1 far longer than the polls below would wait, case 2 short.
  write(d / "sweep.toml", "[sweep]\nbase = \"" + source_path("examples/spring_drop.toml") +
                              "\"\n[[sweep.axis]]\nkey = \"scenario.duration_s\"\n"
                              "values = [0.1, 100000.0, 0.1]\n");
  const fs::path out = d / "out";
  const bt::test::Interrupted r = bt::test::interrupt_beamtire(
      {"sweep", (d / "sweep.toml").string(), "--out", out.string(), "--jobs", "1", "--threads", "1",
       "--set", "output.every_n_steps=10"},
      d / "log.txt", [&]() {
        std::error_code ec;
        return fs::file_size(out / "case_0001" / "hub.csv.partial", ec) > 0 && !ec;
      });
  ASSERT_TRUE(r.ready) << r.log;
  ASSERT_TRUE(r.ended) << "did not end after SIGINT\n" << r.log;
  EXPECT_EQ(r.status, 130) << r.log;
  EXPECT_NE(r.log.find("interrupted: 1 of 3 cases complete"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("--resume"), std::string::npos) << r.log;
  EXPECT_NE(slurp(out / "case_0000" / "run.json").find("\"status\": \"ok\""), std::string::npos);
  EXPECT_NE(slurp(out / "case_0001" / "run.json").find("\"status\": \"interrupted\""),
            std::string::npos);
  EXPECT_FALSE(fs::exists(out / "case_0002"));
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
  const Table t = read_table(out / "sweep.csv.partial");
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.at(0, "status"), "completed");
  EXPECT_NE(t.at(1, "message").find("interrupted at t = "), std::string::npos);
  EXPECT_EQ(t.at(2, "message"), "not run (interrupted)");
  // --resume keeps the complete case and would run the other two; a changed base is
  // refused naming the key (here the interrupted case is not complete, so case 0 is
  // the one compared).
  std::string err;
  EXPECT_EQ(run("sweep " + (d / "sweep.toml").string() + " --out " + out.string() +
                    " --resume --set output.every_n_steps=20",
                d, &err),
            2);
  EXPECT_NE(err.find("key 'output.every_n_steps' was 10, is now 20"), std::string::npos) << err;
}

struct BadCase {
  const char* name;
  std::string sweep;  // the [sweep] body after base
  std::string where;  // expected "file:line: key 'k'"
};

TEST(Sweep, BadSweepFilesAreFileLineKeyErrorsAndNothingRuns) {
  const fs::path d = temp_dir("bad");
  write(d / "cases.csv", "friction.mu,rig.x.velocity_mps\n0.3,0.5\n-1.0,0.5\n");
  write(d / "ragged.csv", "friction.mu\n0.3,0.5\n");
  const std::vector<BadCase> cases = {
      {"unknown", "[[sweep.axis]]\nkey = \"friction.muu\"\nvalues = [0.3]\n",
       "unknown.toml:5: key 'friction.muu'"},
      {"type", "[[sweep.axis]]\nkey = \"friction.mu\"\nvalues = [0.3,\n  \"high\"]\n",
       "type.toml:6: key 'friction.mu'"},
      {"empty", "[[sweep.axis]]\nkey = \"friction.mu\"\nvalues = []\n",
       "empty.toml:5: key 'sweep.axis[0].values'"},
      {"missing", "cases = \"nope.csv\"\n", "missing.toml:3: key 'sweep.cases'"},
      {"range", "cases = \"cases.csv\"\n", "cases.csv:3: key 'friction.mu'"},
      {"ragged", "cases = \"ragged.csv\"\n", "ragged.csv:2: 2 values for 1 columns"},
      {"notarray", "[[sweep.axis]]\nkey = \"friction.mu\"\nvalues = 0.3\n",
       "notarray.toml:5: key 'sweep.axis[0].values'"},
      {"extra", "spread = 2\n[[sweep.axis]]\nkey = \"friction.mu\"\nvalues = [0.3]\n",
       "extra.toml:3: unknown key 'sweep.spread'"},
  };
  for (const BadCase& c : cases) {
    const fs::path file = d / (std::string(c.name) + ".toml");
    write(file, "[sweep]\nbase = \"" + source_path("examples/pull.toml") + "\"\n" + c.sweep);
    const fs::path out = d / ("out_" + std::string(c.name));
    std::string err;
    EXPECT_EQ(run("sweep " + file.string() + " --out " + out.string(), d, &err), 2) << c.name;
    EXPECT_NE(err.find(c.where), std::string::npos) << c.name << ": " << err;
    EXPECT_FALSE(fs::exists(out)) << c.name << ": something ran";
  }
}

}  // namespace

namespace {

// A longitudinal-slip sweep as docs/sweeps.md writes it: spin rate prescribed at a fixed
// towing speed, omega = (1 + kappa) V / r, so the slip at the end is the kappa asked for.
TEST(Sweep, LongitudinalSlipSweepGivesThePrescribedSlip) {
  const fs::path d = temp_dir("kappa");
  const double v = 0.5, r = 0.295;  // examples/pull.toml: towing speed, loaded radius
  std::ostringstream csv;
  csv.precision(17);
  csv << "rig.phi.rate_radps\n";
  const std::vector<double> kappa = {-0.3, -0.1, 0.0, 0.1, 0.3};
  for (const double k : kappa) csv << (1 + k) * v / r << "\n";
  write(d / "kappa.csv", csv.str());
  write(d / "sweep.toml",
        "[sweep]\nbase = \"" + source_path("examples/pull.toml") + "\"\ncases = \"kappa.csv\"\n");
  std::string err;
  ASSERT_EQ(run("sweep " + (d / "sweep.toml").string() + " --out " + (d / "out").string() +
                    " --jobs 2 --set rig.phi.motion=rate --set scenario.duration_s=0.1",
                d, &err),
            0)
      << err;
  const Table t = read_table(d / "out" / "sweep.csv");
  ASSERT_EQ(t.rows.size(), kappa.size());
  for (std::size_t i = 0; i < kappa.size(); ++i) {
    EXPECT_NEAR(std::stod(t.at(i, "slip_final")), kappa[i], 1e-6) << i;
    // Braking slip gives a negative F_x, driving slip a positive one.
    const double fx = std::stod(t.at(i, "Fx_final_N"));
    if (kappa[i] != 0.0) {
      EXPECT_EQ(fx > 0, kappa[i] > 0) << i << ": Fx " << fx;
    }
  }
}

}  // namespace

#ifdef BT_MPIEXEC
namespace {

// The parent pid and command name of a process, from /proc/PID/stat.
bool proc_stat(pid_t pid, pid_t* ppid, std::string* comm) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return false;
  const auto open = line.find('('), close = line.rfind(')');
  if (open == std::string::npos || close == std::string::npos) return false;
  *comm = line.substr(open + 1, close - open - 1);
  std::stringstream rest(line.substr(close + 2));
  std::string state;
  rest >> state >> *ppid;
  return true;
}

// The `beamtire` processes started under `root` (the MPI ranks), at any depth.
std::vector<pid_t> beamtire_descendants(pid_t root) {
  std::map<pid_t, std::pair<pid_t, std::string>> procs;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    pid_t ppid = 0;
    std::string comm;
    if (proc_stat(std::stoi(name), &ppid, &comm)) procs[std::stoi(name)] = {ppid, comm};
  }
  std::vector<pid_t> out;
  for (const auto& [pid, info] : procs) {
    if (info.second != "beamtire") continue;
    for (pid_t p = info.first; p > 1 && procs.count(p) != 0; p = procs[p].first) {
      if (p == root) {
        out.push_back(pid);
        break;
      }
    }
  }
  return out;
}

int count_run_json(const fs::path& dir) {
  int n = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& e : fs::directory_iterator(dir)) n += fs::exists(e.path() / "run.json") ? 1 : 0;
  return n;
}

// A rank killed in the middle of an MPI sweep: Open MPI ends the job, every case folder
// with a run.json is a complete run, and --resume runs exactly the rest.
TEST(Sweep, MpiRankThatDiesLosesNoFinishedCase) {
  const fs::path d = temp_dir("dead_rank");
  // 24 cases, so that however fast the machine, the rank is killed long before the sweep
  // could end (the kill follows the second finished case within a few polls).
  constexpr std::size_t kCases = 24;
  const fs::path sweep = pull_sweep(d, "[0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65]");
  const fs::path out = d / "out";
  const pid_t mpirun = fork();
  ASSERT_GE(mpirun, 0);
  if (mpirun == 0) {
    const std::string log = (d / "mpirun.log").string();
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    execl(BT_MPIEXEC, BT_MPIEXEC, "-n", "2", "--oversubscribe", "--allow-run-as-root",
          bt::test::beamtire_exe().c_str(), "sweep", sweep.c_str(), "--out", out.c_str(), "--set",
          "scenario.duration_s=3.0", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for two finished cases, then kill one rank.
  std::vector<pid_t> ranks;
  for (int k = 0; k < 6000 && count_run_json(out) < 2; ++k) usleep(5000);
  ranks = beamtire_descendants(mpirun);
  ASSERT_FALSE(fs::exists(out / "sweep.csv")) << "the sweep ended before a rank was killed";
  ASSERT_EQ(ranks.size(), 2u);
  kill(std::max(ranks[0], ranks[1]), SIGKILL);
  int status = 0;
  for (int k = 0; k < 6000 && waitpid(mpirun, &status, WNOHANG) == 0; ++k) usleep(5000);
  if (waitpid(mpirun, &status, WNOHANG) == 0) {
    kill(mpirun, SIGKILL);
    waitpid(mpirun, &status, 0);
    FAIL() << "mpirun did not end after a rank died";
  }
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << slurp(d / "mpirun.log");
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
  // Every folder with a run.json is a whole run.
  std::set<std::string> finished;
  for (const auto& e : fs::directory_iterator(out)) {
    if (!fs::exists(e.path() / "run.json")) continue;
    finished.insert(e.path().filename().string());
    EXPECT_NE(slurp(e.path() / "run.json").find("\"status\": \"ok\""), std::string::npos);
    EXPECT_TRUE(fs::exists(e.path() / "hub.csv")) << e.path();
  }
  ASSERT_GE(finished.size(), 2u);
  ASSERT_LT(finished.size(), kCases);

  std::string err;
  ASSERT_EQ(run("sweep " + sweep.string() + " --out " + out.string() +
                    " --resume --jobs 2 --set scenario.duration_s=3.0",
                d, &err),
            0)
      << err;
  const Table t = read_table(out / "sweep.csv");
  ASSERT_EQ(t.rows.size(), kCases);
  for (std::size_t r = 0; r < kCases; ++r) {
    EXPECT_EQ(t.at(r, "status"), "completed");
    char name[16];
    std::snprintf(name, sizeof name, "case_%04zu", r);
    const bool kept = finished.count(name) != 0;
    EXPECT_EQ(t.at(r, "worker") == "earlier", kept) << r;
  }
}

// Ctrl-C reaching every rank (as a launcher that forwards SIGINT delivers it): rank 0
// hands out no further case, the running case stops, and rank 0 reports the complete
// cases and --resume with exit status 130.
TEST(Sweep, MpiSweepInterruptedOnEveryRank) {
  const fs::path d = temp_dir("mpi_sigint");
  // Four short cases and one far longer than the polls below would wait.
  write(d / "sweep.toml", "[sweep]\nbase = \"" + source_path("examples/spring_drop.toml") +
                              "\"\n[[sweep.axis]]\nkey = \"scenario.duration_s\"\n"
                              "values = [0.1, 100000.0, 0.1, 0.1, 0.1]\n");
  const fs::path out = d / "out";
  const fs::path log = d / "mpirun.log";
  const pid_t mpirun = fork();
  ASSERT_GE(mpirun, 0);
  if (mpirun == 0) {
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    execl(BT_MPIEXEC, BT_MPIEXEC, "-n", "2", "--oversubscribe", "--allow-run-as-root",
          bt::test::beamtire_exe().c_str(), "sweep", (d / "sweep.toml").c_str(), "--out",
          out.c_str(), "--threads", "1", "--set", "output.every_n_steps=10",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  auto running = [&]() {
    std::error_code ec;
    return fs::file_size(out / "case_0001" / "hub.csv.partial", ec) > 0 && !ec;
  };
  for (int k = 0; k < 12000 && !running(); ++k) usleep(5000);
  const std::vector<pid_t> ranks = beamtire_descendants(mpirun);
  const bool ready = running() && ranks.size() == 2;
  for (const pid_t r : ranks) kill(r, SIGINT);
  int status = 0;
  bool ended = false;
  for (int k = 0; k < 12000 && !ended; ++k) {
    ended = waitpid(mpirun, &status, WNOHANG) == mpirun;
    if (!ended) usleep(5000);
  }
  if (!ended) {
    kill(mpirun, SIGKILL);
    waitpid(mpirun, &status, 0);
  }
  const std::string text = slurp(log);
  ASSERT_TRUE(ready) << text;
  ASSERT_TRUE(ended) << "mpirun did not end after SIGINT\n" << text;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 130) << text;
  EXPECT_NE(text.find("beamtire sweep: interrupted: "), std::string::npos) << text;
  EXPECT_NE(text.find("--resume"), std::string::npos) << text;
  EXPECT_NE(slurp(out / "case_0001" / "run.json").find("\"status\": \"interrupted\""),
            std::string::npos);
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
  EXPECT_TRUE(fs::exists(out / "sweep.csv.partial"));
}

}  // namespace
#endif

namespace {

// The sinkage columns from a case folder written by hand: the mean of sinkage_m over the
// rows in contact on soil, and nothing on rigid ground.
TEST(SweepRow, SinkageIsTheMeanOverContactRowsOnSoilOnly) {
  const fs::path d = temp_dir("sinkage");
  write(d / "hub.csv",
        "step,t_s,contact,sinkage_m\n0,0,0,0\n1,0.1,1,0.010\n2,0.2,1,0.020\n3,0.3,0,0.5\n"
        "4,0.4,1,0.030\n");
  const std::string common =
      "\"status\": \"ok\", \"wall_time_s\": 0.5, \"steps\": 4, "
      "\"newton\": {\"tyre_evaluations\": 10}, "
      "\"final\": {\"x_m\": 1.5, \"Fz_N\": 3000.0}";
  write(d / "run.json", "{" + common + ", \"soil\": {\"final_sinkage_m\": 0.03}}");
  auto row = bt::engine::read_sweep_row(7, d.string());
  ASSERT_TRUE(row.has_value());
  EXPECT_TRUE(row->completed);
  const auto& cols = bt::engine::sweep_result_columns();
  auto col = [&](const std::string& name) {
    return row->results.at(
        static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin()));
  };
  ASSERT_TRUE(col("sinkage_mean_m").has_value());
  EXPECT_DOUBLE_EQ(*col("sinkage_mean_m"), (0.010 + 0.020 + 0.030) / 3.0);
  EXPECT_DOUBLE_EQ(*col("sinkage_final_m"), 0.030);
  EXPECT_DOUBLE_EQ(*col("evaluations_per_step"), 2.5);
  EXPECT_DOUBLE_EQ(*col("x_final_m"), 1.5);
  EXPECT_FALSE(col("Fx_final_N").has_value());  // absent from run.json: empty, not 0

  write(d / "run.json", "{" + common + "}");  // rigid ground: no soil table
  row = bt::engine::read_sweep_row(7, d.string());
  ASSERT_TRUE(row.has_value());
  EXPECT_FALSE(col("sinkage_mean_m").has_value());
  EXPECT_FALSE(col("sinkage_final_m").has_value());
}

}  // namespace
