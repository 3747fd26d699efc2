// The sweep file of `beamtire sweep`: a base scenario and the cases to run from it,
// either the product of axes or the rows of a cases table.
//
//   [sweep]
//   base = "pull.toml"            # relative to the sweep file
//   [[sweep.axis]]                # first axis varies slowest (nested loops in order)
//   key = "rig.x.velocity_mps"
//   values = [0.25, 0.5, 1.0]
//   [[sweep.axis]]
//   key = "friction.mu"
//   values = [0.3, 0.4, 0.5]
//   # or instead of the axes: cases = "cases.csv"  (relative to the sweep file)
//
// cases.csv: a header of dotted keys, then one row per case; each cell is the text a
// `--set key=value` would carry (numbers, true/false, bare or quoted strings, arrays in
// CSV quotes). Blank lines and lines starting with '#' are skipped.
//
// Every case becomes the base document plus `key=value` overrides applied with
// ScenarioDocument::apply_override, the very path of `beamtire run --set`.
#pragma once

#include <string>
#include <vector>

#include "engine/scenario_reader.h"
#include "terrain/memory_budget.h"

namespace bt::engine {

struct SweepCase {
  int index = 0;
  std::vector<std::string> sets;    // "key=value", one per swept key, in column order
  std::vector<std::string> values;  // the swept values as sweep.csv shows them
  // Where each value was written: "file:line" of the axis value or the cases.csv row.
  std::vector<std::string> where;
};

struct SweepSpec {
  std::string file;               // the sweep file
  std::string base_path;          // the base scenario (resolved against the sweep file)
  std::string base_where;         // "file:line" of [sweep] base
  std::vector<std::string> keys;  // swept keys, the columns of sweep.csv
  std::vector<SweepCase> cases;
  // The memory limit of each case's run (SimulationOptions::max_memory_gb, memory_share).
  double max_memory_gb = 0.0;
  int memory_share = 1;
};

// Most cases a sweep may have (the product of the axes or the rows of a cases table).
inline constexpr std::uint64_t kMaxSweepCases = 1'000'000;

// Reads and checks the sweep file itself (not yet the cases against the base: see
// check_sweep_cases). Throws ScenarioError naming file, line and key; the case count is
// checked (in 64 bits) against kMaxSweepCases and `budget` before any case is made.
SweepSpec read_sweep_file(const std::string& path,
                          const terrain::MemoryBudget& budget = terrain::MemoryBudget::physical());

// The base document of every case: the base file with the command line's --set values
// applied. Throws ScenarioError (syntax error, missing file, bad --set).
ScenarioDocument sweep_base_document(const SweepSpec& spec, const std::vector<std::string>& sets);

// The document of one case: a copy of the base with the case's values applied.
ScenarioDocument sweep_case_document(const ScenarioDocument& base, const SweepCase& c);

// Builds every case as `beamtire run --set` would (all sections read and validated,
// models built, nothing run) and throws ScenarioError for the first case that does not
// build, naming the sweep file line (or cases.csv row) and the key.
void check_sweep_cases(const ScenarioDocument& base, const SweepSpec& spec);

// The folder name of case `index` among `n` cases: case_0000, case_0001, ... (more
// digits from 10000 cases on).
std::string sweep_case_dir_name(int index, int n);

}  // namespace bt::engine
