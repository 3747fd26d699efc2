// The scene's objects as SceneGround keeps them (FCL geometry plus what the exact ray
// casts need), how they are built and checked from SceneShape (scene_build.cpp), and
// the exact ray geometry on them (scene_ray.cpp). Internal to contact/: not part of
// the public interface (scene_ground.h).
#pragma once

// FCL: collision.h must come before BVH_model.h (docs/contact.md).
#include <fcl/narrowphase/collision.h>
// (keep this order)
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "contact/scene_ground.h"

namespace bt::contact::scene {

using Type = SceneShape::Type;
using Mesh = fcl::BVHModel<fcl::OBBRSSd>;

const char* type_name(Type t);

// A mesh's triangles with their outward unit normals and FCL BVH.
struct MeshData {
  std::shared_ptr<Mesh> bvh;
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> tri;
  std::vector<Eigen::Vector3d> n;
  Eigen::Vector3d lo, hi;  // local AABB of the vertices
};

struct Object {
  Type type = Type::box;
  std::string label;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_SW = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  double radius = 0.0, half_len = 0.0;
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  std::vector<Eigen::Vector4d> planes;  // convex faces
  std::shared_ptr<MeshData> mesh;
  std::shared_ptr<const TriangleMesh> hull;  // convex: its faces, for display_mesh
  std::shared_ptr<fcl::CollisionGeometryd> geom;
  std::unique_ptr<fcl::CollisionObjectd> obj;
  bool bounded = true;
  Eigen::Vector3d lo_W = Eigen::Vector3d::Zero(), hi_W = Eigen::Vector3d::Zero();

  void refresh_aabb() {
    obj->setTransform(X_WS);
    obj->computeAABB();  // setTransform does not (docs/contact.md)
    lo_W = obj->getAABB().min_;
    hi_W = obj->getAABB().max_;
  }
};

// Object k of the scene from its shape: sizes checked (std::invalid_argument naming
// the shape), FCL geometry, BVH and world AABB built; not yet in a broadphase.
Object build_object(const SceneShape& s, std::size_t k);

// Exact first entry of a ray (in the object's frame) into one object: t in [0, t_max]
// and the outward normal there (object frame).
bool cast_local(const Object& ob, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
                double& t, Eigen::Vector3d& n);

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection §5.1.5).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace bt::contact::scene
