// The scenario-level sections: [scenario], [integrator] and [output]. [rig] is read
// by rig.h, [tyre] by the tyre factory and [ground] by the ground factory.
#pragma once

#include <string>

#include "engine/rig.h"
#include "engine/scenario_reader.h"
#include "integrators/newmark.h"

namespace bt::engine {

struct ScenarioParams {
  ScenarioKind kind = ScenarioKind::drop;
  double duration_s = 1.0;  // (s) simulated time
  double dt_s = 1e-3;       // (s) Newmark step (thesis drop test: 0.001 s)
  std::string description;  // free text, copied to run.json
  // (GiB) memory limit of the run's sizes (engine/size_checks.h); 0: physical memory.
  double max_memory_gb = 0.0;
  std::string max_memory_where;  // "file:line" of the key, for the refusal message
};

struct IntegratorSettings {
  integrators::NewmarkParams newmark;
  integrators::NewtonOptions newton;
  bool finite_difference_jacobian = false;  // jacobian = "finite_difference"
  bool stop_on_newton_failure = true;       // newton_failure = "error"
};

struct OutputParams {
  std::string dir = "out";
  long every_n_steps = 1;             // hub.csv row every n steps (and the last step)
  bool elements = false;              // write elements.csv (models with elements)
  long elements_every_n_steps = 10;   // element rows every n steps
  bool elements_contact_only = true;  // only elements touching the ground
  double elements_t_start_s = 0.0;    // (s) window of element output
  double elements_t_end_s = 0.0;      // (s) defaults to the duration
  bool vtk = false;                   // ParaView time series: OUT/run.pvd, OUT/vtk/
  long vtk_every_n_steps = 10;        // VTK files every n steps (and the last step)
};

ScenarioParams read_scenario_section(SectionReader& s);
IntegratorSettings read_integrator(SectionReader& s);
OutputParams read_output(SectionReader& s, double duration_s);

// The top-level sections the engine knows.
inline const char* const kSections[] = {"scenario", "integrator", "rig",   "tyre",
                                        "ground",   "soil",       "output"};

}  // namespace bt::engine
