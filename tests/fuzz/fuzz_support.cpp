#include "tests/fuzz/fuzz_support.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <streambuf>

#include "engine/cli_commands.h"

namespace bt::fuzz {
namespace {

namespace fs = std::filesystem;

class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return c == EOF ? 0 : c; }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

void remove_scratch() {
  std::error_code ec;
  fs::remove_all(scratch_dir(), ec);
}

}  // namespace

std::string examples_dir() {
  return std::string(BT_SOURCE_DIR) + "/examples";
}

std::string scratch_dir() {
  // Never destroyed: the exit handler that removes the folder runs after the static
  // objects are gone.
  static const std::string* dir = [] {
    const fs::path d = fs::temp_directory_path() / ("bt_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d);
    auto* name = new std::string(d.string());
    std::atexit(remove_scratch);
    return name;
  }();
  return *dir;
}

std::string write_scratch(const std::string& name, const std::string& bytes) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  return path;
}

void silence_console() {
  static NullBuffer null;
  std::cout.rdbuf(&null);
  std::cerr.rdbuf(&null);
}

int run_program(const std::vector<std::string>& args) {
  // As engine/main.cpp assembles the program.
  CLI::App app{"beamtire"};
  app.require_subcommand(1);
  int exit_code = 0;
  engine::register_run_command(app, exit_code);
  engine::register_mf_commands(app, exit_code);
  engine::register_slip_sweep_command(app, exit_code);
  engine::register_sweep_command(app, exit_code);
  engine::register_plot_command(app, exit_code);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception&) {
    return 1;
  }
  return exit_code;
}

}  // namespace bt::fuzz
