// One run of a scenario as a library object: built from a ScenarioDocument (every
// section read and validated up front), then stepped. The CLI, the tests and the
// benchmarks all drive runs through this class, so they share the scenario files.
//
// One step is a fixed pipeline (Box2D's habit), each stage timed:
//   1. Newmark predictor; Newton iterations, each one asking the tyre for its wrench
//      at the trial state of t_{n+1} (stage "tyre" inside stage "solve")
//   2. tyre.commit() of the accepted state (history: stick points, soil, transients)
//   3. checks: every state and force component finite, Newton converged
// Outputs are the caller's (run.h), so a benchmark can step without I/O.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "contact/ground.h"
#include "engine/rig.h"
#include "engine/scenario.h"
#include "engine/scenario_reader.h"
#include "engine/tyre_model.h"
#include "integrators/newmark.h"
#include "terrain/soil_grid.h"

namespace bt::engine {

// A run that cannot go on (non-finite state, Newton failure). The message says which
// quantity, at which step and time.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SimulationOptions {
  int threads = 0;           // OpenMP threads; 0 keeps the OpenMP default
  std::string scenario_dir;  // for relative paths in [tyre] and [ground]
  // Read and validate every section and build the models, then stop: no settling, no
  // initial evaluation, so step() must not be called. `beamtire sweep` checks every case
  // this way before any runs.
  bool check_only = false;
  // (GiB) --max-memory-gb: the memory limit of the sizes (engine/size_checks.h); 0: the
  // scenario's [scenario] max_memory_gb, else the machine's physical memory.
  double max_memory_gb = 0.0;
  // Divides the limit among this many runs at once (a sweep's --jobs).
  int memory_share = 1;
};

struct StageTimes {
  double setup_s = 0.0;  // building tyre, ground, settling, initial evaluation
  double solve_s = 0.0;  // Newmark + Newton, including the tyre evaluations
  double tyre_s = 0.0;   // inside solve: tyre.evaluate()
  double commit_s = 0.0;
  double checks_s = 0.0;
};

struct SimulationCounters {
  long newton_iterations = 0;     // summed over the steps
  int newton_iterations_max = 0;  // in one step
  long fd_jacobian_steps = 0;     // steps that used finite differences
  long newton_failures = 0;       // steps that did not converge (newton_failure = continue)
  long tyre_evaluations = 0;
  long tyre_jacobians = 0;  // analytic tyre Jacobians (Newton matrices not from FD)
};

class Simulation {
 public:
  Simulation(ScenarioDocument& doc, const SimulationOptions& opt = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Advances one step; throws RunError when the run cannot go on.
  void step();
  bool done() const { return step_ >= n_steps_; }
  long step_index() const { return step_; }  // steps taken so far
  long total_steps() const { return n_steps_; }
  double t() const { return static_cast<double>(step_) * scenario_.dt_s; }

  // State and tyre output at the current step (step 0: the initial state).
  const RimState& rim() const { return rig_->last_rim(); }
  const TyreOutput& tyre_output() const { return rig_->last_output(); }
  // Hub acceleration and spin acceleration of the current state (prescribed ones from
  // their motion law).
  Eigen::Vector4d acceleration() const;
  const integrators::NewmarkStepReport& last_report() const { return report_; }

  const ScenarioParams& scenario() const { return scenario_; }
  const IntegratorSettings& integrator() const { return integrator_; }
  const OutputParams& output_params() const { return output_; }
  const RigParams& rig_params() const { return rig_->params(); }
  const TyreModel& tyre() const { return *tyre_; }
  const contact::Ground& ground() const { return *ground_; }
  // For summaries and run.json: the ground's describe(), on deformable soil prefixed by
  // the soil's preset and cell size ("soil (preset NAME, cell 5 mm) over plane ...").
  std::string ground_description() const;
  // The deformable soil, or null on rigid ground.
  const terrain::SoilGrid* soil() const { return soil_.get(); }
  // Mutable, for benchmarks that pre-load a track (the run itself changes it only in
  // the tyre's commit()).
  terrain::SoilGrid* soil_for_benchmark() { return soil_.get(); }
  // The initial hub height (after settling when [rig] settle = true).
  double initial_height_m() const { return z0_; }
  StageTimes times() const;
  SimulationCounters counters() const;
  // The tyre model's own stage times (TyreModel::stage_seconds) spent in the steps,
  // settling and the initial evaluation excluded.
  std::vector<std::pair<std::string, double>> tyre_stage_seconds() const;

 private:
  void check_finite() const;

  ScenarioParams scenario_;
  IntegratorSettings integrator_;
  OutputParams output_;
  std::unique_ptr<contact::Ground> ground_;
  std::unique_ptr<terrain::SoilGrid> soil_;  // [ground] type = "soil"; outlives tyre_
  std::string soil_description_;             // SoilSetup::description, on soil
  std::unique_ptr<TyreModel> tyre_;
  std::unique_ptr<Rig> rig_;
  std::unique_ptr<integrators::NewmarkIntegrator> newmark_;
  integrators::NewmarkStepReport report_;
  long step_ = 0;
  long n_steps_ = 0;
  double z0_ = 0.0;
  StageTimes times_;
  double tyre_setup_s_ = 0.0;  // tyre time spent in setup (settling), not in steps
  std::vector<std::pair<std::string, double>> tyre_stages_setup_;  // the same per stage
  SimulationCounters counters_;
};

}  // namespace bt::engine
