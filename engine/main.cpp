// The `beamtire` program: assembles the sub-commands and maps failures to exit codes.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "engine/cli_commands.h"

int main(int argc, char** argv) {
  CLI::App app{"beamtire " BT_VERSION
               " - tyre simulation on rigid and deformable ground (beam tyre, Magic Formula)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(BT_VERSION));
  int exit_code = 0;
  bt::engine::register_run_command(app, exit_code);
  bt::engine::register_mf_commands(app, exit_code);
  bt::engine::register_slip_sweep_command(app, exit_code);
  bt::engine::register_sweep_command(app, exit_code);
  bt::engine::register_plot_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "beamtire: error: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}
