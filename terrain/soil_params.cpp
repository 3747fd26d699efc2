#include "terrain/soil_params.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace bt::terrain {

void validate(const SoilParams& p) {
  auto bad = [](const char* key, const char* what) {
    throw std::invalid_argument(std::string(key) + " " + what);
  };
  if (!(std::isfinite(p.k_c) && p.k_c >= 0.0)) bad("k_c", "must be >= 0");
  if (!(std::isfinite(p.k_phi) && p.k_phi >= 0.0)) bad("k_phi", "must be >= 0");
  if (!(p.k_c > 0.0 || p.k_phi > 0.0))
    bad("k_phi", "and k_c cannot both be 0 (no bearing capacity)");
  if (!(std::isfinite(p.n) && p.n > 0.0)) bad("n", "must be > 0");
  if (!(std::isfinite(p.cohesion_Pa) && p.cohesion_Pa >= 0.0)) bad("cohesion_Pa", "must be >= 0");
  if (!(p.friction_angle_deg >= 0.0 && p.friction_angle_deg < 90.0))
    bad("friction_angle_deg", "must be in [0, 90)");
  if (!(std::isfinite(p.janosi_k_m) && p.janosi_k_m > 0.0)) bad("janosi_k_m", "must be > 0");
  if (!(std::isfinite(p.elastic_k_Pa_per_m) && p.elastic_k_Pa_per_m > 0.0))
    bad("elastic_k_Pa_per_m", "must be > 0");
  if (!(std::isfinite(p.damping_Pa_s_per_m) && p.damping_Pa_s_per_m >= 0.0))
    bad("damping_Pa_s_per_m", "must be >= 0");
  if (!(std::isfinite(p.cell_m) && p.cell_m > 0.0)) bad("cell_m", "must be > 0");
  if (!(p.bulldozing_erosion_angle_deg > 0.0 && p.bulldozing_erosion_angle_deg < 90.0))
    bad("bulldozing_erosion_angle_deg", "must be in (0, 90)");
  if (!(p.bulldozing_flow_factor >= 0.0 && p.bulldozing_flow_factor <= 1.0))
    bad("bulldozing_flow_factor", "must be in [0, 1]");
  if (!(p.bulldozing_smoothing_passes >= 0 && p.bulldozing_smoothing_passes <= 100))
    bad("bulldozing_smoothing_passes", "must be in [0, 100]");
}

}  // namespace bt::terrain
