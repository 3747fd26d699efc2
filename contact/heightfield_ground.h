// A heightfield ground answered directly from the grid (the "grid" contact back-end,
// the fast path). The solid is the block under the grid's surface:
//   { (x, y, z) : (x, y) inside the grid's extent, z_base <= z <= h(x, y) },
// z_base = lowest node - base_depth_m, with h the two-triangles-per-cell surface of
// terrain::HeightGrid. The FCL back-end (heightfield_mesh.h) triangulates exactly this
// closed solid, so both give the same gaps and normals up to rounding.
//
// A ray is clipped to the solid's bounding box (a cheap reject for rays that stay above
// the highest node, which is most of a tyre's rays), then walks the cells its ground
// projection crosses (2-D DDA) and intersects the one or two triangle planes met in
// each cell exactly (the height along the ray is linear on each piece).
#pragma once

#include <memory>

#include "contact/ground.h"
#include "terrain/height_grid.h"

namespace bt::contact {

class HeightfieldGround final : public Ground {
 public:
  HeightfieldGround(std::shared_ptr<const terrain::HeightGrid> grid, double base_depth_m = 1.0);

  void cast_rays(const Ray* rays, RayHit* hits, std::size_t count) const override;
  bool may_touch(const Aabb& box_W) const override;
  std::string describe() const override;
  void display_mesh(const Aabb& region_W, DisplayMesh& out) const override;

  const terrain::HeightGrid& grid() const { return *grid_; }
  double base_z_m() const { return z_base_; }

 private:
  RayHit cast_one(const Ray& r) const;

  std::shared_ptr<const terrain::HeightGrid> grid_;
  double z_base_;
  Eigen::Vector3d lo_W_, hi_W_;  // bounding box of the solid
};

}  // namespace bt::contact
