#include "beamtire/beam_tyre_memory.h"

#include "beamtire/beam_tyre.h"
#include "beamtire/friction_patch.h"
#include "beamtire/tangential_law.h"

namespace bt::beamtire {

namespace {
constexpr double kD = sizeof(double), kI = sizeof(int), kU32 = sizeof(std::uint32_t);
constexpr double kNode = sizeof(NodeType), kFlag = sizeof(std::uint8_t);
constexpr double kSoilRay = sizeof(SoilElementGeom) + sizeof(SoilRay);
constexpr double kV3 = sizeof(Eigen::Vector3d), kV2 = sizeof(Eigen::Vector2d);
}  // namespace

double BeamMemoryEstimate::total_B(std::int64_t n_circ, std::int64_t n_lat) const {
  const double nc = static_cast<double>(n_circ), nl = static_cast<double>(n_lat);
  // The dense mode table exists only where the net does not take FFTW's transforms.
  const bool dense =
      n_lat <= LateralModes::kDenseMaxLayers &&
      LateralModes::automatic(static_cast<int>(n_lat)) == LateralModes::Method::dense;
  const double modes = dense ? nl * nl : 0.0;
  return per_element_B * nc * nl + per_column_B * nc + per_layer_B * nl + per_mode_B * modes +
         fixed_B;
}

BeamMemoryEstimate beam_tyre_memory(const BeamMemoryOptions& opt) {
  BeamMemoryEstimate m;
  double e = 0.0;
  // ElementFields: u, f, u_commit per direction; bound, rhs_r, value_t, rhs_t; the node
  // types and flags.
  e += 9 * kD + 4 * kD + 2 * kNode + 2 * kFlag;
  // CandidateSet (reserved for every element: a flat patch can take them all): of, elem,
  // t_m, normal_W.
  e += 2 * kI + kD + kV3;
  // JacobianScratch b (4 per element), the contact list, ContactFrames (e_r, e_theta, N).
  e += 4 * kD + kI + 2 * kV3 + kD;
  // The tangential solve's contact elements with their forces and displacements.
  e += sizeof(ContactElement) + 4 * kD;
  // TreadNet: a free run's mode amplitudes and the parallel run's Thomas factors.
  e += 2 * kD;
  if (opt.friction) {
    // TangentialScratch (friction_patch.h) plus stick_slip's stick points, flags, held
    // list and per-contact stick points, and UniformResponse's flag and its last result
    // (per contact element: element, set flag, rho and transmit of both directions).
    e += 2 * sizeof(TangentialMode) + 10 * kD + 2 * kFlag;
    e += 3 * kD + 2 * kFlag + kI + kV3 + kFlag;
    e += kI + kFlag + 4 * kD;
  }
  if (opt.soil) {
    // SoilContact's per-element arrays, BeamTyre's soil state and the soil Jacobian.
    e += 11 * kD + 2 * kV2 + 5 * kI + 2 * kFlag + 2 * kU32;
    e += sizeof(SoilContact::ElementState) + kSoilJacobianColumns * kD + 2 * kD + 6 * kD + kI;
    // The soil ray batch's candidate geometry and hit kind per ray: the batch holds an
    // eighth of the net (CandidateSet::reserve), at least 64 rays (fixed_B below).
    e += kSoilRay / 8.0;
  }
  m.per_element_B = e;
  // Per column: window stamps (3), tangential commit columns (2), seeds (2), live columns,
  // cos0 / sin0, Thomas scratch along a run (3), the six column windows' intervals (2 each).
  m.per_column_B = 3 * kU32 + 2 * kI + 2 * kI + kI + 2 * kD + 3 * kD + 6 * 2 * kI;
  // Per layer: zlat, the net's column scratch (10) and fixed flags, the mode eigenvalues.
  m.per_layer_B = kD + 10 * kD + kFlag + kD;
  m.per_mode_B = kD;
  m.fixed_B = static_cast<double>(CandidateSet::kRayBatch) *
              (sizeof(contact::Ray) + sizeof(contact::RayHit) + 2 * kI);
  if (opt.soil) m.fixed_B += 64.0 * kSoilRay;
  return m;
}

}  // namespace bt::beamtire
