// The kinematic friction law with correction factor (thesis eqs 3.19-3.22, docs/friction.md)
// and its Coulomb-capped variant.
//
// Every contact element is displaced from its free-rolling reference by the same angle
// theta - theta_0 = -kappa_c mu kappa (kappa: friction_slip.h; -kappa is the thesis's
// brake slip s, +kappa its drive slip), i.e. by the arc length on the undeformed tread
//     u_theta = -r_ref kappa_c mu kappa,
// and laterally, our extension by the same rule, u_z = -r_ref kappa_c mu s_y. Since
// e_theta points backward at the bottom of a forward-rolling wheel, u_theta < 0 for
// driving gives F_x > 0: the ground force opposes the slip velocity. The net's
// equilibrium with these prescribed displacements gives the forces (displacement mode of
// TangentialSolve). The law is linear in slip and has no memory.
//
// Coulomb cap (law "coulomb"): after the solve, elements with |(F_theta, F_z)| >
// mu F_n slide: their ground force is prescribed as mu F_n along the wheel's slip
// direction (u_theta, u_z) / |u| (Coulomb friction opposes sliding) and the net is
// solved again. Capping an element shifts load to its stuck neighbours (the net is an
// M-matrix), so the sliding set only grows; the loop ends when no stuck element is over
// its cap, after at most count() re-solves (typically 1-3).
#pragma once

#include <cstdint>
#include <vector>

#include "beamtire/friction_params.h"
#include "beamtire/friction_patch.h"
#include "beamtire/friction_slip.h"

namespace bt::beamtire {

class KinematicLaw final : public TangentialLaw {
 public:
  // coulomb_cap: the "coulomb" variant.
  KinematicLaw(const FrictionParams& p, const BeamTyreParams& tyre, bool coulomb_cap);

  void apply(TangentialSolve& s) override;
  void add_jacobian(const TangentialSolve& s, Eigen::Matrix4d& dQ_dq,
                    Eigen::Matrix4d& dQ_dv) const override;

  // Diagnostics of the last apply().
  const WheelSlip& slip() const { return slip_; }
  double u_theta_m() const { return U_[0]; }  // prescribed displacement (m)
  double u_z_m() const { return U_[1]; }
  int sliding_count() const { return n_sliding_; }
  int solves() const { return solves_; }  // net solves (both directions) of the last apply

 private:
  void solve_dir(TangentialSolve& s, int d);
  // One pass of the Coulomb cap (|F| against the cap, per element): the stuck elements
  // beyond it turn to sliding along (dth, dz); returns how many did.
  int cap_pass(const TangentialSolve& s, double dth, double dz);

  FrictionParams p_;
  double r_ref_m_;
  double k_r_axial_;
  double s_tol_m_;  // (m) the net's solver tolerance
  bool cap_;
  bool big_;  // the net reaches BeamTyreParams::parallel_min_elements
  UniformResponse response_;
  WheelSlip slip_;
  double U_[2] = {0.0, 0.0};
  bool active_[2] = {false, false};  // direction solved (U != 0)
  bool exact_[2] = {false, false};   // dF_k/dU is F_k / U (else w_.resp, estimated)
  int n_sliding_ = 0;
  int solves_ = 0;
  // Per contact element (capacity N).
  TangentialScratch w_;     // per-element working arrays
  std::vector<int> added_;  // cap_pass: elements turned to sliding, per thread
};

}  // namespace bt::beamtire
