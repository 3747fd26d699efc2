// The Python module `beamtire`: scenarios, runs, stepping, the Magic Formula.
// docs/python.md is the user's guide.
#include <omp.h>

#include <string>

#include "engine/python/bindings.h"

namespace {
int g_default_threads = 1;
}

int bt::python::threads_or_default(int threads) {
  constexpr int kMaxThreads = 1024;  // as `beamtire run --threads`
  if (threads < 0 || threads > kMaxThreads) {
    throw pybind11::value_error("threads: expected 0 (all cores) or 1 to " +
                                std::to_string(kMaxThreads) + " threads, got " +
                                std::to_string(threads));
  }
  return threads > 0 ? threads : g_default_threads;
}

PYBIND11_MODULE(beamtire, m) {
  m.doc() =
      "beamtire: beam tyre, Magic Formula and soil on a rig, from Python.\n"
      "SI units throughout, ISO 8855 / TYDEX W axes; names carry units (Fz_N, t_s).\n"
      "  Scenario.load(path, set={...})   read and check a scenario (TOML)\n"
      "  Simulation(scenario, set=...)    step it (a Scenario or a path): step(), run(), hub\n"
      "  run(path, out=..., set=...)      what `beamtire run` does; returns run.json as a dict\n"
      "  MagicFormula.load(path)          .tir / .tire; evaluate(...) over NumPy arrays";
  m.attr("__version__") = BT_VERSION;
  g_default_threads = omp_get_max_threads();
  bt::python::bind_errors(m);
  bt::python::bind_scenario(m);
  bt::python::bind_simulation(m);
  bt::python::bind_magic_formula(m);
}
