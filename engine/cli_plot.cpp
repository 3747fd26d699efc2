// `beamtire plot OUT [--out DIR]`: the standard plots of an output as PNG files, drawn
// by scripts/plot_results.py (matplotlib); a sweep folder (OUT/sweep.csv) is handed to
// scripts/plot_sweep.py (interpreter and folder: engine/python_scripts.h).
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "engine/cli_commands.h"
#include "engine/python_scripts.h"

namespace bt::engine {
namespace {

namespace fs = std::filesystem;

struct PlotArgs {
  std::string in;
  std::string out_dir;
};

int plot_command(const PlotArgs& a) {
  std::error_code ec;
  if (!fs::exists(a.in, ec)) {
    std::cerr << "beamtire: error: plot: " << a.in << ": no such file or folder\n";
    return 2;
  }
  const fs::path scripts = scripts_dir();
  const bool sweep = fs::is_directory(a.in, ec) && fs::exists(fs::path(a.in) / "sweep.csv", ec);
  const fs::path script = scripts / (sweep ? "plot_sweep.py" : "plot_results.py");
  if (!fs::exists(script, ec)) {
    std::cerr << "beamtire: error: plot: " << script.string() << " not found"
              << (sweep ? " (it draws a sweep folder: " + a.in + "/sweep.csv)" : std::string())
              << "; set BEAMTIRE_SCRIPTS_DIR to the folder holding it\n";
    return 2;
  }
  std::vector<std::string> args = {python_interpreter(), script.string(), a.in};
  if (!a.out_dir.empty()) {
    args.push_back("--out");
    args.push_back(a.out_dir);
  }
  std::string why;
  const int rc = run_program(args, why);
  if (rc < 0) {
    std::cerr << "beamtire: error: plot: cannot run " << args[0] << " " << args[1] << ": " << why
              << " (install python3 and python3-matplotlib, or set BEAMTIRE_PYTHON)\n";
    return 1;
  }
  return rc == 0 ? 0 : rc == 2 ? 2 : 1;
}

constexpr const char* kPlotHelp =
    "PNG plots of an output (python3-matplotlib): for a run folder time_history.png\n"
    "(the hub.csv loads and motion that vary, against time), contact_pressure.png\n"
    "(elements.csv: footprint and pressure along the track at a rolling step of large\n"
    "load), on soil sinkage.png and rut_profile.png; slip_sweep.png for a slip-sweep\n"
    "folder; mf_curves.png for an mf-curves CSV; a sweep folder (sweep.csv) goes to\n"
    "scripts/plot_sweep.py. Exit status: 0 done, 1 Python failed, 2 nothing to plot.";

}  // namespace

void register_plot_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand("plot", kPlotHelp);
  cmd->add_option("out", args->in, "Output folder (run, slip sweep, sweep) or mf-curves CSV")
      ->required();
  cmd->add_option("--out,-o", args->out_dir, "Folder for the PNGs (default: the output folder)");
  cmd->callback([args, &exit_code]() { exit_code = plot_command(*args); });
}

}  // namespace bt::engine
