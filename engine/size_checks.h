// The memory-budget checks of a run (terrain/memory_budget.h does the arithmetic and the
// message): the limit from --max-memory-gb or [scenario] max_memory_gb, and the request
// of each size a scenario gives (the beam tyre's elements with their per-step outputs, the
// soil's rut, a mesh's triangles, an FCL heightfield's cells). Each throws ScenarioError
// (exit status 2) naming the keys, the count and the estimate before anything is built.
#pragma once

#include <cstdint>
#include <string>

#include "engine/scenario.h"
#include "engine/scenario_reader.h"
#include "terrain/memory_budget.h"

namespace bt::engine {

struct TyreBuildContext;

// The limit of a run: cli_gb > 0 (--max-memory-gb) wins over the scenario's
// max_memory_gb > 0 (`scenario_label`: the key and where it was set), else the machine's
// physical memory.
terrain::MemoryBudget run_memory_budget(double cli_gb, double scenario_gb,
                                        const std::string& scenario_label);

// Output bytes per tyre element held during one step: elements.csv rows (all elements
// when elements_contact_only = false) and the VTK fields and cells.
double element_output_bytes(const OutputParams& o);

// Refuses the beam tyre of [tyre] (n_circ, n_lat already read from t) when its state,
// its friction and soil scratch and one step of element outputs exceed ctx.budget, or
// when it has more elements than an int indexes. On soil also checks the rut
// (check_soil_rut_size).
void check_beam_tyre_size(const SectionReader& t, std::int64_t n_circ, std::int64_t n_lat,
                          double width_m, double r_ref_m, const TyreBuildContext& ctx);

// The soil columns the tyre will load: a rut of (ctx.travel_m + 2 r_ref) x (width + 2
// cells) at [soil] cell_m, each column kSoilBytesPerCell (its tile share, index and the
// soil_final.asc text).
void check_soil_rut_size(double width_m, double r_ref_m, const TyreBuildContext& ctx);
inline constexpr double kSoilBytesPerCell = 32.0;

// How far the hub goes over the run, for the soil rut: the largest |Δx| + |Δy| of the
// prescribed motion at 65 instants (a free coordinate at its initial rate), and the
// largest |Δφ| (rad) of the spin, whose rolling distance r_ref |Δφ| counts when longer.
struct HubTravel {
  double distance_m = 0.0;
  double spin_rad = 0.0;
};
struct RigParams;
HubTravel hub_travel(const RigParams& rig, double duration_s);

// Turns a MemoryBudgetError into the ScenarioError of bad input.
[[noreturn]] void rethrow_as_scenario_error(const terrain::MemoryBudgetError& e);

}  // namespace bt::engine
