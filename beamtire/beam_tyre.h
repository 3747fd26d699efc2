// The beam tyre (thesis ch. 3, docs/beam-tyre.md): a rim-anchored net of massless beam
// springs whose quasi-static equilibrium against the ground is found at every
// evaluation.
//
// Geometry. Wheel frame C: x_C forward, y_C spin axis (left), z_C up (columns of
// pose.R_WC). Element (i, j) sits at angle psi_i = 2 pi i / N_c + phi about y_C,
// measured from x_C toward -z_C (so psi = pi/2 is the bottom when phi = 0 and positive
// spin rolls forward), and at lateral position z_j = -b/2 + (j + 1/2) b / N_l along y_C.
// Its unit vectors: e_r = cos(psi) x_C - sin(psi) z_C, e_theta = d e_r / d psi,
// e_z = y_C. Displacements u_theta, u_z, u_r are along those vectors.
//
// Contact. Each element casts a ray from its axis point (hub + z_j y_C) along e_r; the
// ground hit at distance t bounds the tip: r_ref + u_r <= t (unilateral, compressive
// force only, along the ray; docs/beam-tyre.md). Only elements whose ray meets the ground
// within r_ref are candidates; sectors of the wheel are culled with Ground::may_touch
// first, so the rays cast grow with the contact patch, not with the net; on rigid ground
// the culling starts from the last evaluation's candidate columns (the ray window, cast
// without a test), which changes which sectors are tested, not which rays meet the ground.
//
// Equilibrium. Radial direction: obstacle problem on the TreadNet, restricted to the
// candidate columns plus a halo (Green's-function truncation, BeamTyreParams::
// green_tol), warm-started from the previous evaluation. Tangential directions: force
// free unless a TangentialLaw prescribes them (tangential_law.h).
//
// Normal reaction. The radial solve gives each contact element's radial force f_r <= 0
// (the multiplier of the ray constraint). A frictionless ground pushes along its normal
// n, so the reaction is N n with N = -f_r / |n . e_r| (its radial component balances the
// net). This is exactly the generalized force -dU/dq of the net's elastic energy U(q)
// under the ray constraints (dt/do = -n / (n . dir) for any smooth surface), so the
// hub sees a conservative force and normal loads off the hub's vertical produce the
// right moment (rolling resistance with damping). The part of N n across the element's
// ray is taken by the element's support directly (not by the tangential net); a
// friction law adds its own tangential forces through the net. |n . e_r| is floored at
// kGrazingCosFloor (normal_reaction.h: rays grazing a surface at more than 78 degrees).
//
// Loads. The rim receives the sum of the ground forces on the contact elements
// (massless tread), applied at the contact points; the moment is about the hub centre
// (the thesis's summation, §3.2 end). In each direction the scalar sum of the net-
// carried ground forces equals the sum of radial-beam forces over the net (the
// connecting beams' Laplacians sum to zero), up to the truncation tolerance.
//
// Damping (optional): a Kelvin-Voigt damper c on each radial beam, backward Euler in
// the element's radial displacement: k_0 -> k_0 + c / dt, rhs += c / dt u_r(committed).
// Committed state changes only in commit().
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "beamtire/beam_params.h"
#include "beamtire/beam_tyre_state.h"
#include "beamtire/soil_contact.h"
#include "beamtire/stage_timers.h"
#include "beamtire/tangential_law.h"
#include "beamtire/tread_net.h"
#include "contact/ground.h"

namespace bt::beamtire {

// Rim pose and velocity.
struct RimPose {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();       // (m) hub centre
  Eigen::Matrix3d R_WC = Eigen::Matrix3d::Identity();  // wheel frame axes x_C, y_C, z_C
  double phi_rad = 0.0;                                // (rad) spin angle about y_C
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();       // (m/s) hub velocity
  double omega_radps = 0.0;                            // (rad/s) spin rate about y_C
};

struct ContactPatch {
  int n_contact = 0;      // elements in contact
  double length_m = 0.0;  // extent along x_H of the contact points plus one spacing h_c
  double width_m = 0.0;   // extent along y_H plus one spacing h_l
  double load_N = 0.0;    // normal load: ground force along the mean normal
  Eigen::Vector3d p_cop_W = Eigen::Vector3d::Zero();    // centre of pressure (normal-load weighted)
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  // load-weighted mean ground normal
  double loaded_radius_m = 0.0;  // hub centre to centre of pressure (r_ref when free)
};

struct BeamResult {
  // Wrench on the rim at the hub centre, world axes.
  Eigen::Vector3d F_W = Eigen::Vector3d::Zero();  // (N)
  Eigen::Vector3d M_W = Eigen::Vector3d::Zero();  // (N m)
  // The same in TYDEX W at the centre of pressure: x_H = normalize(y_C x n), z_H = n.
  Eigen::Matrix3d R_WH = Eigen::Matrix3d::Identity();  // columns x_H, y_H, z_H
  Eigen::Vector3d F_H = Eigen::Vector3d::Zero();
  Eigen::Vector3d M_H = Eigen::Vector3d::Zero();
  ContactPatch patch;
  // Largest radial compression of a contact element (m). Beyond the beam length
  // r_ref - r_rim the tip would be inside the rim: the model no longer applies.
  double max_deflection_m = 0.0;
  // Work counters of this evaluation.
  int rays = 0;               // rays cast
  int sectors = 0;            // wheel sectors culled with Ground::may_touch
  bool ray_window = false;    // the rays started from the last candidates' window
  int candidates = 0;         // elements whose ray meets the ground within r_ref
  int window_columns = 0;     // columns in the radial solve
  int windows_kept = 0;       // solve windows kept from the last ones (radial, tangential)
  int sweeps = 0;             // line Gauss-Seidel sweeps of the radial solve
  long clean_skipped = 0;     // clean column relaxations and free runs the net solves skipped
  int tangential_solves = 0;  // tangential net solves a friction law requested
  int tangential_reused = 0;  // of which answered by scaling the last solution
  // On soil: normal-force weighted mean sinkage of the contact elements below the
  // undisturbed surface (m); 0 on rigid ground.
  double sinkage_m = 0.0;
  // On soil: how far the rim, along the deepest contact element's ray, is below the
  // undisturbed surface (m; <= 0 while the soil bears on the tread only).
  double rim_sinkage_m = -1e300;
};

// d(F_x, F_y, F_z, T_spin) / d(x, y, z, phi): world force components and torque about
// y_C, hub position and spin angle. From the contact set's stiffness (the net
// restricted to the contact elements, A_CC, plus c/dt) and the local ground planes;
// exact for fixed contact set up to the Schur-complement boundary term, which a Newton
// iteration does not need.
struct BeamJacobian {
  Eigen::Matrix4d dQ_dq = Eigen::Matrix4d::Zero();
  Eigen::Matrix4d dQ_dv = Eigen::Matrix4d::Zero();  // only from a tangential law
};

class BeamTyre {
 public:
  explicit BeamTyre(const BeamTyreParams& p);
  ~BeamTyre();
  BeamTyre(const BeamTyre&) = delete;
  BeamTyre& operator=(const BeamTyre&) = delete;

  const BeamTyreParams& params() const { return p_; }
  int n_circ() const { return p_.n_circ; }
  int n_lat() const { return p_.n_lat; }
  int size() const { return lay_.n; }

  // Not owned; null for frictionless contact.
  void set_tangential_law(TangentialLaw* law) { law_ = law; }
  // Deformable soil (not owned; null: rigid ground). The ground passed to evaluate()
  // is then the soil's undisturbed surface, used to find the candidate elements; the
  // soil's state changes only in commit().
  void set_soil(terrain::SoilGrid* grid);
  const SoilContact* soil() const { return soil_.get(); }
  // How far along its ray an element looks for the ground (fixed within a step).
  double soil_reach_m() const {
    return p_.r_ref_m + (soil_ ? p_.h_circ_m() + soil_->grid().max_heap_m() : 0.0);
  }
  // Soil state of contact element e of the last evaluation (soil only).
  const SoilContact::ElementState& soil_state(int e) const {
    return soil_state_[static_cast<std::size_t>(e)];
  }

  // Equilibrium for a trial state; does not change committed state. dt_s = 0: static.
  const BeamResult& evaluate(const RimPose& pose, const contact::Ground& ground, double dt_s,
                             BeamJacobian* jac = nullptr);
  // dQ/dq, dQ/dv at the state of the last evaluate() (its pose, contact set and
  // friction state), without evaluating again: a Newton iteration asks for it only when
  // it forms a new matrix. Throws std::logic_error before any evaluation.
  void jacobian(BeamJacobian& jac);
  // Accepts the step ending at `pose` and commits damper and friction history. When
  // `pose` is the last evaluated one (the rig's Newton loop ends on the accepted state)
  // the last evaluation is committed as it is; otherwise it re-evaluates first.
  void commit(const RimPose& pose, const contact::Ground& ground, double dt_s);
  const BeamResult& result() const { return last_.res; }

  // Element state of the last evaluation (0 outside the solved window).
  double u_m(Dir d, int e) const { return el_.u[static_cast<int>(d)][static_cast<std::size_t>(e)]; }
  // Ground force on element e (world; zero unless in contact): the normal reaction
  // N_e n_e plus the tangential forces set by a friction law.
  Eigen::Vector3d ground_force_W(int e) const;
  // Its components along the element's e_theta / e_z / e_r (N); F_r <= 0.
  double force_N(Dir d, int e) const;
  // Compressive normal reaction N_e >= 0 along the ground normal (see file comment).
  double normal_force_N(int e) const;
  // The part of the ground force carried by the net in direction d (N): the radial
  // obstacle reaction (d = r, equal to force_N(r)) or the friction law's tangential
  // force (d = theta, z).
  double net_force_N(Dir d, int e) const {
    return el_.f[static_cast<int>(d)][static_cast<std::size_t>(e)];
  }
  bool in_contact(int e) const { return el_.contact[static_cast<std::size_t>(e)] != 0; }
  // Everything an output row needs, with one evaluation of the element frame. F and
  // F_W are the same vector (ground_force_W) in element and world axes; p_W is where
  // it acts (the ray point hub + z_j y_C + (r_ref + u_r) e_r, the arm of sum_wrench),
  // so the rows' F_W sum to the hub force and (p_W - hub) x F_W to its moment.
  struct ElementOut {
    Eigen::Vector3d tip_W;  // (m) deformed tip
    double u[3];            // (m) u_theta, u_z, u_r
    double F[3];            // (N) ground force along e_theta, e_z, e_r
    Eigen::Vector3d u_W;    // (m) displacement u_theta e_theta + u_z e_z + u_r e_r
    Eigen::Vector3d F_W;    // (N) ground force, world axes
    Eigen::Vector3d p_W;    // (m) contact point (ray point; also for free elements)
    double pressure_Pa;     // normal reaction N_e / (h_circ h_lat)
    bool contact;
    // On soil (0 elsewhere): sinkage below the undisturbed surface and the
    // Janosi-Hanamoto shear displacement j.
    double sinkage_m = 0.0, shear_disp_m = 0.0;
  };
  void element_out(int e, ElementOut& o) const;
  // Radial-beam force on the rim from element e (N, along e_r): k_0 u_r + c du_r/dt.
  double radial_beam_force_N(int e) const;
  // Element unit vectors (world) and deformed tip position for the last pose.
  void frame_W(int e, Eigen::Vector3d& e_r, Eigen::Vector3d& e_theta, Eigen::Vector3d& e_z) const {
    column_axes(static_cast<std::size_t>(e / p_.n_lat), last_.pose.R_WC.col(0),
                last_.pose.R_WC.col(2), e_r, e_theta);
    e_z = last_.pose.R_WC.col(1);
  }
  // e_r and e_theta (world) of column i at the last spin angle, for the rim axes x_C, z_C
  // (a loop over many elements passes the axes read once).
  void column_axes(std::size_t i, const Eigen::Vector3d& x_C, const Eigen::Vector3d& z_C,
                   Eigen::Vector3d& e_r, Eigen::Vector3d& e_theta) const {
    const double c = lay_.cos0[i] * last_.cphi - lay_.sin0[i] * last_.sphi;
    const double s = lay_.sin0[i] * last_.cphi + lay_.cos0[i] * last_.sphi;
    e_r = c * x_C - s * z_C;
    e_theta = -s * x_C - c * z_C;
  }
  Eigen::Vector3d tip_W(int e) const;
  const RimPose& last_pose() const { return last_.pose; }
  // Contact elements of the last evaluation (global indices).
  const std::vector<int>& contact_elements() const { return last_.contact_list; }

  // Wall time per stage, summed over every evaluation since construction.
  const StageTimes& stage_times() const { return stages_; }

  // Bytes of per-element state allocated (all arrays sized with the net), divided by
  // nothing: the caller divides by size().
  std::size_t state_bytes() const;

 private:
  class Tangential;  // implements TangentialSolve
  void find_candidates(const RimPose& pose, const contact::Ground& ground);
  // The first sectors of find_candidates' culling on cand_.sector_stack: the ray window
  // and the two arcs beside it when BeamTyreParams::ray_window allows, else the ring in
  // eighths; popped in increasing column order. Returns whether the window is used.
  bool seed_sectors(double phi_rad);
  // The ring hull of the candidate columns (cand_.win_*), for the next evaluation.
  void keep_ray_window(double phi_rad);
  // World box of the rays of columns [a, b) at the fan's pose (cand_.fan).
  contact::Aabb sector_box(int a, int b, double phi_rad) const;
  void clear_stale(const ColumnWindow& old_w, const ColumnWindow& new_w, int dir);
  void solve_radial(double dt_s);
  // soil_state_ of the contact elements after the radial solve on soil.
  void soil_states();
  static constexpr long kSoilStateBlock = 512;  // contact elements per block of soil_states
  // Fills cf_ for the contact list.
  void contact_frames();
  void sum_wrench(const RimPose& pose);
  // The pieces of sum_wrench's team: chunk ch of the wrench sums, their combination (on
  // the leader; false when non-finite), chunk ch of the patch extent and its combination.
  void sum_wrench_chunk(const RimPose& pose, const Eigen::Vector3d& y_C, long ch);
  bool combine_wrench(const RimPose& pose);
  void patch_extent_chunk(const RimPose& pose, const Eigen::Vector3d& y_C, long ch);
  void combine_patch_extent();
  // The net is large enough for the parallel stages (BeamTyreParams::parallel_min_elements).
  bool big() const { return lay_.n >= p_.parallel_min_elements; }
  // An evaluation runs its stages in one parallel region (parallel::evaluation): a large
  // tyre with a team available.
  bool one_region() const { return parallel::use_team(big(), 2); }
  // Adds contact element e's ground force and moment about the hub, and its weight in
  // the centre of pressure and mean normal.
  // (Inlined: called per contact element in the hot loops.)
  [[gnu::always_inline]] inline void add_wrench_term(const RimPose& pose,
                                                     const Eigen::Vector3d& y_C, std::size_t k,
                                                     int e, Eigen::Vector3d& F, Eigen::Vector3d& M,
                                                     Eigen::Vector3d& cop, Eigen::Vector3d& nsum,
                                                     double& wsum) const;
  // Patch summary (centre of pressure, TYDEX W frame and loads) from last_.res's
  // wrench and the normal-load-weighted sums.
  void sum_patch(const RimPose& pose, const Eigen::Vector3d& cop, const Eigen::Vector3d& nsum,
                 double wsum);
  // The stages of evaluate() after its pose checks (inside the evaluation's team on a
  // large tyre), each timed on `clock`.
  void evaluate_stages(const RimPose& pose, const contact::Ground& ground, double dt_s,
                       BeamJacobian* jac, StageClock& clock);
  void jacobian(const RimPose& pose, BeamJacobian& jac);
  // b_e = dd_e/dq (jac_.b) of contact element k (of the contact list): how its ray's
  // penetration moves with the hub.
  void ray_gradient(const Eigen::Vector3d& y_C, long k);
  void jacobian_soil(const RimPose& pose, BeamJacobian& jac);
  void sweep_soil_jacobian(double* X) const;
  void soil_jacobian_prep(const RimPose& pose, std::size_t k);
  void soil_jacobian_row(const RimPose& pose, std::size_t k);
  void add_soil_jacobian_term(const RimPose& pose, std::size_t k, Eigen::Matrix4d& J,
                              Eigen::Matrix4d& Jv);
  Eigen::Vector4d soil_ds_dq(std::size_t k) const;
  double soil_dNv_dphi(const RimPose& pose, std::size_t k) const;
  // Adds the change of the tangential forces' spin-torque lever (du_dq: du_r/dq per
  // element, the first 4 of every `stride`, times sign).
  void add_tangential_lever_jacobian(const double* du_dq, int stride, double sign,
                                     Eigen::Matrix4d& J) const;
  // Adds the terms of contact element k (of the contact list) to dQ/dq (jac_.b filled for the
  // contact set).
  [[gnu::always_inline]] inline void add_jacobian_term(const Eigen::Vector3d& y_C, std::size_t k,
                                                       Eigen::Matrix4d& J) const;

  // Casts the ray batch and lists its candidates (in ray order).
  void flush_rays(const contact::Ground& ground);
  // Rigid ground, in blocks of parallel::kRayBlock rays: cast block b and count its hits
  // (-1: an invalid hit), turn the counts into offsets (false: some block was invalid),
  // write block b's candidates at its offset.
  void cast_ray_block(const contact::Ground& ground, long b);
  bool place_ray_blocks();
  void add_ray_block(long b);
  // Soil, in blocks of parallel::kRayBlock rays over a team: cast each block and set its
  // candidates' own soil terms (soil_ray: ray k), list the candidates in ray order (on the
  // leader; false: some ray's hit was invalid), build the spans they queued.
  void flush_soil_rays(const contact::Ground& ground);
  SoilRay soil_ray(std::size_t k);
  bool list_soil_candidates();

  // The last evaluation: its pose (and cos, sin of the spin angle), step, result and
  // contact set.
  struct Evaluation {
    RimPose pose;
    double cphi = 1.0, sphi = 0.0;
    double dt_s = -1.0;
    bool evaluated = false;
    BeamResult res;
    std::vector<int> contact_list;  // contact elements (global indices)
  };

  // Fixed by the parameters.
  const BeamTyreParams p_;
  const TyreLayout lay_;
  // Solver and collaborators.
  TreadNet net_;
  TangentialLaw* law_ = nullptr;
  std::unique_ptr<Tangential> tangential_;
  std::unique_ptr<SoilContact> soil_;
  std::vector<SoilContact::ElementState> soil_state_;  // per element, contact ones valid
  // The rim pose of the last commit on soil: the soil footprints of a step are built on it
  // (so they depend on committed state only, whatever poses Newton tries).
  // Before the first commit the first evaluated pose stands in (provisional), so Newton's
  // first step also sees fixed footprints; the first commit rebuilds them on its own pose.
  RimPose soil_pose_;
  bool soil_pose_valid_ = false;
  bool soil_pose_provisional_ = false;
  // Mutable state of the evaluations.
  ElementFields el_;
  CandidateSet cand_;
  SolveWindows win_;
  JacobianScratch jac_;
  ContactFrames cf_;
  ChunkSums sums_;
  Evaluation last_;
  StageTimes stages_;
};

}  // namespace bt::beamtire
