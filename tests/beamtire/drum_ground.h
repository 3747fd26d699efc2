// A ground every ray meets at the same distance: a rigid drum around the tyre squeezing
// all elements by the same amount (a closed form for the radial solve).
#pragma once

#include <cstddef>
#include <string>

#include "contact/ground.h"

namespace bt::beamtire::test {

class DrumGround final : public contact::Ground {
 public:
  explicit DrumGround(double t) : t_(t) {}
  void cast_rays(const contact::Ray* rays, contact::RayHit* hits, std::size_t n) const override {
    for (std::size_t k = 0; k < n; ++k) {
      hits[k] = contact::RayHit{};
      if (t_ <= rays[k].t_max_m) {
        hits[k].t_m = t_;
        hits[k].normal_W = -rays[k].dir_W;
        hits[k].object = 0;
      }
    }
  }
  bool may_touch(const contact::Aabb&) const override { return true; }
  std::string describe() const override { return "drum"; }

 private:
  double t_;
};

}  // namespace bt::beamtire::test
