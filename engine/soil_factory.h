// Builds the deformable soil of [ground] type = "soil" from the [soil] section (keys in
// docs/soil.md and docs/scenario-reference.md): a named preset overridden by explicit
// keys, the grid of soil columns and the undisturbed surface it lies on (a level plane,
// or a heightfield: an ESRI ASCII grid or a raster read through GDAL), which is also the
// ground the tyre's rays are cast against to find the candidate elements.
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
  // For summaries: "soil (preset NAME, cell 5 mm)", or "soil (custom, from preset NAME,
  // cell 5 mm)" when a soil parameter other than cell_m differs from the preset's.
  std::string description;
};

// The description above for the parameters p read on top of the named preset.
std::string describe_soil(const std::string& preset, const terrain::SoilParams& preset_params,
                          const terrain::SoilParams& p);

// Reads [soil] (the caller calls finish()). scenario_dir resolves a surface file.
// A surface grid file is checked against `budget` (terrain/grid_io.h).
SoilSetup make_soil(SectionReader& soil, const std::string& scenario_dir,
                    const terrain::MemoryBudget& budget = terrain::MemoryBudget::physical());

}  // namespace bt::engine
