// The beam tyre's data (beam_tyre.h), grouped by lifetime: the layout, fixed once the
// parameters are known, and the mutable state of the evaluations: per-element fields,
// the candidate search, the solve windows and the Jacobian's scratch.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "beamtire/beam_params.h"
#include "beamtire/soil_contact.h"
#include "beamtire/soil_patch_solve.h"
#include "beamtire/tread_net.h"
#include "contact/ground.h"

namespace bt::beamtire {

// Fixed after construction: element count, the three directions' stiffness and halo
// (without damping), and the column and layer geometry.
struct TyreLayout {
  explicit TyreLayout(const BeamTyreParams& p);
  int n = 0;                 // elements, N_c N_l
  DirectionStiffness s[3];   // per Dir
  int halo[3] = {0, 0, 0};   // columns kept beyond a loaded one, per Dir
  std::vector<double> cos0;  // N_c: cos of the reference angle 2 pi i / N_c
  std::vector<double> sin0;  // N_c: its sin
  std::vector<double> zlat;  // N_l: lateral position of layer j (m)
};

// Per-element state, structure of arrays (N each).
struct ElementFields {
  explicit ElementFields(std::size_t n);
  std::vector<double> u[3];         // (m) displacements of the last evaluation, per Dir
  std::vector<double> f[3];         // (N) ground forces of the last evaluation
  std::vector<double> u_commit[3];  // (m) committed displacements
  // Radial solve: obstacle bound t - r_ref (m; valid for candidates), damping history
  // term (N), node conditions and active flags.
  std::vector<double> bound, rhs_r;
  std::vector<NodeType> type_r;
  std::vector<std::uint8_t> active_r;
  std::vector<std::uint8_t> contact;  // in contact in the last evaluation
  // Tangential node conditions, shared by both directions (one solve at a time).
  std::vector<NodeType> type_t;
  std::vector<double> value_t, rhs_t;
};

// The candidate search of one evaluation: elements whose ray meets the ground within
// r_ref, with the hit distance and normal, and the ray batches that found them.
// What a ray of the soil batch gives: no candidate, a candidate bearing on the columns,
// or an invalid hit distance.
enum class SoilRay : std::uint8_t { misses, bears, invalid };

struct CandidateSet {
  // Rays are cast in batches of at most kRayBatch (capacity of rays); each batch is one
  // team stage of ray blocks on large nets, so large batches keep the stages few.
  static constexpr std::size_t kRayBatch = 32768;
  explicit CandidateSet(std::size_t n);
  std::vector<int> elem;                  // element
  std::vector<double> t_m;                // (m) hit distance along the ray
  std::vector<Eigen::Vector3d> normal_W;  // ground normal at the hit
  std::vector<int> of;  // per element: index into elem/t_m/normal_W or -1 (reset after use)
  std::vector<contact::Ray> rays;  // the batch being filled
  std::vector<contact::RayHit> hits;
  std::vector<int> ray_e;  // element of each ray of the batch (soil)
  // Soil: each ray's candidate geometry and what its hit gives (BeamTyre::soil_ray).
  std::vector<SoilElementGeom> geom;
  std::vector<SoilRay> ray_hit;
  // Rigid ground: the batch's columns (N_l rays each, made inside the ray blocks' team
  // from the pose below); `rays` is then a buffer of at least the batch's size.
  std::vector<int> cols;
  struct Fan {
    Eigen::Vector3d p_W, x_C, y_C, z_C;
    double cp = 1.0, sp = 0.0, r_m = 0.0;
  } fan;
  std::vector<int> block_hits;  // per ray block: hits, then the block's first candidate
  int rays_cast = 0;
  // Column ranges still to cull, as (first, end, whole): whole = 1 is the ray window
  // below, cast without a test.
  std::vector<int> sector_stack;
  int sectors_tested = 0;  // sector boxes tested against the ground this evaluation
  // Rigid ground: the ring hull of the last evaluation's candidate columns,
  // [win_start, win_start + win_len) mod N_c (win_len 0: none), and its spin angle.
  int win_start = 0, win_len = 0;
  double win_phi_rad = 0.0;
};

// The column windows of the three directions' solves and what builds them.
struct SolveWindows {
  SolveWindows(const BeamTyreParams& p, const TyreLayout& lay);
  ColumnWindow now[3], old[3];          // per Dir: this and the previous solve's window
  std::vector<std::uint32_t> stamp[3];  // per column: evaluation that last used it
  std::uint32_t eval_count = 0;
  std::vector<int> seeds;            // columns a window is built from
  std::vector<int> radial_seeds;     // the radial window's seeds as they came (unsorted)
  bool radial_valid = false;         // now[2] was built from radial_seeds and halo_eff
  std::vector<int> live_cols;        // columns with committed radial displacement (damping)
  std::vector<int> tcommit_cols[2];  // columns holding committed tangential displacement
  double k0_eff = 0.0;               // radial on-site stiffness of the last solve (with c / dt)
  int halo_eff = 0;                  // its halo
};

// Per contact element of the last evaluation, in contact-list order: the element's unit
// vectors e_r, e_theta (world; e_z is the spin axis) and its normal reaction N (N), computed
// once after the radial solve for the stages that follow.
struct ContactFrames {
  std::vector<Eigen::Vector3d> e_r, e_theta;
  std::vector<double> normal_N;
};

// Per-chunk results of the chunked sums (parallel::kSumChunk contact elements each, summed
// in element order, the chunks then in chunk order), kept between evaluations so that a
// sum allocates nothing; each slot is written once per chunk (no false sharing in the
// loops).
struct ChunkSums {
  struct Wrench {
    Eigen::Vector3d F, M, cop, nsum;  // force, moment about the hub, N-weighted point, normal
    double wsum = 0.0, dmax = 0.0;    // sum of N, largest compression
  };
  std::vector<Wrench> wrench;
  std::vector<std::array<double, 4>> extent;  // x_H lo / hi, y_H lo / hi
  std::vector<Eigen::Matrix4d> jacobian;
  std::vector<std::pair<Eigen::Matrix4d, Eigen::Matrix4d>> soil_jacobian;  // dQ/dq, dQ/dv
};

// Columns of the soil Jacobian's solve: q = (x, y, z, phi) and the rates (v_z, omega).
inline constexpr int kSoilJacobianColumns = 6;

// Jacobian scratch per element: dd_e/dq on rigid ground (4 each), the contact set's
// du_e/dq on soil (kSoilJacobianColumns each), and per contact element the viscous
// dN_v/d(v_z, omega) (2 each).
struct JacobianScratch {
  std::vector<double> b, soil, soil_dNv;
  std::vector<double> soil_diag, soil_rhs;  // the soil patch system (beam_tyre_jacobian.cpp)
  // Its circumferential coefficients per contact element (soil_patch_solve.h), each
  // contact element's ds/dq (4 each) and every element's index in the contact list (-1:
  // none).
  std::vector<double> soil_aprev, soil_anext, soil_dsdq;
  std::vector<int> soil_k;
  SoilPatchSolve soil_solve;
};

}  // namespace bt::beamtire
