// The tangential solve the beam tyre hands to a friction law (tangential_law.h): the
// contact set described to the law, and one net solve per call in a direction, with the
// last solution scaled instead of re-solved while one displacement is prescribed on an
// unchanged contact set. Private to the beam tyre (beam_tyre.cpp, beam_tyre_jacobian.cpp).
#pragma once

#include <cstdint>
#include <vector>

#include "beamtire/beam_tyre.h"

namespace bt::beamtire {

class BeamTyre::Tangential final : public TangentialSolve {
 public:
  explicit Tangential(BeamTyre& t);

  // Describes the current contact set; called after the radial solve.
  void prepare(const RimPose& pose, double dt_s);

  int count() const override { return static_cast<int>(elems_.size()); }
  const ContactElement& element(int k) const override {
    return elems_[static_cast<std::size_t>(k)];
  }
  const ContactSums* contact_sums() const override { return &sums_; }
  // On soil, from the soil Jacobian: dN/dq, du_r/dq and dN/d(v_z, omega) of contact
  // element k.
  void set_soil_gradients(int k, const Eigen::Vector4d& dN_dq, const Eigen::Vector4d& du_r_dq,
                          const Eigen::Vector2d& dN_dv) {
    ContactElement& c = elems_[static_cast<std::size_t>(k)];
    c.dN_dv = dN_dv;
    c.dN_dq = dN_dq;
    c.du_r_dq = du_r_dq;
  }
  const Eigen::Vector3d& hub_p_W() const override { return pose_->p_W; }
  const Eigen::Vector3d& hub_v_W() const override { return pose_->v_W; }
  double omega_radps() const override { return pose_->omega_radps; }
  double dt_s() const override { return dt_; }
  double r_ref_m() const override { return t_.p_.r_ref_m; }
  double committed_u(Dir d, int e) const override {
    return t_.el_.u_commit[static_cast<int>(d)][static_cast<std::size_t>(e)];
  }
  double force_N(Dir d, int k) const override {
    return force_[static_cast<int>(d)][static_cast<std::size_t>(k)];
  }
  double u_m(Dir d, int k) const override {
    return disp_[static_cast<int>(d)][static_cast<std::size_t>(k)];
  }

  void solve(Dir dir, const TangentialMode* mode, const double* value, double* force_out,
             double* disp_out) override;

  bool solved(int d) const { return solved_[d]; }
  // The direction's solution was cleared (not solved this evaluation): nothing to
  // scale next time.
  void forget(int d) {
    last_U_[d] = 0.0;
    window_set_[d] = -1;
  }

 private:
  BeamTyre& t_;
  const RimPose* pose_ = nullptr;
  double dt_ = 0.0;
  std::vector<ContactElement> elems_;
  std::vector<double> force_[2], disp_[2];
  bool solved_[2] = {false, false};
  bool par_ = false;  // the contact-set stages run over a team (see prepare())
  // The contact set's number: it changes when prepare() finds a contact list other than
  // the last one (`list_`, compared and copied by the threads' parts in prepare).
  long set_ = 0;
  std::vector<int> list_;
  std::vector<std::uint8_t> changed_;  // per thread of prepare's team
  ContactSums sums_;                   // of the contact set (prepare)
  std::vector<ContactSums> chunk_sums_;
  // The last solve per direction, when it prescribed one displacement on the whole
  // contact set: that value (0: none) and the contact set.
  double last_U_[2] = {0.0, 0.0};
  std::vector<int> last_set_[2];
  bool same_[2] = {false, false};  // the contact set is last_set_[d] (prepare)
  // The contact set whose columns the direction's window was built from (-1: none).
  long window_set_[2] = {-1, -1};

  // Element k's description and its share of its chunk's sums.
  void describe(long k, const RimPose& pose, ContactSums& chunk);
  // One stage: the window's seeds (when `seeds`) and the node conditions (when
  // `conditions`) of a solve.
  void set_up(const TangentialMode* mode, const double* value, bool seeds, bool conditions);
  // One stage: the contact elements' forces and displacements after a net solve, their
  // nodes freed, and the contact set kept as last_set_[d] when `keep_set`.
  void read_back(int d, const TangentialMode* mode, const double* value, double* force_out,
                 double* disp_out, bool keep_set);

  // The soil's terms of contact element c (global index e).
  void soil_terms(int e, ContactElement& c) const;
  // The common prescribed displacement when every element is displacement-driven to
  // the same value, else 0.
  double uniform_displacement(const TangentialMode* mode, const double* value) const;
  // Scales the last solution of direction d by c (see solve()), exact U on the set, and
  // reads the contact elements back: one stage.
  void scale_last_solution(int d, double c, double U, double* force_out, double* disp_out);
  static constexpr long kScaleColumnBlock = 16;  // window columns per block of the scaling
};

}  // namespace bt::beamtire
