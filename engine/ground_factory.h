// Builds the ground named by [ground] type = "plane" | "heightfield" | "mesh" | "scene"
// (keys in docs/scenario-reference.md): the analytic plane, FCL-backed geometry and
// heightfields from contact/. Data-file errors are reported with the scenario's
// file:line:key followed by the data file's own file:line.
#pragma once

#include <memory>
#include <string>

#include "contact/ground.h"
#include "engine/scenario_reader.h"
#include "terrain/memory_budget.h"
#include "terrain/soil_grid.h"

namespace bt::engine {

// Reads [ground] (the caller calls finish() on it) and builds it. scenario_dir
// resolves relative file paths. The ground uses omp_get_max_threads() threads for
// large ray batches.
// type = "soil" reads the top-level [soil] section of `doc` (engine/soil_factory.h),
// returns its undisturbed surface and hands the soil state to *soil (and, when given,
// its description, SoilSetup::description, to *soil_description); without doc and soil
// that type is refused.
// Grid files (ncols x nrows), meshes (their FCL objects) and FCL heightfields are checked
// against `budget` before they are built (ScenarioError naming the key and the estimate).
std::unique_ptr<contact::Ground> make_ground(
    SectionReader& ground, const std::string& scenario_dir, ScenarioDocument* doc = nullptr,
    std::unique_ptr<terrain::SoilGrid>* soil = nullptr, std::string* soil_description = nullptr,
    const terrain::MemoryBudget& budget = terrain::MemoryBudget::physical());

}  // namespace bt::engine
