// beamtire.Scenario: a parsed and checked scenario document with the folder its relative
// paths ([tyre] file, [ground] mesh, ...) are read from.
#pragma once

#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "engine/scenario_reader.h"

namespace bt::python {

namespace py = pybind11;

// The text and the overrides are kept, and every use parses a fresh document: the
// resolved tree a run records belongs to that run, and a copied toml::table would lose
// the source lines the error messages name.
struct ScenarioHandle {
  std::string text;                    // the file's text as read at load time
  std::string name;                    // the file name in messages
  std::string scenario_dir;            // "" for the working directory
  std::string label;                   // as `beamtire run` prints it
  std::vector<std::string> overrides;  // "section.key=value", applied in order

  static ScenarioHandle from_file(const std::string& path);
  engine::ScenarioDocument document() const;
  // Adds `set={"section.key": value, ...}` (Python values as TOML values).
  void apply(const py::dict& overrides);
  // Reads and validates every section as a run would (no settling, no steps): bad
  // input raises ScenarioError here, at load time.
  void check() const;
};

// What Simulation(...) and run(...) take as the scenario: a Scenario (copied) or a path
// (str or os.PathLike, read as Scenario.load reads it), with `set` ({"section.key":
// value} or None) applied after the Scenario's own overrides. The result is checked by
// the run that uses it. Anything else raises TypeError.
ScenarioHandle scenario_of(const py::object& scenario, const py::object& set);

// The TOML text of a Python value for ScenarioDocument::apply_override: bool, int,
// float (inf and nan included), str (quoted) and lists or tuples of those.
std::string toml_value_text(const py::handle& v);

}  // namespace bt::python
