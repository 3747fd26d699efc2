// What the friction laws share about the contact patch: its mean normal and loaded
// radius, and a cheap estimate of the net's stiffness seen by a set of elements with
// prescribed displacement (for the Jacobian handed to the rig's Newton iterations).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "beamtire/beam_params.h"
#include "beamtire/tangential_law.h"

namespace bt::beamtire {

struct PatchFrame {
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  // normal-force weighted ground normal
  Eigen::Vector3d y_C = Eigen::Vector3d::UnitY();  // spin axis
  double loaded_radius_m = 0.0;                    // hub height above the contact points along n_W
  double load_N = 0.0;                             // sum of the elements' normal forces
};

// s.count() must be > 0. The weighted sums run in chunks of parallel::kSumChunk elements
// (each in element order, then the chunks in order), over a team when `big` (the net
// reaches BeamTyreParams::parallel_min_elements): the same bits for any thread count.
// The sums come from s.contact_sums() when s has them.
PatchFrame patch_frame(const TangentialSolve& s, bool big = false);
// s.contact_sums(), else the sums computed as described there (over a team when `big`).
ContactSums contact_sums(const TangentialSolve& s, bool big = false);
// d(loaded_radius_m)/dq, q = (x, y, z, phi), for a Jacobian. On rigid ground the contact
// points stay on the surface: (n_W, 0). On soil they move with the elements' u_r
// (ContactElement::du_r_dq) and the weights with dN_dq; with the normal-weighted mean
// contact point p and W = sum N_k: dr/dq = -(1/W) sum_k [N_k (e_r . n) du_r,k/dq +
// N_k r_k (e_theta . n) e_phi + ((p_k - p) . n) dN_k/dq], r_k = r_ref + u_r,k.
Eigen::Vector4d loaded_radius_gradient(const TangentialSolve& s, const PatchFrame& f);

// Row sums of the net's Schur complement on a set S of contact elements with prescribed
// tangential displacement, i.e. the ground force on each member when every member is
// displaced by 1 m: k_0 plus, for each link to an element outside S, k_link (1 - lambda),
// lambda the displacement of that free neighbour, taken from the semi-infinite chain
// (cosh a = 1 + k_0 / (2 k_link), lambda = e^-a). Exact for a member surrounded by
// members; within ~10 % for the patch edges with the thesis stiffnesses (tested).
class UniformResponse {
 public:
  explicit UniformResponse(const BeamTyreParams& p);
  // in_set[k], k over contact elements; writes rho[k] (N/m), 0 for non-members. If
  // `transmit` is not null, it receives for each non-member the fraction of a change of
  // its prescribed force that reaches the rim, (k_0 + sum_free k_link (1 - lambda)) /
  // (k_0 + sum_free k_link (1 - lambda) + sum_members k_link): the rest is taken by the
  // ground under the members it pulls (1 for members).
  void compute(const TangentialSolve& s, Dir d, const std::uint8_t* in_set, double* rho,
               double* transmit = nullptr);
  // Both directions for the same set in one pass over the contact elements (the same
  // numbers as two compute calls); rho[d] null: direction d skipped. The result depends
  // only on the contact elements, the set and which outputs are asked for: when those are
  // the last call's, its result is copied instead of computed again.
  void compute_both(const TangentialSolve& s, const std::uint8_t* in_set, double* const rho[2],
                    double* const transmit[2]);
  // Calls answered from the last result (for the tests).
  long reused() const { return reused_; }

 private:
  int nc_, nl_;
  bool big_;  // the net reaches BeamTyreParams::parallel_min_elements
  DirectionStiffness k_[2];
  double edge_c_[2], edge_l_[2];    // k_link (1 - lambda) per direction
  std::vector<std::uint8_t> flag_;  // per element, zero between calls
  // The last call: its contact elements, set, requested outputs (bit 2 d: rho[d], bit
  // 2 d + 1: transmit[d]) and results.
  struct Last {
    std::vector<int> elem;
    std::vector<std::uint8_t> in_set;
    int asked = -1;  // -1: none yet
    std::vector<double> rho[2], transmit[2];
  } last_;
  long reused_ = 0;
  bool same_as_last(const TangentialSolve& s, const std::uint8_t* in_set, int asked) const;
  void compute_fresh(const TangentialSolve& s, const std::uint8_t* in_set, double* const rho[2],
                     double* const transmit[2]);
};

// Distance of contact element c's ground point from the spin axis (its lever arm for the
// spin torque).
double lever_m(const TangentialSolve& s, const ContactElement& c);

// Per-element working arrays that every Coulomb-limited law keeps for its tangential
// solves, indexed by global element (0: theta, 1: z). Sized once with the net.
struct TangentialScratch {
  std::vector<TangentialMode> mode[2];
  std::vector<double> value[2], force[2];
  std::vector<double> resp[2];      // (N/m) dF_k / dU for the Jacobian
  std::vector<double> dir[2];       // sliding force direction (theta, z) per element
  std::vector<double> transmit[2];  // share of a sliding force change reaching the rim
  std::vector<std::uint8_t> stuck, sliding;

  explicit TangentialScratch(std::size_t n) {
    for (int d = 0; d < 2; ++d) {
      mode[d].assign(n, TangentialMode::displacement);
      value[d].assign(n, 0.0);
      force[d].assign(n, 0.0);
      resp[d].assign(n, 0.0);
      dir[d].assign(n, 0.0);
      transmit[d].assign(n, 1.0);
    }
    stuck.assign(n, 1);
    sliding.assign(n, 0);
  }
};

// Jacobian pieces common to the laws (Q = (F_x, F_y, F_z, T_spin), q = (x, y, z, phi)):
//  - the element frames turn with phi, de_theta/dphi = -e_r: dF/dphi = -sum f_theta e_r;
//  - an element sliding with mu F_n along (dir_theta, dir_z) follows its normal force,
//    dF_n/dq = k_r,axial dd/dq with d the penetration along the ray (dd/dx = n / (n . e_r),
//    dd/dphi = t (n . e_theta) / (n . e_r); the radial neighbours are 50x softer in the
//    thesis net), of which the fraction transmit[d][k] (UniformResponse) reaches the rim.
void add_frame_rotation_jacobian(const TangentialSolve& s, Eigen::Matrix4d& dQ_dq);
// On soil: a sliding element's Janosi-Hanamoto limit grows with its shear displacement
// j, which grows by |horizontal v_W| dt over the step: dL/dv = dL/dj dt d|v_t|/dv, with
// v_W = v_hub + omega y_C x (p - hub); and the limit follows the normal force, whose
// viscous part depends on (v_z, omega) (ContactElement::dN_dv). Adds those rate terms to
// dQ/dv.
void add_soil_shear_rate_jacobian(const TangentialSolve& s, const std::uint8_t* sliding,
                                  const double* dir_theta, const double* dir_z,
                                  const double* transmit_theta, const double* transmit_z,
                                  Eigen::Matrix4d& dQ_dv);
void add_sliding_load_jacobian(const TangentialSolve& s, const std::uint8_t* sliding,
                               const double* dir_theta, const double* dir_z,
                               const double* transmit_theta, const double* transmit_z, double mu,
                               double k_r_axial_Npm, Eigen::Matrix4d& dQ_dq);
// What every Coulomb-limited law adds after its own stick terms: the frame rotation and,
// when some element slides, the sliding-load and the soil shear-rate terms above.
void add_shared_law_jacobian(const TangentialSolve& s, const TangentialScratch& w, bool any_sliding,
                             double mu, double k_r_axial_Npm, Eigen::Matrix4d& dQ_dq,
                             Eigen::Matrix4d& dQ_dv);

}  // namespace bt::beamtire
