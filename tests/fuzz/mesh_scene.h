// What the ground factory does with a loaded mesh: an FCL scene object, and a ray cast
// down through the middle of its bounding box.
#pragma once

#include <memory>

#include "contact/mesh_io.h"
#include "contact/scene_ground.h"

namespace bt::fuzz {

inline void exercise_mesh(contact::TriangleMesh mesh) {
  Eigen::Vector3d lo = mesh.vertices_m.front(), hi = lo;
  for (const auto& v : mesh.vertices_m) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  contact::SceneShape shape;
  shape.type = contact::SceneShape::Type::mesh;
  shape.label = "fuzz";
  shape.mesh = std::make_shared<const contact::TriangleMesh>(std::move(mesh));
  const contact::SceneGround ground({shape});
  contact::Ray ray;
  ray.origin_W = 0.5 * (lo + hi) + Eigen::Vector3d(0.0, 0.0, 0.5 * (hi.z() - lo.z()) + 1.0);
  ray.dir_W = -Eigen::Vector3d::UnitZ();
  ray.t_max_m = (hi.z() - lo.z()) + 2.0;
  contact::RayHit hit;
  ground.cast_rays(&ray, &hit, 1);
}

}  // namespace bt::fuzz
