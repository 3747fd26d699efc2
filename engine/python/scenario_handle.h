// beamtire.Scenario: a parsed and checked scenario document with the folder its relative
// paths ([tyre] file, [ground] mesh, ...) are read from.
#pragma once

#include <string>

#include <pybind11/pybind11.h>

#include "engine/scenario_reader.h"

namespace bt::python {

namespace py = pybind11;

struct ScenarioHandle {
  engine::ScenarioDocument doc;
  std::string scenario_dir;  // "" for the working directory
  std::string label;         // the file name, as `beamtire run` prints it

  // Applies `set={"section.key": value, ...}` (Python values as TOML values).
  void apply(const py::dict& overrides);
  // Reads and validates every section as a run would (no settling, no steps): bad
  // input raises ScenarioError here, at load time.
  void check() const;
};

// The TOML text of a Python value for ScenarioDocument::apply_override: bool, int,
// float (inf and nan included), str (quoted) and lists or tuples of those.
std::string toml_value_text(const py::handle& v);

}  // namespace bt::python
