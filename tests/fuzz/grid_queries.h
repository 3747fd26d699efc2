// What the grid contact back-end does with a loaded heightfield: heights inside and
// outside the grid, and a ray cast down diagonally across it.
#pragma once

#include <memory>

#include "contact/heightfield_ground.h"
#include "terrain/height_grid.h"

namespace bt::fuzz {

inline void exercise_grid(terrain::HeightGrid grid) {
  const double xm = 0.5 * (grid.x0_m() + grid.x1_m()), ym = 0.5 * (grid.y0_m() + grid.y1_m());
  (void)grid.height(xm, ym);
  (void)grid.height(grid.x1_m() + 1.0, grid.y0_m() - 1.0);
  const contact::HeightfieldGround ground(std::make_shared<const terrain::HeightGrid>(grid));
  contact::Ray ray;
  ray.origin_W = Eigen::Vector3d(grid.x0_m(), grid.y0_m(), grid.max_height_m() + 1.0);
  const Eigen::Vector3d to(grid.x1_m(), grid.y1_m(), grid.min_height_m() - 0.5);
  ray.t_max_m = (to - ray.origin_W).norm();
  ray.dir_W = (to - ray.origin_W) / ray.t_max_m;
  contact::RayHit hit;
  ground.cast_rays(&ray, &hit, 1);
}

}  // namespace bt::fuzz
