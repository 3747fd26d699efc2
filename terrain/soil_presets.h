// Named soils shipped with the engine, in SI units (docs/soil.md lists them):
// J. Y. Wong, Theory of Ground Vehicles, 4th ed. (2008), Table 2.3 (kN -> N, kPa -> Pa;
// that table gives no K, K_e or damping: K = 0.025 m, K_e = 2e8 Pa/m, no damping are
// taken), and the parameter sets of Project Chrono's SCM demos.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "terrain/soil_params.h"

namespace bt::terrain {

struct SoilPreset {
  const char* name;
  const char* source;
  SoilParams params;  // cell_m keeps its default
};

const std::vector<SoilPreset>& soil_presets();
std::optional<SoilParams> find_soil_preset(const std::string& name);
std::string soil_preset_names();  // comma-separated, for error messages

}  // namespace bt::terrain
