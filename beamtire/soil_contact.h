// The beam tyre on deformable soil (docs/soil.md): each contact element is held by the
// soil columns it owns instead of a rigid obstacle.
//
// Columns and owners. The columns under the wheel are partitioned among the tread
// elements, as SCM's soil nodes each find the one mesh face above them: column c (centre
// x_c, y_c, at the undisturbed height z0_c) belongs to element e when that point lies in
// e's angular sector (within pi / N_c of e's ray, seen from the axis) and lateral strip
// (within h_l / 2 of the layer's mid-plane). The sectors and strips of one rim pose tile
// space, so every column has at most one owner, whether the cells are smaller or larger
// than the elements. At the tread's two edges a column straddling the edge counts with
// the fraction of its width under the tread (the width is then exact at any cell size). The rule is
// evaluated at a step's first evaluation of a continuing element (and every evaluation of an
// entering one) and kept for the step.
//
// Tread surface over a column. Element e's tread is the plane through its tip with normal
// e_r: over (x, y) it lies at z_tip + sigma . ((x, y) - xy_tip), sigma = -e_r,xy / e_r,z its
// slope. The slope and the owners are those of the rim pose of the last commit (before
// the first commit: of the first evaluated pose, and the first commit rebuilds them on its
// own pose), so they are fixed for the step whatever poses Newton tries; the tip moves with u and
// the rim pose, so the column's sinkage
//     s_c = z0_c - sigma . xy_c - H(u, q),   H = z_tip - sigma . xy_tip,
// has ds/du = -(e_r,z - sigma . e_r,xy) (= -1 / e_r,z: the plane moves along its normal).
// The pressure p_c (terrain/soil_law.h) plus the viscous term min(R max(0, -v_z),
// K_e (s_c - s_p)) while loaded (v_z the vertical velocity of the element's tip point: the
// term resists sinking and builds up over the column's elastic compression, so it never
// jumps) acts on the column's area (the bearing area is the horizontal projection) and
// on its owner: N(u) = sum_c p_c A_c, vertical; the net sees the radial component, the
// soil node's reaction g(u) = -e_r,z N(u) (NodeReaction). Elements whose ray is flatter
// than 78 degrees from the vertical (|e_r,z| < 0.2) do not bear on the vertical columns.
//
// Shear. The Janosi-Hanamoto displacement j belongs to the column: each accepted step
// adds the slip speed of the owner's tread point (its velocity relative to the soil, in
// the tread plane) times dt to every loaded column; a column that is not loaded at an
// accepted step has j reset to 0. Element e's tangential force is limited to
// sum_c cell^2 (c + p_c tan phi)(1 - exp(-j_c / K)).
//
// State. The soil changes only in commit(): every loaded column on the yield branch
// moves its plastic sinkage to s - p / K_e (one owner per column: no averaging); with
// bulldozing the volume so displaced is heaped around the contact (soil_bulldozing.h).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "beamtire/beam_params.h"
#include "beamtire/tread_net.h"
#include "terrain/soil_bulldozing.h"
#include "terrain/soil_grid.h"

namespace bt::beamtire {

// One candidate element's geometry for this evaluation.
struct SoilElementGeom {
  int element = 0;
  Eigen::Vector3d origin_W;   // ray origin (axis point of the element's layer)
  Eigen::Vector3d e_r_W;      // ray direction (outward radial)
  Eigen::Vector3d e_theta_W;  // circumferential direction
  Eigen::Vector3d e_lat_W;    // spin axis: the layer's strip is +- h_l / 2 along it from origin_W
  bool edge_neg = false;      // the strip's side at -h_l / 2 is the tread's edge
  bool edge_pos = false;      // the strip's side at +h_l / 2 is the tread's edge
  // The same frame at the last committed pose (has_ref): footprints are built on it.
  bool has_ref = false;
  Eigen::Vector3d ref_origin_W, ref_e_r_W, ref_e_theta_W, ref_e_lat_W;
  double t_hit_m = 0.0;  // where the ray meets the undisturbed surface
  double v_z_mps = 0.0;  // vertical velocity of the element's tip point
  double v_t_mps = 0.0;  // slip speed of the tip point on the soil (in the tread plane)
};

class SoilContact final : public NodeReaction {
 public:
  SoilContact(const BeamTyreParams& p, terrain::SoilGrid& grid);

  const terrain::SoilGrid& grid() const { return grid_; }
  double bekker_b_m() const { return b_m_; }

  // Starts an evaluation: forgets the previous candidate set.
  void begin(double dt_s);
  // The next evaluation builds the footprints afresh (the reference pose changed).
  void rebuild_footprints() { stale_ = true; }
  // Adds a candidate (must have e_r,z <= -0.2); returns false if it cannot bear on the
  // columns (then it is not a soil node).
  bool add(const SoilElementGeom& g);
  // Distance along element e's ray to its tread point: the committed tip for an element
  // that stays in contact, else the unloaded tip (r_ref).
  double tread_point_m(int e) const {
    const auto k = static_cast<std::size_t>(e);
    return was_contact_[k] ? r_ref_ + u_commit_[k] : r_ref_;
  }

  // NodeReaction: g(u) = -e_r,z N(u). The last value per element is kept: the net
  // solve asks again at the same u (a column's next visit starts where its last ended,
  // and the final reactions are taken there). Calls for distinct elements may run
  // concurrently (each writes only its own element's entry).
  double reaction(int e, double u_m, double& dg_du) const override;

  // After the solve, for element e in contact with radial displacement u (means are
  // area-weighted over the element's loaded columns):
  struct ElementState {
    double normal_N = 0.0;         // vertical normal force
    double dN_ds = 0.0;            // (N/m) its slope against the sinkage
    double sinkage_m = 0.0;        // mean sinkage below the undisturbed surface
    double pressure_Pa = 0.0;      // normal force over the area of the owned columns
    double shear_disp_m = 0.0;     // mean j of this evaluation
    double shear_limit_N = 0.0;    // Janosi-Hanamoto limit
    double shear_dlimit_dN = 0.0;  // its slope against N
    double shear_dlimit_dj = 0.0;  // (N/m) its slope against j
    double loaded_area_m2 = 0.0;   // column area carrying the full viscous term
    double contact_area_m2 = 0.0;  // column area with positive pressure
  };
  ElementState state(int e, double u_m) const;
  double e_rz(int e) const { return erz_[static_cast<std::size_t>(e)]; }
  double damping_Pa_s_per_m() const { return grid_.params().damping_Pa_s_per_m; }
  // Viscous pressure of candidate e in this evaluation (Pa): R max(0, -v_z), v_z the
  // sinking speed of its tip point; 0 while that point rises.
  double viscous_pressure_Pa(int e) const { return pd_[static_cast<std::size_t>(e)]; }
  // The tread plane's height H(u) (above, relative to the footprint's reference point) and
  // its slope: s_c = Z_c - H(u) with dH/du = dH_du(e); dH/dq from plane_slope.
  double plane_height_m(int e, double u_m) const {
    const auto k = static_cast<std::size_t>(e);
    return h0_[k] + u_m * hu_[k];
  }
  double dH_du(int e) const { return hu_[static_cast<std::size_t>(e)]; }
  Eigen::Vector2d plane_slope(int e) const {
    const auto k = static_cast<std::size_t>(e);
    return Eigen::Vector2d(sx_[k], sy_[k]);
  }
  // Columns owned by element e in this evaluation.
  int columns_owned(int e) const { return col_count_[static_cast<std::size_t>(e)]; }

  // Commits the accepted step: `contact` lists the contact elements, u_r their radial
  // displacements (indexed by element), patch_b_m the smaller patch dimension.
  void commit(const std::vector<int>& contact, const double* u_r, double patch_b_m);

  std::size_t state_bytes() const;

 private:
  // Neighbouring owned columns across the tread with the same relative height, plastic sinkage and
  // j share one pressure evaluation (rows across a level tread). s_elastic_m: below it the column
  // law is on its elastic branch (no pow needed, terrain::elastic_limit_m).
  struct Group {
    double z0_rel_m, s_plastic_m, j_m, area_m2, s_elastic_m;
  };
  struct Column {
    long ix, iy;
    double z0_rel_m;          // Z_c = z0_c - sigma . (xy_c - ref): the sinkage is Z_c - H(u)
    terrain::SoilCell* cell;  // its state when it was ever loaded (tiles never move), else null
    int group;                // its group (same plastic sinkage, so the same elastic limit)
  };
  const BeamTyreParams p_;
  terrain::SoilGrid& grid_;
  double r_ref_, h_c_, h_l_, cell_area_;
  double tan_half_;  // tan(pi / N_c): the sector half-width
  double tan_phi_;
  double b_m_;  // Bekker's b: smaller patch dimension of the last accepted step
  double k_;    // Bekker k = k_c / b + k_phi at b_m_
  double dt_ = 0.0;

  // Per element (N): prepared for candidates of this evaluation.
  std::vector<double> erz_, pd_, vt_;
  std::vector<double> h0_, hu_;            // plane height H(0) and dH/du
  std::vector<double> sx_, sy_, rx_, ry_;  // plane slope, reference point (fixed per footprint)
  std::vector<int> grp_begin_, grp_count_, col_begin_, col_count_;
  // reaction()'s last u, g and dg/du per element (u NaN: none since add()), and each
  // group's pressure there (commit() at that u takes it instead of evaluating again).
  mutable std::vector<double> memo_u_, memo_g_, memo_dg_;
  struct GroupPressure {
    double p_Pa;
    bool plastic;
  };
  mutable std::vector<GroupPressure> group_p_;
  // Committed per element.
  std::vector<double> u_commit_;
  std::vector<std::uint8_t> was_contact_;
  // Footprint cache: footprints built since the last commit (epoch_) are reused.
  std::vector<std::uint32_t> built_epoch_;
  std::uint32_t epoch_ = 1;
  bool stale_ = true;
  std::vector<int> committed_list_;
  std::vector<int> cands_;
  std::vector<Group> groups_;
  std::vector<Column> columns_;
  // Columns loaded at the last commit (their j is reset if not loaded at the next).
  std::vector<std::pair<long, long>> loaded_;
  std::vector<terrain::SoilCell*> loaded_cells_;  // the same columns' states
  struct Update {
    long ix, iy;
    terrain::SoilCell* cell;  // null: never loaded before (touch() allocates it)
    double target_m, s_m, p_Pa, j_m;
  };
  terrain::SoilGrid::Patch patch_;    // build_footprint scratch: the box's tiles
  std::vector<double> z_row_;         // build_footprint scratch: a row's undisturbed heights
  std::vector<Update> updates_;       // commit scratch
  terrain::SoilBulldozer bulldozer_;  // with [soil] bulldozing: berms around the contact
  std::vector<std::pair<long, long>> released_;  // bulldozing: the previous step's contact
  // Builds element e's owned columns (footprint) from its geometry.
  void build_footprint(const SoilElementGeom& g);
};

}  // namespace bt::beamtire
