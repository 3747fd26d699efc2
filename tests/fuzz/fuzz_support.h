// Shared by the libFuzzer targets in this folder: the input as text, a scratch folder
// for parsers that read files by path, the examples folder, and the `beamtire` program
// run in process (the program's own command registration, so a target that drives a
// command goes through exactly the code a user's call does).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace bt::fuzz {

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// The repository's examples/ folder (scenario files name their meshes, grids and
// property files relative to it).
std::string examples_dir();

// A folder of this process's own, removed at exit.
std::string scratch_dir();
// Writes bytes to scratch_dir()/name; returns the path.
std::string write_scratch(const std::string& name, const std::string& bytes);

// `beamtire ARGS...` in process; returns its exit status. Its console output is
// discarded (every rejected input prints an error).
int run_program(const std::vector<std::string>& args);

// Discards std::cout and std::cerr from now on (error messages of rejected inputs).
void silence_console();

// Inputs larger than this are skipped: the parsers are linear, and large inputs only
// slow the search down (the timeouts of the fuzz runs stay meaningful).
inline constexpr std::size_t kMaxInputBytes = 64 * 1024;

}  // namespace bt::fuzz
