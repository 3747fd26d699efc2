// A whole run with outputs: builds the Simulation from a scenario document, steps it to
// the end, streams OUT/hub.csv (and OUT/elements.csv), and writes OUT/run.json and the
// resolved scenario OUT/scenario.toml. Used by `beamtire run` and by the tests.
#pragma once

#include <iosfwd>
#include <string>

#include "engine/scenario_reader.h"

namespace bt::engine {

struct RunOptions {
  std::string out_dir;         // "" → [output] dir
  std::string scenario_label;  // the file name, or "built-in default (...)"
  std::string scenario_dir;    // for relative paths inside the scenario
  int threads = 0;             // 0: the OpenMP default
  bool progress = false;       // progress bar on stderr
  double max_memory_gb = 0.0;  // (GiB) --max-memory-gb; 0: [scenario] max_memory_gb or physical
  int memory_share = 1;        // the limit divided among this many runs at once
};

struct RunPeaks {
  double Fz_max_N = 0.0;       // largest vertical load F_z (TYDEX W)
  double Fx_absmax_N = 0.0;    // largest |F_x|
  double Fy_absmax_N = 0.0;    // largest |F_y|
  double Mz_absmax_Nm = 0.0;   // largest |M_z|
  double sinkage_max_m = 0.0;  // largest mean sinkage on soil
};

struct RunResult {
  int exit_code = 0;  // 0 ok, 1 the run failed, 2 bad input, 130 interrupted (Ctrl-C)
  std::string error;  // empty when ok
  std::string out_dir;
  long steps = 0;
  double simulated_s = 0.0;
  double wall_s = 0.0;
  RunPeaks peaks;
};

// Never throws for bad input or a failed run: the result says what happened, and the
// summary (or the error) is printed on `out` / `err`.
RunResult run_scenario(ScenarioDocument& doc, const RunOptions& opt, std::ostream& out,
                       std::ostream& err);

// The output file names inside OUT.
inline constexpr const char* kHubCsv = "hub.csv";
inline constexpr const char* kElementsCsv = "elements.csv";
inline constexpr const char* kRunJson = "run.json";
inline constexpr const char* kResolvedToml = "scenario.toml";
inline constexpr const char* kSoilFinalAsc = "soil_final.asc";  // on soil only
inline constexpr const char* kSoilFinalTif = "soil_final.tif";  // on soil only

}  // namespace bt::engine
