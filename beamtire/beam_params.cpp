#include "beamtire/beam_params.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace bt::beamtire {

double BeamTyreParams::h_circ_m() const {
  return 2.0 * std::numbers::pi * r_ref_m / n_circ;
}
double BeamTyreParams::h_lat_m() const {
  return width_m / n_lat;
}

ElementStiffness to_element(const DistributedStiffness& d, const BeamTyreParams& g) {
  const double hc = g.h_circ_m(), hl = g.h_lat_m(), a = hc * hl;
  ElementStiffness k;
  k.r_axial_Npm = d.K_r_axial_Npm3 * a;
  k.r_lateral_Npm = d.K_r_lateral_Npm3 * a;
  k.theta_axial_Npm = d.S_theta_axial_Npm * hl / hc;
  k.theta_lateral_Npm = d.S_theta_lateral_Npm * hl / hc;
  k.z_axial_Npm = d.S_z_axial_Npm * hc / hl;
  k.z_lateral_Npm = d.S_z_lateral_Npm * hc / hl;
  return k;
}

DistributedStiffness to_distributed(const ElementStiffness& k, const BeamTyreParams& g) {
  const double hc = g.h_circ_m(), hl = g.h_lat_m(), a = hc * hl;
  DistributedStiffness d;
  d.K_r_axial_Npm3 = k.r_axial_Npm / a;
  d.K_r_lateral_Npm3 = k.r_lateral_Npm / a;
  d.S_theta_axial_Npm = k.theta_axial_Npm * hc / hl;
  d.S_theta_lateral_Npm = k.theta_lateral_Npm * hc / hl;
  d.S_z_axial_Npm = k.z_axial_Npm * hl / hc;
  d.S_z_lateral_Npm = k.z_lateral_Npm * hl / hc;
  return d;
}

ElementStiffness from_beams(const BeamSection& circ, const BeamSection& lat,
                            const BeamSection& radial) {
  ElementStiffness k;
  k.theta_axial_Npm = circ.axial_Npm();
  k.theta_lateral_Npm = circ.lateral_Npm();
  k.z_axial_Npm = lat.axial_Npm();
  k.z_lateral_Npm = lat.lateral_Npm();
  k.r_axial_Npm = radial.axial_Npm();
  k.r_lateral_Npm = radial.lateral_Npm();
  return k;
}

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("beam tyre: " + what);
}
bool finite_nonneg(double v) {
  return std::isfinite(v) && v >= 0.0;
}
}  // namespace

void validate(const BeamTyreParams& p) {
  require(p.n_circ >= 3, "n_circ must be >= 3");
  require(p.n_lat >= 1, "n_lat must be >= 1");
  require(p.element_count() <= kMaxBeamElements,
          "n_circ x n_lat = " + std::to_string(p.element_count()) +
              " elements is more than the 2147483647 the net indexes");
  require(std::isfinite(p.r_ref_m) && p.r_ref_m > 0.0, "r_ref_m must be > 0");
  require(std::isfinite(p.r_rim_m) && p.r_rim_m > 0.0 && p.r_rim_m < p.r_ref_m,
          "r_rim_m must be in (0, r_ref_m)");
  require(std::isfinite(p.width_m) && p.width_m > 0.0, "width_m must be > 0");
  const ElementStiffness& k = p.k;
  require(finite_nonneg(k.theta_axial_Npm), "k_theta_axial must be finite and >= 0");
  require(finite_nonneg(k.theta_lateral_Npm), "k_theta_lateral must be finite and >= 0");
  require(finite_nonneg(k.z_axial_Npm), "k_z_axial must be finite and >= 0");
  require(finite_nonneg(k.z_lateral_Npm), "k_z_lateral must be finite and >= 0");
  // The anchors make every direction's matrix positive definite.
  require(std::isfinite(k.r_axial_Npm) && k.r_axial_Npm > 0.0, "k_r_axial must be > 0");
  require(std::isfinite(k.r_lateral_Npm) && k.r_lateral_Npm > 0.0, "k_r_lateral must be > 0");
  require(finite_nonneg(p.damping_r_Nspm), "damping_r must be finite and >= 0");
  require(p.green_tol > 0.0 && p.green_tol < 1e-2, "green_tol must be in (0, 0.01)");
  require(p.solve_tol_m > 0.0 && std::isfinite(p.solve_tol_m), "solve_tol_m must be > 0");
  require(p.max_sweeps >= 1, "max_sweeps must be >= 1");
}

DirectionStiffness direction(const ElementStiffness& k, Dir d) {
  switch (d) {
    case Dir::theta:
      return {k.theta_axial_Npm, k.z_lateral_Npm, k.r_lateral_Npm};
    case Dir::z:
      return {k.theta_lateral_Npm, k.z_axial_Npm, k.r_lateral_Npm};
    case Dir::r:
      break;
  }
  return {k.theta_lateral_Npm, k.z_lateral_Npm, k.r_axial_Npm};
}

int halo_columns(const DirectionStiffness& s, double tol, int n_circ) {
  if (s.k_c <= 0.0) return 0;  // no circumferential coupling: columns are independent
  const double alpha = std::acosh(1.0 + s.k_0 / (2.0 * s.k_c));
  const double h = std::ceil(std::log(1.0 / tol) / alpha);
  if (!(h < n_circ)) return n_circ;
  return static_cast<int>(h);
}

}  // namespace bt::beamtire
