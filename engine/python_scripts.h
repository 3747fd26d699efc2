// The engine's Python helpers (scripts/*.py: plots and reports, python3-matplotlib):
// which interpreter runs them, where they are, and how they are started (no shell).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace bt::engine {

// $BEAMTIRE_PYTHON, else the python3 CMake found at configure time (Debian's /usr/bin
// first: a pyenv or venv python3 earlier on PATH usually lacks python3-matplotlib).
std::string python_interpreter();

// $BEAMTIRE_SCRIPTS_DIR, else the source tree's scripts/.
std::filesystem::path scripts_dir();

// Runs args[0] with args (searched on PATH, no shell) and waits. Returns its exit
// status, or -1 with `why` set if it could not run or was killed. quiet: its standard
// output goes to /dev/null.
int run_program(const std::vector<std::string>& args, std::string& why, bool quiet = false);

}  // namespace bt::engine
