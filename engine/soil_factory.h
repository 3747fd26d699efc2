// Builds the deformable soil of [ground] type = "soil" from the [soil] section (keys in
// docs/soil.md and docs/scenario-reference.md): a named preset overridden by explicit
// keys, the grid of soil columns and the undisturbed surface it lies on (a level plane
// or an ESRI ASCII heightfield), which is also the ground the tyre's rays are cast
// against to find the candidate elements.
#pragma once

#include <memory>
#include <string>

#include "contact/ground.h"
#include "engine/scenario_reader.h"
#include "terrain/memory_budget.h"
#include "terrain/soil_grid.h"

namespace bt::engine {

struct SoilSetup {
  std::unique_ptr<contact::Ground> surface;  // the undisturbed surface (rigid queries)
  std::unique_ptr<terrain::SoilGrid> grid;   // the soil columns' state
};

// Reads [soil] (the caller calls finish()). scenario_dir resolves a surface file.
// A surface grid file is checked against `budget` (terrain/grid_io.h).
SoilSetup make_soil(SectionReader& soil, const std::string& scenario_dir,
                    const terrain::MemoryBudget& budget = terrain::MemoryBudget::physical());

}  // namespace bt::engine
