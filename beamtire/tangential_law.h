// The API through which a friction law (beamtire/friction_*.{h,cpp}) sets the
// tangential (theta: circumferential, z: lateral) conditions of the contact elements.
//
// Per evaluation the beam tyre
//   1. finds the contact set and normal forces (radial obstacle problem),
//   2. if a law is set, calls law.apply(solve) once; the law may call
//      solve.solve(dir, mode, value, force_out, disp_out) as often as it needs
//      (e.g. stick, check the Coulomb cap, switch violators to sliding, solve again):
//        mode[k] == TangentialMode::displacement: element k's tangential displacement
//          u (m, along e_theta or e_z of the element, the thesis's kinematic law
//          u_theta = r (theta - theta_0) = -+ r kappa_c mu s) is prescribed; the net
//          returns the ground force on it in force_out[k];
//        mode[k] == TangentialMode::force: the ground force on element k (N, along
//          e_theta / e_z) is prescribed (Coulomb sliding, mu F_n with sign); the net
//          returns the resulting displacement in disp_out[k];
//      every non-contact element is force-free. The LAST solve() per direction defines
//      the tangential forces used for the rim wrench and the element output; a
//      direction never solved has zero tangential force (frictionless);
//   3. sums the wrench.
// After an accepted step the tyre calls law.commit(solve) with the committed state, the
// place to store stick points and sliding history (never in apply(): apply() is called
// with Newton trial states).
//
// Contact elements are listed in a stable order within one evaluation (k = 0..count-1);
// element(k).element is the global index e = i * N_l + j, which is what a law should key
// its per-element history on (elements keep their index as the wheel turns).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "beamtire/beam_params.h"

namespace bt::beamtire {

enum class TangentialMode : std::uint8_t { force = 0, displacement = 1 };

// Read-only description of one contact element for the law.
struct ContactElement {
  int element = 0;            // global index e = i * N_l + j
  int i = 0, j = 0;           // circumferential and lateral index
  double normal_N = 0.0;      // (N) compressive normal force, >= 0 (along -e_r)
  double psi_rad = 0.0;       // (rad) current angular position (reference angle + spin)
  Eigen::Vector3d p_W;        // (m) contact point: the element's ray meets the ground
  Eigen::Vector3d e_r_W;      // outward radial unit vector of the element
  Eigen::Vector3d e_theta_W;  // circumferential unit vector (direction of positive spin)
  Eigen::Vector3d e_z_W;      // lateral unit vector (spin axis)
  Eigen::Vector3d normal_W;   // ground surface normal at the contact point
  Eigen::Vector3d v_W;        // (m/s) velocity of the element's rim-fixed reference point
  // On deformable soil: the Janosi-Hanamoto limit of the tangential force (N), which
  // replaces the law's mu F_n both as the cap and as the sliding force, its slope
  // against F_n, and the element's normal stiffness (N/m, beam and soil in series).
  // Negative limit on rigid ground (the law's own Coulomb cap applies).
  double shear_limit_N = -1.0;
  double shear_dlimit_dN = 0.0;
  double shear_dlimit_dj = 0.0;  // (N/m) slope against the shear displacement j, which
                                 // grows by |horizontal v_W| dt over the step
  double normal_k_Npm = 0.0;
  // On soil, when the rig asks for a Jacobian: dN/dq of this element's normal force,
  // q = (x, y, z, phi), from the soil Jacobian's contact-set solve (set before the law's
  // add_jacobian; zero otherwise).
  Eigen::Vector4d dN_dq = Eigen::Vector4d::Zero();
  // ... and du_r/dq of its radial displacement (so of its lever r_ref + u_r and its
  // contact point hub + z_j e_z + (r_ref + u_r) e_r); zero otherwise.
  Eigen::Vector4d du_r_dq = Eigen::Vector4d::Zero();
  // ... and dN/d(v_z, omega) of its normal force (the soil's viscous pressure).
  Eigen::Vector2d dN_dv = Eigen::Vector2d::Zero();
  bool on_soil() const { return shear_limit_N >= 0.0; }
};

// The normal-force weighted sums over the contact set: sum N_k normal_W, sum N_k p_W and
// sum N_k, each summed in chunks of parallel::kSumChunk elements (in element order) and
// the chunks in order from zero (the numbers patch_frame computes).
struct ContactSums {
  Eigen::Vector3d n_W = Eigen::Vector3d::Zero(), p_W = Eigen::Vector3d::Zero();
  double w_N = 0.0;
};

// Everything the law can see and do during one evaluation.
class TangentialSolve {
 public:
  virtual ~TangentialSolve() = default;
  virtual int count() const = 0;
  virtual const ContactElement& element(int k) const = 0;
  // The contact set's ContactSums when the solve summed them while describing the set
  // (the beam tyre does, in the same pass), else null: patch_frame sums them itself.
  virtual const ContactSums* contact_sums() const { return nullptr; }
  // Hub state of this evaluation.
  virtual const Eigen::Vector3d& hub_p_W() const = 0;
  virtual const Eigen::Vector3d& hub_v_W() const = 0;
  virtual double omega_radps() const = 0;
  virtual double dt_s() const = 0;  // 0 for a static evaluation
  virtual double r_ref_m() const = 0;
  // Tangential displacement of any element at the last commit (0 if never in contact
  // or never solved), e.g. to continue a stick displacement.
  virtual double committed_u(Dir d, int element) const = 0;
  // Solves the net in one direction for the current contact set (see the file comment).
  // Arrays have count() entries; force_out / disp_out may be null.
  virtual void solve(Dir d, const TangentialMode* mode, const double* value, double* force_out,
                     double* disp_out) = 0;
  // Results of the last solve() in direction d for contact element k (0 if none yet).
  virtual double force_N(Dir d, int k) const = 0;
  virtual double u_m(Dir d, int k) const = 0;
};

class TangentialLaw {
 public:
  virtual ~TangentialLaw() = default;
  virtual void apply(TangentialSolve& s) = 0;
  virtual void commit(TangentialSolve& s) { (void)s; }
  // Optional: add the law's contribution to the derivatives of the generalized rim
  // forces Q = (F_x, F_y, F_z, T_spin) (world force, torque about y_C) with respect to
  // q = (x, y, z, phi) and their rates, for the rig's Newton iterations. Called after
  // apply() of the same evaluation when the rig asks for a Jacobian.
  virtual void add_jacobian(const TangentialSolve& s, Eigen::Matrix4d& dQ_dq,
                            Eigen::Matrix4d& dQ_dv) const {
    (void)s;
    (void)dQ_dq;
    (void)dQ_dv;
  }
};

}  // namespace bt::beamtire
