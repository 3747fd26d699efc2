// Parameters of the beam tyre (thesis ch. 3, docs/beam-tyre.md): the tread net geometry and
// the six beam stiffnesses, with the three ways of giving them (per element as the
// thesis does, from beam section properties, or distributed per unit tread area so
// that one physical tyre runs at any resolution).
#pragma once

#include <climits>
#include <cstdint>
#include <string>

namespace bt::beamtire {

// The six equivalent spring stiffnesses of eqs (3.1)-(3.18), per element (N/m).
//  theta_*: circumferential connecting beams (element i,j to i+-1,j)
//  z_*:     lateral connecting beams (i,j to i,j+-1)
//  r_*:     the radial beam from the rim to the element
// "axial" = EA/L along the beam, "lateral" = 3EI/L^3 across it.
struct ElementStiffness {
  double theta_axial_Npm = 100.0;
  double theta_lateral_Npm = 100.0;
  double z_axial_Npm = 100.0;
  double z_lateral_Npm = 100.0;
  double r_axial_Npm = 5000.0;
  double r_lateral_Npm = 100.0;
};

// A slender beam: k_axial = E A / L, k_lateral = 3 E I / L^3 (tip load on a cantilever).
struct BeamSection {
  double E_Pa = 0.0;  // (Pa) Young's modulus
  double A_m2 = 0.0;  // (m^2) cross-section area
  double I_m4 = 0.0;  // (m^4) second moment of area for tip bending
  double L_m = 0.0;   // (m) beam length
  double axial_Npm() const { return E_Pa * A_m2 / L_m; }
  double lateral_Npm() const { return 3.0 * E_Pa * I_m4 / (L_m * L_m * L_m); }
};

// Resolution-independent stiffnesses. With element spacings h_c = 2 pi r_ref / N_c
// (around) and h_l = b / N_l (across) and element area a = h_c h_l:
//  - radial-beam (anchor) springs scale with the area an element represents:
//      k_r,axial = K_r_axial a,   k_r,lateral = K_r_lateral a;
//  - connecting springs act as a membrane of stiffness S (N/m = force per unit length
//    of cut per unit strain): a spring across a cut of length w joining points h apart
//    has k = S w / h, so
//      k_theta,* = S_theta_* h_l / h_c,   k_z,* = S_z_* h_c / h_l.
// Then the net is the finite-difference form of  K u - S_c u_ss - S_l u_zz = pressure,
// whose solution does not depend on N_c, N_l as the net is refined.
struct DistributedStiffness {
  double K_r_axial_Npm3 = 0.0;    // (N/m^3) radial foundation per tread area
  double K_r_lateral_Npm3 = 0.0;  // (N/m^3) tangential foundation per tread area
  double S_theta_axial_Npm = 0.0;
  double S_theta_lateral_Npm = 0.0;
  double S_z_axial_Npm = 0.0;
  double S_z_lateral_Npm = 0.0;
};

struct BeamTyreParams {
  int n_circ = 60;              // N_c elements around (periodic), >= 3
  int n_lat = 4;                // N_l layers across the width, >= 1
  double r_ref_m = 0.305;       // (m) unloaded radius (element tips)
  double r_rim_m = 0.2;         // (m) rim radius (beam roots)
  double width_m = 0.2;         // (m) tread width b
  ElementStiffness k;           // per element (use to_element() for the other forms)
  double damping_r_Nspm = 0.0;  // (N s/m) Kelvin-Voigt damper on each radial beam (axial)
  // Truncation tolerance of the net's response: the solve is restricted to columns
  // within H of a loaded column, H chosen so that the periodic-chain Green's function
  // of the slowest lateral mode has decayed to green_tol of its peak.
  double green_tol = 1e-10;
  double solve_tol_m = 1e-13;  // (m) Gauss-Seidel stops when no element moves more
  int max_sweeps = 5000;       // safety cap of the line Gauss-Seidel iterations
  // Free runs of the net solve with at least this many elements (columns x N_l) are
  // solved in parallel (TreadNet::set_parallel_min_elements; the serial arithmetic, so
  // results do not depend on it), and a net of at least this many elements runs the
  // other stages (rays, colours of the net solve, frames, friction elements, wrench,
  // Jacobian) in teams of problem-sized blocks (beamtire/parallel.h). From bench_beamtire's
  // BM_FreeRun on the 2-core development machine (docs/benchmarks.md): 2 threads overtake 1 between
  // 12k and 49k elements per run there; a dedicated machine pays off earlier.
  long parallel_min_elements = 16384;
  // Rigid ground: cast the rays of the columns near the last evaluation's candidates
  // without a sector test, and cull the rest of the ring in two sectors (split as usual
  // when they may touch). The same rays meet the ground either way, so the result does
  // not depend on it (false: every sector culled from the top, for the tests).
  bool ray_window = true;
  // Keep a solve's column window of the last evaluation when its seeds and halo are the
  // same, instead of building it again: the radial window for the same candidate columns,
  // a tangential one when the last solution is scaled (the same window either way; false
  // for the tests).
  bool keep_windows = true;
  // Net solves skip a sweep's clean steps (a column or free run whose neighbours have not
  // changed since its last exact solve): a re-run would give the same bits (false: every
  // step relaxed, for the tests).
  bool skip_clean_steps = true;

  // N_c N_l in 64 bits (the int product overflows for sizes a user can type).
  std::int64_t element_count() const { return static_cast<std::int64_t>(n_circ) * n_lat; }

  double h_circ_m() const;  // (m) element spacing around, 2 pi r_ref / N_c
  double h_lat_m() const;   // (m) element spacing across, b / N_l
};

ElementStiffness to_element(const DistributedStiffness& d, const BeamTyreParams& geom);
DistributedStiffness to_distributed(const ElementStiffness& k, const BeamTyreParams& geom);
// circ: circumferential connecting beams, lat: lateral connecting beams, radial: the
// radial beams.
ElementStiffness from_beams(const BeamSection& circ, const BeamSection& lat,
                            const BeamSection& radial);

// Elements are indexed with int: at most this many (validate() refuses more).
inline constexpr std::int64_t kMaxBeamElements = INT_MAX;

// Throws std::invalid_argument naming the offending field.
void validate(const BeamTyreParams& p);

// One decoupled direction of the net (docs/beam-tyre.md): A = k_c L_c + k_l L_l + k_0 I.
struct DirectionStiffness {
  double k_c = 0.0;  // (N/m) to circumferential neighbours
  double k_l = 0.0;  // (N/m) to lateral neighbours
  double k_0 = 0.0;  // (N/m) to the rim (radial beam)
};
enum class Dir : int { theta = 0, z = 1, r = 2 };
DirectionStiffness direction(const ElementStiffness& k, Dir d);

// Number of columns beyond a loaded column over which the response is kept: the
// smallest H with exp(-alpha H) <= tol where cosh(alpha) = 1 + k_0 / (2 k_c) (the
// decay rate of the lateral-mean mode along the periodic chain). Capped at n_circ.
int halo_columns(const DirectionStiffness& s, double tol, int n_circ);

}  // namespace bt::beamtire
