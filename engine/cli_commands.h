// Each sub-command of the `beamtire` program registers itself here; main() only
// assembles them. One file per command family keeps them independent.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace bt::engine {

// `beamtire run [SCENARIO.toml] ...` (cli_run.cpp). Returns the sub-command so main can
// tell which one ran.
CLI::App* register_run_command(CLI::App& app, int& exit_code);
// `beamtire mf-eval` and `beamtire mf-curves` (cli_mf.cpp).
void register_mf_commands(CLI::App& app, int& exit_code);
// `beamtire mf-fit` (cli_mf_fit.cpp); registered by register_mf_commands.
void register_mf_fit_command(CLI::App& app, int& exit_code);
// `beamtire slip-sweep` (slip_sweep.cpp).
void register_slip_sweep_command(CLI::App& app, int& exit_code);
// `beamtire sweep` (cli_sweep.cpp).
void register_sweep_command(CLI::App& app, int& exit_code);
// `beamtire plot OUT [--out DIR]` (cli_plot.cpp).
void register_plot_command(CLI::App& app, int& exit_code);

}  // namespace bt::engine
