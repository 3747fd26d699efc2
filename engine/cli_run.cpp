// `beamtire run [SCENARIO.toml] [--out DIR] [--set section.key=value ...] [--threads N]`.
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "engine/cli_commands.h"
#include "engine/default_scenario.h"
#include "engine/interrupt.h"
#include "engine/run.h"
#include "engine/scenario_reader.h"
#include "engine/simulation.h"
#include "engine/tree_format.h"

namespace bt::engine {
namespace {

struct RunArgs {
  std::string scenario;
  std::string out_dir;
  std::vector<std::string> sets;
  int threads = 0;
  bool no_progress = false;
  bool print_scenario = false;
  double max_memory_gb = 0.0;
};

int run_command(const RunArgs& a) {
  RunOptions opt;
  opt.out_dir = a.out_dir;
  opt.threads = a.threads;
  opt.max_memory_gb = a.max_memory_gb;
  opt.progress = !a.no_progress && isatty(fileno(stderr)) == 1;
  try {
    ScenarioDocument doc = [&]() {
      if (a.scenario.empty()) {
        opt.scenario_label = "built-in default, " + default_scenario_name();
        return ScenarioDocument::from_string(default_scenario_text(),
                                             "<built-in " + default_scenario_name() + ">");
      }
      opt.scenario_label = a.scenario;
      opt.scenario_dir = std::filesystem::path(a.scenario).parent_path().string();
      return ScenarioDocument::from_file(a.scenario);
    }();
    for (const std::string& s : a.sets) doc.apply_override(s);
    if (a.print_scenario) {
      // Validate everything as a run would, then show what it would use.
      // Sizes are checked against the memory budget before any model is built.
      SimulationOptions so;
      so.scenario_dir = opt.scenario_dir;
      so.max_memory_gb = opt.max_memory_gb;
      const Simulation sim(doc, so);
      write_toml(std::cout, doc.resolved());
      return 0;
    }
    install_interrupt_handler();
    return run_scenario(doc, opt, std::cout, std::cerr).exit_code;
  } catch (const std::exception& e) {
    // Syntax errors, a missing file, a malformed --set (and, with --print-scenario, any
    // input error).
    std::cerr << "beamtire: error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

CLI::App* register_run_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand(
      "run",
      "Run a scenario (the built-in default, " + default_scenario_name() +
          ", if none given).\n"
          "Writes OUT/hub.csv, OUT/run.json and OUT/scenario.toml (the resolved scenario);\n"
          "with [output] elements = true OUT/elements.csv, with vtk = true OUT/run.pvd and\n"
          "OUT/vtk/ (ParaView). Plots: beamtire plot OUT.\n"
          "Exit status: 0 done, 1 the run failed (non-finite state, Newton failure), 2 bad input,\n"
          "130 interrupted (Ctrl-C: outputs left as .partial, run.json status \"interrupted\").");
  run->add_option("scenario", args->scenario, "Scenario file (TOML)");
  run->add_option("--out,-o", args->out_dir, "Output directory (default: [output] dir)");
  run->add_option("--set,-s", args->sets,
                  "Override a scenario key, e.g. --set rig.mass_kg=30 (repeatable)")
      ->allow_extra_args(false)
      ->take_all();
  run->add_option("--threads,-j", args->threads, "OpenMP worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  run->add_option("--max-memory-gb", args->max_memory_gb,
                  "Memory limit (GiB) for the sizes the scenario asks for (default: [scenario] "
                  "max_memory_gb, else the machine's physical memory)")
      ->check(CLI::PositiveNumber);
  run->add_flag("--no-progress", args->no_progress, "No progress bar even on a terminal");
  run->add_flag("--print-scenario", args->print_scenario,
                "Print the resolved scenario (every key, defaults included) as TOML and exit "
                "without running");
  run->callback([args, &exit_code]() { exit_code = run_command(*args); });
  return run;
}

}  // namespace bt::engine
