// The pieces of the Python module `beamtire` (module.cpp puts them together). Each
// binding is thin: it converts arguments, calls the engine's public C++ API and
// converts results, so the module behaves exactly as the program does.
#pragma once

#include <pybind11/pybind11.h>

namespace bt::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_scenario(py::module_& m);  // Scenario and run()
void bind_simulation(py::module_& m);
void bind_magic_formula(py::module_& m);

// OpenMP threads for a run: `threads` if > 0, else the OpenMP default as it was when the
// module was imported (a Simulation with threads = 1 sets the process-wide number, so
// a later "0" must not mean "whatever was set last"). Outside 0..1024 (the program's
// --threads range, plus 0 for all cores) raises ValueError naming the argument.
int threads_or_default(int threads);

}  // namespace bt::python
