#include "engine/size_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "beamtire/beam_params.h"
#include "beamtire/beam_tyre_memory.h"
#include "beamtire/element_csv.h"
#include "engine/rig.h"
#include "engine/tyre_factory.h"
#include "terrain/soil_grid.h"

namespace bt::engine {

namespace {
// Characters of one value in elements.csv (fixed point, 9 decimals) or soil_final.asc
// (shortest round trip), with its separator.
constexpr double kCsvCharsPerValue = 14.0;
constexpr double kAscCharsPerValue = 20.0;

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::uint64_t cells_along(double length_m, double cell_m) {
  const double n = std::ceil(length_m / cell_m);
  return n >= 1.8e19 ? UINT64_MAX : static_cast<std::uint64_t>(std::max(1.0, n));
}
}  // namespace

void rethrow_as_scenario_error(const terrain::MemoryBudgetError& e) {
  throw ScenarioError(e.what());
}

terrain::MemoryBudget run_memory_budget(double cli_gb, double scenario_gb,
                                        const std::string& scenario_label) {
  if (cli_gb > 0.0) return terrain::MemoryBudget::gib(cli_gb, "--max-memory-gb " + number(cli_gb));
  if (scenario_gb > 0.0) {
    return terrain::MemoryBudget::gib(scenario_gb, scenario_label + " = " + number(scenario_gb));
  }
  return terrain::MemoryBudget::physical();
}

double element_output_bytes(const OutputParams& o) {
  double b = 0.0;
  if (o.elements && !o.elements_contact_only) {
    const std::string h =
        std::string(beamtire::element_csv_header()) + beamtire::element_csv_soil_columns();
    const double columns = 1.0 + static_cast<double>(std::count(h.begin(), h.end(), ','));
    b += columns * kCsvCharsPerValue;
  }
  if (o.vtk) {
    // ElementFields: tip, u, F (3 floats each), pressure and two soil scalars, the contact
    // flag; the quad's 4 indices and its offset.
    b += 12.0 * sizeof(float) + 1.0 + 5.0 * sizeof(std::int32_t);
  }
  return b;
}

void check_beam_tyre_size(const SectionReader& t, std::int64_t n_circ, std::int64_t n_lat,
                          double width_m, double r_ref_m, const TyreBuildContext& ctx) {
  beamtire::BeamMemoryOptions mo;
  mo.friction = ctx.document != nullptr;  // [friction] defaults to the kinematic law
  mo.soil = ctx.soil != nullptr;
  const beamtire::BeamMemoryEstimate est = beamtire::beam_tyre_memory(mo);
  terrain::SizeRequest r;
  r.context = t.file();
  r.factors = {{t.key_label("n_circ"), static_cast<std::uint64_t>(n_circ)},
               {t.key_label("n_lat"), static_cast<std::uint64_t>(n_lat)}};
  r.unit = "elements";
  r.unit_one = "element";
  r.total_bytes = est.total_B(n_circ, n_lat) + ctx.output_bytes_per_element *
                                                   static_cast<double>(n_circ) *
                                                   static_cast<double>(n_lat);
  r.max_count = static_cast<std::uint64_t>(beamtire::kMaxBeamElements);
  r.max_count_reason = "elements the beam tyre indexes (32-bit element numbers)";
  try {
    terrain::check_size(ctx.budget, r);
  } catch (const terrain::MemoryBudgetError& e) {
    rethrow_as_scenario_error(e);
  }
  if (ctx.soil) check_soil_rut_size(width_m, r_ref_m, ctx);
}

double soil_bytes_per_cell() {
  constexpr double tile = terrain::SoilGrid::kTile * terrain::SoilGrid::kTile;
  // Tile: cells plus the used mask; index: key, value, next pointer, hash, bucket.
  return sizeof(terrain::SoilCell) + (sizeof(std::uint64_t) + 5.0 * sizeof(void*)) / tile +
         kAscCharsPerValue;
}

HubTravel hub_travel(const RigParams& rig, double duration_s) {
  auto at = [&](const CoordinateMotion& q, double t) {
    return q.motion == Motion::free ? q.initial + q.rate * t : q.position(t);
  };
  HubTravel h;
  constexpr int kSamples = 64;
  for (int k = 0; k <= kSamples; ++k) {
    const double t = duration_s * k / kSamples;
    const double d = std::abs(at(rig.q[0], t) - at(rig.q[0], 0.0)) +
                     std::abs(at(rig.q[1], t) - at(rig.q[1], 0.0));
    h.distance_m = std::max(h.distance_m, d);
    h.spin_rad = std::max(h.spin_rad, std::abs(at(rig.q[3], t) - at(rig.q[3], 0.0)));
  }
  return h;
}

void check_soil_rut_size(double width_m, double r_ref_m, const TyreBuildContext& ctx) {
  const double cell = ctx.soil->cell_m();
  const double length_m = std::max(ctx.travel_m, r_ref_m * ctx.travel_spin_rad) + 2.0 * r_ref_m;
  double across_m = width_m + 2.0 * cell;
  // Bulldozing heaps berms beside the rut: a rut as deep as the tyre's radius, its soil
  // in two berms at the angle of repose, is w = sqrt(r_ref width / tan(angle)) wide each.
  const terrain::SoilParams& sp = ctx.soil->params();
  double berm_m = 0.0;
  if (sp.bulldozing) {
    const double tan_angle = std::tan(sp.bulldozing_erosion_angle_deg * std::numbers::pi / 180.0);
    berm_m = std::sqrt(r_ref_m * width_m / tan_angle) + cell;
    across_m += 2.0 * berm_m;
  }
  terrain::SizeRequest r;
  r.context = ctx.document ? ctx.document->file() : std::string();
  std::string cell_key = "soil.cell_m";
  if (ctx.document) cell_key = ctx.document->key_label("soil", "cell_m");
  const std::uint64_t nx = cells_along(length_m, cell), ny = cells_along(across_m, cell);
  r.count = terrain::saturating_multiply(nx, ny);
  r.count_text = "a rut of " + number(length_m) + " m (" + ctx.travel_label +
                 " + the tyre's diameter) × " + number(across_m) + " m (tyre width + 2 cells" +
                 (berm_m > 0.0 ? " + 2 berms of " + number(berm_m) + " m" : std::string()) +
                 ") at " + cell_key + " = " + number(cell) + " m: " + std::to_string(nx) + " × " +
                 std::to_string(ny);
  r.unit = "soil cells";
  r.unit_one = "cell";
  r.total_bytes = soil_bytes_per_cell() * static_cast<double>(nx) * static_cast<double>(ny);
  try {
    terrain::check_size(ctx.budget, r);
  } catch (const terrain::MemoryBudgetError& e) {
    rethrow_as_scenario_error(e);
  }
}

}  // namespace bt::engine
