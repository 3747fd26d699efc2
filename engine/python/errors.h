// Python exceptions of the module and where an error message points to. Every reader
// error of the engine names its place as "FILE:LINE: key 'section.key': what" (or
// "FILE (--set): ...", "FILE:LINE: section [name]: ...", "FILE:LINE: [SECTION] KEY: ..."
// for .tir files); the exceptions carry those parts as attributes file, line and key.
#pragma once

#include <optional>
#include <string>

#include <pybind11/pybind11.h>

namespace bt::python {

namespace py = pybind11;

struct ErrorPlace {
  std::optional<std::string> file;
  std::optional<long> line;
  std::optional<std::string> key;  // dotted scenario key, section name or .tir key
};

// Splits a scenario-reader message into its place (the parts it names).
ErrorPlace scenario_error_place(const std::string& message);
// The same for the .tir / .tire reader's messages ("file:line: [SECTION] KEY: what").
ErrorPlace tyre_file_error_place(const std::string& message);

// Raises beamtire.ScenarioError (bad input: exit status 2 of the program) or
// beamtire.RunError (a run that could not go on: exit status 1) from C++.
[[noreturn]] void raise_scenario_error(const std::string& message);
[[noreturn]] void raise_run_error(const std::string& message, py::object summary = py::none());

}  // namespace bt::python
