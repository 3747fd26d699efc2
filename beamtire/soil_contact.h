// The beam tyre on deformable soil (docs/soil.md): each contact element is held by the
// soil columns under its footprint instead of a rigid obstacle.
//
// Footprint. Element e covers h_c x h_l of tread (h_c = 2 pi r_ref / N_c, h_l = b / N_l),
// laid horizontally at its tip: a rectangle centred where the element's ray is at the
// element's tip was at the last commit (or where the ray meets the undisturbed surface
// for an element entering contact), long sides along the horizontal projections of
// e_theta and the spin axis. It is sampled at m_c x m_l points (m = ceil(h / cell_m),
// at most 16), each carrying area h_c h_l / (m_c m_l) and reading the column under it,
// so elements smaller and larger than the soil cells are both covered. Samples with the
// same undisturbed height and plastic sinkage are merged (one pressure evaluation).
//
// Reaction. With the tip at height z(u) = o_z + (r_ref + u) e_r,z, sample g has sinkage
// s_g = z0_g - z(u) and pressure p_g (terrain/soil_law.h) plus the viscous term
// min(R max(0, -v_z), K_e (s_g - s_p)) while it is loaded (v_z the vertical velocity of
// the element's rim-fixed point: the term resists sinking and builds up over the
// column's elastic compression, so it never jumps); the vertical normal force is N(u) = sum_g A_g
// p_g. The net sees its radial component: the soil node's reaction g(u) = -e_r,z N(u)
// (NodeReaction). Elements whose ray is flatter than 78 degrees from the vertical (|e_r,z| < 0.2)
// do not bear on the vertical columns.
//
// Shear. Element e's tangential force is limited to the Janosi-Hanamoto strength
// (c A + N tan phi)(1 - exp(-j / K)), j the slip distance accumulated since it entered
// contact (|tangential velocity of its rim-fixed point| dt per step, as SCM does).
//
// State. The soil changes only in commit(): every loaded sample on the yield branch
// moves its column's plastic sinkage to s - p / K_e (a column under several samples
// takes their mean: choose cell_m no larger than the element spacing for sharp ruts);
// j and the footprint centres are committed per element.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "beamtire/beam_params.h"
#include "beamtire/tread_net.h"
#include "terrain/soil_grid.h"

namespace bt::beamtire {

// One candidate element's geometry for this evaluation.
struct SoilElementGeom {
  int element = 0;
  Eigen::Vector3d origin_W;   // ray origin (axis point of the element's layer)
  Eigen::Vector3d e_r_W;      // ray direction (outward radial)
  Eigen::Vector3d e_theta_W;  // circumferential direction
  double t_hit_m = 0.0;       // where the ray meets the undisturbed surface
  double v_z_mps = 0.0;       // vertical velocity of the element's rim-fixed point
  double v_t_mps = 0.0;       // its speed along the ground (horizontal)
};

class SoilContact final : public NodeReaction {
 public:
  SoilContact(const BeamTyreParams& p, terrain::SoilGrid& grid);

  const terrain::SoilGrid& grid() const { return grid_; }
  double bekker_b_m() const { return b_m_; }

  // Starts an evaluation: forgets the previous candidate set.
  void begin(double dt_s);
  // Adds a candidate (must have e_r,z <= -0.2); returns false if it cannot bear on the
  // columns (then it is not a soil node).
  bool add(const SoilElementGeom& g);

  // NodeReaction: g(u) = -e_r,z N(u).
  double reaction(int e, double u_m, double& dg_du) const override;

  // After the solve, for element e in contact with radial displacement u:
  struct ElementState {
    double normal_N = 0.0;         // vertical normal force
    double dN_ds = 0.0;            // (N/m) its slope against the sinkage
    double sinkage_m = 0.0;        // footprint-mean sinkage below the undisturbed surface
    double pressure_Pa = 0.0;      // normal force over the footprint area h_c h_l
    double shear_disp_m = 0.0;     // j of this evaluation
    double shear_limit_N = 0.0;    // Janosi-Hanamoto limit
    double shear_dlimit_dN = 0.0;  // its slope against N
    double shear_dlimit_dj = 0.0;  // (N/m) its slope against j
    double loaded_area_m2 = 0.0;   // footprint area carrying the full viscous term
    double contact_area_m2 = 0.0;  // footprint area with positive pressure
  };
  ElementState state(int e, double u_m) const;
  double e_rz(int e) const { return erz_[static_cast<std::size_t>(e)]; }
  double damping_Pa_s_per_m() const { return grid_.params().damping_Pa_s_per_m; }
  // Viscous pressure of candidate e in this evaluation (Pa): R max(0, -v_z), v_z the
  // sinking speed of its rim-fixed point; 0 while that point rises.
  double viscous_pressure_Pa(int e) const { return pd_[static_cast<std::size_t>(e)]; }
  double tip_height_m(int e, double u_m) const {
    const auto k = static_cast<std::size_t>(e);
    return oz_[k] + (r_ref_ + u_m) * erz_[k];
  }

  // Commits the accepted step: `contact` lists the contact elements, u_r their radial
  // displacements (indexed by element), patch_b_m the smaller patch dimension.
  void commit(const std::vector<int>& contact, const double* u_r, double patch_b_m);

  std::size_t state_bytes() const;

 private:
  struct Group {
    double z0_m, s_plastic_m, area_m2;
  };
  struct Sample {
    long ix, iy;
    double z0_m;
  };
  const BeamTyreParams p_;
  terrain::SoilGrid& grid_;
  double r_ref_, h_c_, h_l_, area_;
  int m_c_, m_l_;
  double tan_phi_;
  double b_m_;  // Bekker's b: smaller patch dimension of the last accepted step
  double k_;    // Bekker k = k_c / b + k_phi at b_m_
  double dt_ = 0.0;

  // Per element (N): prepared for candidates of this evaluation.
  std::vector<double> oz_, erz_, pd_, vt_;
  std::vector<int> grp_begin_, grp_count_, smp_begin_;
  // Committed per element.
  std::vector<double> j_commit_, cx_commit_, cy_commit_;  // j and footprint centre
  std::vector<Eigen::Vector2d> tip_xy_, dir_xy_;          // ray origin and direction (x, y)
  std::vector<std::uint8_t> was_contact_;
  // Footprint cache: footprints built since the last commit (epoch_) are reused.
  std::vector<std::uint32_t> built_epoch_;
  std::uint32_t epoch_ = 1;
  bool stale_ = true;
  std::vector<int> committed_list_;
  std::vector<int> cands_;
  std::vector<Group> groups_;
  std::vector<Sample> samples_;
  struct Update {
    long ix, iy;
    double target_m, s_m, p_Pa;
  };
  std::vector<Update> updates_;  // commit scratch
  // A loaded column's updates merged (commit scratch over the updates' bounding box).
  struct ColumnUpdate {
    double target_sum_m = 0.0, s_max_m = 0.0, p_max_Pa = 0.0;
    int count = 0;
  };
  std::vector<ColumnUpdate> merged_;
  // Applies one column's merged update to the grid.
  void apply_update(long ix, long iy, const ColumnUpdate& c);
};

}  // namespace bt::beamtire
