#include "engine/soil_factory.h"

#include <filesystem>
#include <iomanip>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "contact/heightfield_ground.h"
#include "engine/raster_keys.h"
#include "terrain/grid_io.h"
#include "terrain/soil_presets.h"

namespace bt::engine {

std::string describe_soil(const std::string& preset, const terrain::SoilParams& preset_params,
                          const terrain::SoilParams& p) {
  const terrain::SoilParams& a = preset_params;
  const bool same =
      a.k_c == p.k_c && a.k_phi == p.k_phi && a.n == p.n && a.cohesion_Pa == p.cohesion_Pa &&
      a.friction_angle_deg == p.friction_angle_deg && a.janosi_k_m == p.janosi_k_m &&
      a.elastic_k_Pa_per_m == p.elastic_k_Pa_per_m && a.damping_Pa_s_per_m == p.damping_Pa_s_per_m;
  std::ostringstream s;
  s << "soil (" << (same ? "preset " : "custom, from preset ") << preset << ", cell "
    << std::setprecision(6) << 1e3 * p.cell_m << " mm)";
  return s.str();
}

SoilSetup make_soil(SectionReader& s, const std::string& scenario_dir,
                    const terrain::MemoryBudget& budget) {
  const std::string preset = s.string("preset", "chrono_default");
  const std::optional<terrain::SoilParams> base = terrain::find_soil_preset(preset);
  if (!base) {
    s.fail("preset", "unknown soil \"" + preset + "\"; known: " + terrain::soil_preset_names());
  }
  terrain::SoilParams p = *base;
  p.k_c = s.number("k_c", p.k_c, Range::non_negative());
  p.k_phi = s.number("k_phi", p.k_phi, Range::non_negative());
  if (!(p.k_c > 0.0 || p.k_phi > 0.0)) s.fail("k_phi", "and k_c cannot both be 0");
  p.n = s.number("n", p.n, Range::positive());
  p.cohesion_Pa = s.number("cohesion_Pa", p.cohesion_Pa, Range::non_negative());
  p.friction_angle_deg =
      s.number("friction_angle_deg", p.friction_angle_deg, Range::closed_open(0.0, 90.0));
  p.janosi_k_m = s.number("janosi_k_m", p.janosi_k_m, Range::positive());
  p.elastic_k_Pa_per_m = s.number("elastic_k_Pa_per_m", p.elastic_k_Pa_per_m, Range::positive());
  p.damping_Pa_s_per_m =
      s.number("damping_Pa_s_per_m", p.damping_Pa_s_per_m, Range::non_negative());
  p.cell_m = s.number("cell_m", p.cell_m, Range::closed(1e-4, 1.0));
  p.bulldozing = s.boolean("bulldozing", p.bulldozing);
  p.bulldozing_erosion_angle_deg = s.number("bulldozing_erosion_angle_deg",
                                            p.bulldozing_erosion_angle_deg, Range::open(0.0, 90.0));
  p.bulldozing_flow_factor =
      s.number("bulldozing_flow_factor", p.bulldozing_flow_factor, Range::closed(0.0, 1.0));
  p.bulldozing_smoothing_passes = static_cast<int>(
      s.integer("bulldozing_smoothing_passes", p.bulldozing_smoothing_passes, 0, 100));
  try {
    terrain::validate(p);
  } catch (const std::invalid_argument& e) {
    s.fail_section(e.what());
  }

  SoilSetup out;
  out.description = describe_soil(preset, *base, p);
  const std::string surface = s.string("surface", "plane");
  if (surface == "plane") {
    for (const char* k : {"origin_m", "band"}) {
      if (s.has(k)) s.fail(k, "applies to a raster surface read through GDAL, not to a plane");
    }
    const double h = s.number("height_m", 0.0);
    out.surface = std::make_unique<contact::PlaneGround>(Eigen::Vector3d::UnitZ(), h);
    out.grid = std::make_unique<terrain::SoilGrid>(p, h);
    return out;
  }
  if (s.has("height_m")) s.fail("height_m", "applies to surface = \"plane\" only");
  std::filesystem::path path(surface);
  if (!path.is_absolute() && !scenario_dir.empty())
    path = std::filesystem::path(scenario_dir) / path;
  const std::string format = grid_format_of(surface);
  if (format == "csv") {
    s.fail("surface",
           "must be \"plane\", an ESRI ASCII grid (.asc, e.g. a soil_final.asc) or a raster "
           "GDAL reads (.tif, e.g. a soil_final.tif); a CSV grid carries no position");
  }
  std::shared_ptr<const terrain::HeightGrid> grid;
  std::optional<terrain::RasterGeoref> georef;
  if (format == "gdal") {
    terrain::RasterGrid r = load_raster(s, "surface", path.string());
    grid = std::make_shared<terrain::HeightGrid>(std::move(r.grid));
    georef = std::move(r.georef);
  } else {
    refuse_band(s, format);
    if (s.has("origin_m")) {
      s.fail("origin_m",
             "applies to rasters read through GDAL; an ESRI .asc surface is placed by its header "
             "(xllcorner or xllcenter are world coordinates)");
    }
    try {
      grid = std::make_shared<terrain::HeightGrid>(terrain::load_esri_ascii(path.string(), budget));
    } catch (const terrain::GridFormatError& e) {
      s.fail("surface", e.what());
    } catch (const std::invalid_argument& e) {
      s.fail("surface", e.what());
    }
  }
  out.surface = std::make_unique<contact::HeightfieldGround>(grid, 1.0);
  out.grid = std::make_unique<terrain::SoilGrid>(p, grid);
  if (georef) out.grid->set_georef(*georef);
  return out;
}

}  // namespace bt::engine
