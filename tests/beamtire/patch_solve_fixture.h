// A contact set for the friction law's helpers, shared by the tests that hand one to them
// directly (no tyre behind it).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "beamtire/tangential_law.h"

namespace bt::beamtire {

// A contact set handed to the friction law's helpers directly: full columns c0 .. c1 of the
// net, every element loaded with 10 N on the level plane z = 0 under a hub at height h.
class PatchSolve final : public TangentialSolve {
 public:
  PatchSolve(int nl, int c0, int c1, double h) : hub_(0.0, 0.0, h) {
    for (int i = c0; i <= c1; ++i)
      for (int j = 0; j < nl; ++j) {
        ContactElement c;
        c.element = i * nl + j;
        c.i = i;
        c.j = j;
        c.normal_N = 10.0;
        c.p_W = Eigen::Vector3d(0.001 * (i - c0), 0.01 * j, 0.0);
        c.e_r_W = -Eigen::Vector3d::UnitZ();
        c.e_theta_W = Eigen::Vector3d::UnitX();
        c.e_z_W = Eigen::Vector3d::UnitY();
        c.normal_W = Eigen::Vector3d::UnitZ();
        c.v_W.setZero();
        el_.push_back(c);
      }
  }
  int count() const override { return static_cast<int>(el_.size()); }
  const ContactElement& element(int k) const override { return el_[static_cast<std::size_t>(k)]; }
  const Eigen::Vector3d& hub_p_W() const override { return hub_; }
  const Eigen::Vector3d& hub_v_W() const override { return zero_; }
  double omega_radps() const override { return 0.0; }
  double dt_s() const override { return 0.0; }
  double r_ref_m() const override { return 0.3; }
  double committed_u(Dir, int) const override { return 0.0; }
  void solve(Dir, const TangentialMode*, const double*, double*, double*) override {}
  double force_N(Dir, int) const override { return 0.0; }
  double u_m(Dir, int) const override { return 0.0; }

 private:
  std::vector<ContactElement> el_;
  Eigen::Vector3d hub_, zero_ = Eigen::Vector3d::Zero();
};

}  // namespace bt::beamtire
