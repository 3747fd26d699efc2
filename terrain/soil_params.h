// Parameters of the deformable soil (docs/soil.md): Bekker-Wong pressure-sinkage,
// elastic unloading/reloading, an optional viscous term and Janosi-Hanamoto shear, on a
// grid of vertical soil columns of side cell_m. Constant for a run; the mutable column
// state lives in SoilGrid (soil_grid.h).
#pragma once

#include <string>

namespace bt::terrain {

struct SoilParams {
  double k_c = 0.0;                  // (N/m^(n+1)) Bekker cohesive modulus
  double k_phi = 2e6;                // (N/m^(n+2)) Bekker frictional modulus
  double n = 1.1;                    // (-) sinkage exponent, > 0
  double cohesion_Pa = 0.0;          // (Pa) c of the Mohr-Coulomb shear strength
  double friction_angle_deg = 30.0;  // (deg) internal friction angle phi, [0, 90)
  double janosi_k_m = 0.01;          // (m) Janosi-Hanamoto shear deformation modulus K
  double elastic_k_Pa_per_m = 2e8;   // (Pa/m) unloading/reloading stiffness K_e
  double damping_Pa_s_per_m = 0.0;   // (Pa s/m) viscous pressure per sinkage rate
  double cell_m = 0.01;              // (m) side of a soil column
  // Bulldozing (terrain/soil_bulldozing.h): the volume a step displaces plastically from
  // the contact columns, times the flow factor, is heaped on the ring of columns around
  // the contact, then eroded down to the angle of repose.
  bool bulldozing = false;
  double bulldozing_erosion_angle_deg = 40.0;  // (deg) angle of repose, (0, 90)
  double bulldozing_flow_factor = 1.0;         // (-) fraction moved (rest compacted), [0, 1]
  int bulldozing_smoothing_passes = 3;         // (-) erosion passes per step, [0, 100]

  // Bekker's stiffness k = k_c / b + k_phi for a contact of smaller dimension b (m).
  double bekker_k(double b_m) const { return k_c / b_m + k_phi; }
};

// Throws std::invalid_argument naming the offending field (its scenario key).
void validate(const SoilParams& p);

}  // namespace bt::terrain
