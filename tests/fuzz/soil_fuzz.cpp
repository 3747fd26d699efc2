// The [soil] section of a scenario (presets, Bekker-Wong and Janosi parameters, the
// surface grid file): the input is the body of [soil], put into examples/soil_drop.toml
// in place of its own, and the simulation built without stepping.
#include <exception>
#include <fstream>
#include <sstream>

#include "engine/scenario_reader.h"
#include "engine/simulation.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

// examples/soil_drop.toml without its [soil] table.
std::string base_without_soil() {
  std::ifstream in(bt::fuzz::examples_dir() + "/soil_drop.toml");
  std::string out, line;
  bool in_soil = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '[') in_soil = line.rfind("[soil", 0) == 0;
    if (!in_soil) out += line + "\n";
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > bt::fuzz::kMaxInputBytes) return -1;
  static const std::string base = base_without_soil();
  try {
    bt::engine::ScenarioDocument doc = bt::engine::ScenarioDocument::from_string(
        base + "\n[soil]\n" + bt::fuzz::as_text(data, size), "fuzz_soil.toml");
    bt::engine::SimulationOptions opt;
    opt.threads = 1;
    opt.check_only = true;
    opt.scenario_dir = bt::fuzz::examples_dir();
    const bt::engine::Simulation sim(doc, opt);
  } catch (const std::exception&) {
  }
  return 0;
}
