#include "engine/soil_factory.h"

#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "contact/heightfield_ground.h"
#include "terrain/grid_io.h"
#include "terrain/soil_presets.h"

namespace bt::engine {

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
  const double phi_deg =
      s.number("friction_angle_deg", p.friction_angle_deg, Range::closed(0.0, 90.0));
  if (!(phi_deg < 90.0)) s.fail("friction_angle_deg", "must be below 90");
  p.friction_angle_deg = phi_deg;
  p.janosi_k_m = s.number("janosi_k_m", p.janosi_k_m, Range::positive());
  p.elastic_k_Pa_per_m = s.number("elastic_k_Pa_per_m", p.elastic_k_Pa_per_m, Range::positive());
  p.damping_Pa_s_per_m =
      s.number("damping_Pa_s_per_m", p.damping_Pa_s_per_m, Range::non_negative());
  p.cell_m = s.number("cell_m", p.cell_m, Range::positive());
  if (!(p.cell_m >= 1e-4 && p.cell_m <= 1.0)) s.fail("cell_m", "must be in [1e-4, 1] m");
  try {
    terrain::validate(p);
  } catch (const std::invalid_argument& e) {
    s.fail_section(e.what());
  }

  SoilSetup out;
  const std::string surface = s.string("surface", "plane");
  if (surface == "plane") {
    const double h = s.number("height_m", 0.0);
    out.surface = std::make_unique<contact::PlaneGround>(Eigen::Vector3d::UnitZ(), h);
    out.grid = std::make_unique<terrain::SoilGrid>(p, h);
    return out;
  }
  if (s.has("height_m")) s.fail("height_m", "applies to surface = \"plane\" only");
  std::filesystem::path path(surface);
  if (!path.is_absolute() && !scenario_dir.empty())
    path = std::filesystem::path(scenario_dir) / path;
  const std::string ext = path.extension().string();
  if (ext != ".asc" && ext != ".ASC") {
    s.fail("surface", "must be \"plane\" or an ESRI ASCII grid (.asc), e.g. a soil_final.asc");
  }
  std::shared_ptr<const terrain::HeightGrid> grid;
  try {
    grid = std::make_shared<terrain::HeightGrid>(terrain::load_esri_ascii(path.string(), budget));
  } catch (const terrain::GridFormatError& e) {
    s.fail("surface", e.what());
  } catch (const std::invalid_argument& e) {
    s.fail("surface", e.what());
  }
  out.surface = std::make_unique<contact::HeightfieldGround>(grid, 1.0);
  out.grid = std::make_unique<terrain::SoilGrid>(p, grid);
  return out;
}

}  // namespace bt::engine
