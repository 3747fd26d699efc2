// Builds the tyre model named by [tyre] model = "...". Each model's adapter parses its
// own keys from the [tyre] section (and any sub-tables) through the SectionReader.
#pragma once

#include <memory>

#include "engine/scenario_reader.h"
#include "engine/tyre_model.h"
#include "terrain/memory_budget.h"
#include "terrain/soil_grid.h"

namespace bt::engine {

// Context a tyre may need beyond its own section (e.g. the rig's time step for
// implicit damping, the scenario's directory for relative property-file paths).
struct TyreBuildContext {
  std::string scenario_dir;  // directory of the scenario file ("" for built-ins)
  double dt_s = 0.0;         // (s) the integrator's step
  int threads = 1;           // worker threads the run may use
  // The whole scenario, for sections that are not the tyre's own but that a tyre model
  // reads (e.g. [friction]): `document->section("friction")` gives a validated reader
  // whose resolved values land in run.json; call finish() on it when done. Null when a
  // tyre is built outside a scenario (unit tests).
  ScenarioDocument* document = nullptr;
  // The deformable soil when [ground] type = "soil" (only the beam tyre runs on it).
  terrain::SoilGrid* soil = nullptr;
  // The memory budget (engine/size_checks.h): the beam tyre checks its size against it
  // before allocating, counting `output_bytes_per_element` of per-step outputs, and on
  // soil the rut of a hub travel of `travel_m` (described by `travel_label`).
  terrain::MemoryBudget budget = terrain::MemoryBudget::physical();
  double output_bytes_per_element = 0.0;
  double travel_m = 0.0;
  double travel_spin_rad = 0.0;  // rolls r_ref |Δφ| when that is longer
  std::string travel_label = "hub travel";
};

// Reads [tyre] (including `model`) and builds the model. Throws ScenarioError.
std::unique_ptr<TyreModel> make_tyre(SectionReader& tyre, const TyreBuildContext& ctx);

}  // namespace bt::engine
