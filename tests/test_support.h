// Small helpers the test files share: the source tree, scratch folders, whole files,
// and running the `beamtire` program. The program's path is BT_BEAMTIRE_EXE, defined for
// the test executables that run it (bt_add_test(... RUNS_PROGRAM) in tests/CMakeLists.txt).
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace bt::test {

// The source tree ($BT_SOURCE_DIR, set by CTest, else the configure-time path).
inline std::string source_dir() {
  const char* s = std::getenv("BT_SOURCE_DIR");
  return s != nullptr ? s : BT_SOURCE_DIR;
}

// A file of the source tree by its path relative to the top, e.g. "examples/pull.toml".
inline std::string source_path(const std::string& rel) {
  return (std::filesystem::path(source_dir()) / rel).string();
}

// A scratch path temp/<stem>_<pid><extension> (not created): this process's own, so
// test commands run side by side never write into each other's outputs.
inline std::filesystem::path scratch_path(const std::string& name) {
  const std::filesystem::path n(name);
  return std::filesystem::temp_directory_path() /
         (n.stem().string() + "_" + std::to_string(getpid()) + n.extension().string());
}

// A fresh scratch folder temp/<prefix><pid>_<name> (emptied; created when `create`).
inline std::filesystem::path temp_dir(const std::string& prefix, const std::string& name,
                                      bool create = true) {
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / (prefix + std::to_string(getpid()) + "_" + name);
  fs::remove_all(d);
  if (create) fs::create_directories(d);
  return d;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CliResult {
  int status = 0;   // exit status, -1 when killed
  std::string err;  // what it wrote on stderr
  std::string out;  // what it wrote on stdout (run_beamtire only)
};

// Runs `exe args` through the shell (args may redirect stdout), capturing stderr.
inline CliResult run_cli(const std::string& exe, const std::string& args) {
  namespace fs = std::filesystem;
  const fs::path err = fs::temp_directory_path() / ("bt_cli_err_" + std::to_string(getpid()));
  const std::string cmd = exe + " " + args + " 2>" + err.string();
  const int rc = std::system(cmd.c_str());
  CliResult r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.err = slurp(err);
  fs::remove(err);
  return r;
}

#ifdef BT_BEAMTIRE_EXE
inline std::string beamtire_exe() {
  return BT_BEAMTIRE_EXE;
}

// Runs `prefix beamtire args` (prefix: e.g. an environment assignment), capturing stdout
// and stderr through files in `scratch`.
inline CliResult run_beamtire(const std::string& args, const std::filesystem::path& scratch,
                              const std::string& prefix = "") {
  const std::filesystem::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const std::string cmd =
      prefix + beamtire_exe() + " " + args + " >" + out.string() + " 2>" + err.string();
  const int rc = std::system(cmd.c_str());
  CliResult r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// Ctrl-C tests: the program started as a child (stdout and stderr into `log`), then
// interrupted once `ready` holds. Polls a bounded number of times (no clock read).
struct Interrupted {
  bool ready = false;  // `ready` held before the polls ran out (SIGINT was sent)
  bool ended = false;  // the child ended after SIGINT (else it was killed)
  int status = -1;     // exit status, -1 when not exited normally
  std::string log;     // its stdout and stderr
};

template <class Ready>
Interrupted interrupt_beamtire(const std::vector<std::string>& args,
                               const std::filesystem::path& log, Ready ready) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    std::vector<char*> argv;
    const std::string exe = beamtire_exe();
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  Interrupted r;
  int status = 0;
  bool reaped = false;
  for (int k = 0; k < 12000 && !r.ready && !reaped; ++k) {
    reaped = waitpid(pid, &status, WNOHANG) == pid;  // ended on its own: not ready
    r.ready = !reaped && ready();
    if (!r.ready && !reaped) usleep(5000);
  }
  if (r.ready) {
    kill(pid, SIGINT);
    for (int k = 0; k < 12000 && !reaped; ++k) {
      reaped = waitpid(pid, &status, WNOHANG) == pid;
      if (!reaped) usleep(5000);
    }
    r.ended = reaped;
  }
  if (!reaped) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  r.status = r.ended && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.log = slurp(log);
  return r;
}
#endif

}  // namespace bt::test
