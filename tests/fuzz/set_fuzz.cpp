// `beamtire run examples/pull.toml --set A --set B ...`: each input line is one --set
// value, applied to the example and the simulation built without stepping.
#include <exception>
#include <sstream>

#include "engine/scenario_reader.h"
#include "engine/simulation.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > bt::fuzz::kMaxInputBytes) return -1;
  static const bt::engine::ScenarioDocument base =
      bt::engine::ScenarioDocument::from_file(bt::fuzz::examples_dir() + "/pull.toml");
  try {
    bt::engine::ScenarioDocument doc = base;
    std::istringstream in(bt::fuzz::as_text(data, size));
    for (std::string line; std::getline(in, line);) doc.apply_override(line);
    bt::engine::SimulationOptions opt;
    opt.threads = 1;
    opt.check_only = true;
    opt.scenario_dir = bt::fuzz::examples_dir();
    const bt::engine::Simulation sim(doc, opt);
  } catch (const std::exception&) {
  }
  return 0;
}
