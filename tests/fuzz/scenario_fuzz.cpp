// Scenario TOML as `beamtire run FILE` reads it: parse, then build the whole simulation
// (every section read and validated, models built) without stepping, as
// `beamtire run --print-scenario` and `beamtire sweep` do before running.
#include <exception>

#include "engine/scenario_reader.h"
#include "engine/simulation.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > bt::fuzz::kMaxInputBytes) return -1;
  try {
    bt::engine::ScenarioDocument doc =
        bt::engine::ScenarioDocument::from_string(bt::fuzz::as_text(data, size), "fuzz.toml");
    bt::engine::SimulationOptions opt;
    opt.threads = 1;
    opt.check_only = true;
    opt.scenario_dir = bt::fuzz::examples_dir();
    const bt::engine::Simulation sim(doc, opt);
  } catch (const std::exception&) {
    // Rejected with a message: what the program reports as exit 2.
  }
  return 0;
}
