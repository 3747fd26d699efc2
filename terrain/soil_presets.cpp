#include "terrain/soil_presets.h"

#include <numbers>

namespace bt::terrain {
namespace {

SoilPreset scm(const char* name, double n, double kc, double kphi, double c, double phi_deg,
               double janosi_k, double elastic_k, double damping) {
  SoilParams p;
  p.n = n;
  p.k_c = kc;
  p.k_phi = kphi;
  p.cohesion_Pa = c;
  p.friction_angle_deg = phi_deg;
  p.janosi_k_m = janosi_k;
  p.elastic_k_Pa_per_m = elastic_k;
  p.damping_Pa_s_per_m = damping;
  return {name, "Project Chrono SCM demos", p};
}

// Wong Table 2.3 values converted to SI (moduli and cohesion times 1000); the table has
// no K, K_e or damping: K = 0.025 m, K_e = 2e8 Pa/m, no damping.
SoilPreset wong(const char* name, double n, double kc, double kphi, double c, double phi_deg) {
  SoilPreset s = scm(name, n, kc, kphi, c, phi_deg, 0.025, 2e8, 0.0);
  s.source = "Wong (2008) Table 2.3";
  return s;
}

}  // namespace

const std::vector<SoilPreset>& soil_presets() {
  // name, n, k_c (N/m^(n+1)), k_phi (N/m^(n+2)), c (Pa), phi (deg)[, K (m), K_e (Pa/m),
  // damping (Pa s/m)]
  static const std::vector<SoilPreset> table = {
      wong("dry_sand_lll", 1.1, 990, 1.52843e+06, 1040, 28),
      wong("sandy_loam_lll_15", 0.7, 5270, 1.51504e+06, 1720, 29),
      wong("sandy_loam_lll_22", 0.2, 2560, 43120, 1380, 38),
      wong("sandy_loam_michigan_11", 0.9, 52530, 1.12797e+06, 4830, 20),
      wong("sandy_loam_michigan_23", 0.4, 11420, 808960, 9650, 35),
      wong("sandy_loam_hanamoto_26", 0.3, 2790, 141110, 13790, 22),
      wong("sandy_loam_hanamoto_32", 0.5, 770, 51910, 5170, 11),
      wong("clayey_soil_thailand_38", 0.5, 13190, 692150, 4140, 13),
      wong("clayey_soil_thailand_55", 0.7, 16030, 1.26253e+06, 2070, 10),
      wong("heavy_clay_wes_25", 0.13, 12700, 1.55595e+06, 68950, 34),
      wong("heavy_clay_wes_40", 0.11, 1840, 103270, 20690, 6),
      wong("lean_clay_wes_22", 0.2, 16430, 1.72469e+06, 68950, 20),
      wong("lean_clay_wes_32", 0.15, 1520, 119610, 13790, 11),
      wong("lete_sand", 0.79, 102000, 5.301e+06, 1300, 31.1),
      wong("upland_sandy_loam_51", 1.10, 74600, 2.08e+06, 3300, 33.7),
      wong("north_gower_clayey_loam_46", 0.73, 41600, 2.471e+06, 6100, 26.6),
      wong("grenville_loam_24", 1.01, 60, 5.88e+06, 3100, 29.8),
      wong("snow_us", 1.6, 4370, 196720, 1030, 19.7),
      wong("snow_harrison", 1.6, 2490, 245900, 620, 23.2),
      wong("snow_sweden", 1.44, 10550, 66080, 6000, 20.7),
      scm("chrono_soft", 1.1, 0, 200000, 0, 30, 0.01, 4e7, 3e4),
      scm("chrono_default", 1.1, 0, 2e+06, 0, 30, 0.01, 2e8, 3e4),
      scm("chrono_hard", 1.1, 0, 2e+07, 0, 20, 0.01, 2e8, 3e4),
      scm("chrono_lete_sand", 0.793, 102000, 5.301e+06, 1300, 31.1, 1.2e-2, 4e8, 3e4),
  };
  return table;
}

std::optional<SoilParams> find_soil_preset(const std::string& name) {
  for (const SoilPreset& s : soil_presets())
    if (name == s.name) return s.params;
  return std::nullopt;
}

std::string soil_preset_names() {
  std::string out;
  for (const SoilPreset& s : soil_presets()) {
    if (!out.empty()) out += ", ";
    out += s.name;
  }
  return out;
}

}  // namespace bt::terrain
