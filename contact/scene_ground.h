// Rigid ground geometry as FCL collision objects: half-spaces (flat or inclined),
// boxes, spheres, cylinders, convex polytopes (rocks) and triangle meshes (OBJ/STL
// files, triangulated heightfields), each with its pose, combined in one scene.
//
// How a ray query works (FCL 0.7 has no ray query):
//  1. Broadphase: the rays' segments [origin, origin + t_max dir] are bounded by one
//     box (for a tyre: its bounding volume), which is collided against FCL's
//     DynamicAABBTreeCollisionManager over the bounded objects; half-spaces, which have
//     no finite AABB, are always candidates. Per ray, a slab test of its segment
//     against each candidate's world AABB drops the objects it cannot reach.
//  2. Narrow phase, exact and analytic in the object's frame: clipping against the
//     constraint planes / quadrics of half-space, box, sphere, cylinder and convex
//     polytope (ray_cast.h); for meshes, Möller–Trumbore ray/triangle tests over the
//     leaves of the mesh's own FCL BVHModel<OBBRSS>, traversed with an exact ray/OBB
//     slab test. Chosen over marching a small sphere or colliding a thin box along the
//     ray because those give the gap only to the march step or GJK tolerance and pay a
//     GJK/EPA call per step; the analytic answer is exact to rounding (~1e-15 m) and
//     needs no tolerance tuning. FCL still owns the geometry, the BVHs, the AABBs and
//     the broadphase, and answers the sphere query below.
//  3. The nearest entry over all candidates wins; ties go to the lower object index.
// A ray whose origin is inside an object reports t = 0 with the normal where the ray
// leaves that object (meshes: the first back-facing triangle along the ray; the mesh
// must be closed and outward-oriented for "inside" to mean anything).
//
// Thread safety: cast_rays and sphere_contact are const and run concurrently; the
// constructor warms up FCL's narrow-phase dispatch tables before any parallel use.
// set_pose is not safe against concurrent queries.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "contact/ground.h"
#include "contact/mesh_io.h"

namespace bt::contact {

struct SceneShape {
  enum class Type { halfspace, box, sphere, cylinder, convex, mesh };
  Type type = Type::box;
  std::string label;                                       // for describe() and errors
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  // pose of the shape in world
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();        // box: full side lengths
  double radius_m = 0.0;                                   // sphere, cylinder
  double length_m = 0.0;                                   // cylinder, along the shape's z
  // halfspace (shape frame): solid where normal . x <= offset_m; normal need not be unit.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset_m = 0.0;
  std::shared_ptr<const TriangleMesh> mesh;  // convex (its hull faces) and mesh
};

// Deepest penetration of a sphere into the ground (FCL narrow phase).
struct SphereContact {
  bool hit = false;
  double depth_m = 0.0;                                 // (m) > 0 when penetrating
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  // out of the ground, into the sphere
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();    // (m) deepest ground point
  int object = -1;
};

// Heap bytes a mesh object holds once built, from the types' sizes: FCL's
// BVHModel<OBBRSS> (vertices, triangles, and for n triangles 2 n - 1 bounding-volume
// nodes and primitive indices) plus the copy the exact ray casts use (vertices,
// triangles, unit normals). Checked against the allocator in
// tests/contact/heightfield_ground_test.cpp; see docs/contact.md.
double mesh_object_bytes(std::size_t vertices, std::size_t triangles);

class SceneGround final : public Ground {
 public:
  // Throws std::invalid_argument naming the shape for bad sizes, a non-convex
  // "convex", an empty mesh.
  explicit SceneGround(const std::vector<SceneShape>& shapes);
  ~SceneGround() override;
  SceneGround(const SceneGround&) = delete;
  SceneGround& operator=(const SceneGround&) = delete;

  void cast_rays(const Ray* rays, RayHit* hits, std::size_t count) const override;
  bool may_touch(const Aabb& box_W) const override;
  std::string describe() const override;
  void display_mesh(const Aabb& region_W, DisplayMesh& out) const override;

  // Sphere of radius_m at centre_W against every object through fcl::collide (the
  // general contact for round bodies, e.g. an element tip or a rim flange). Works
  // around FCL 0.7: sphere-mesh depths come back negative and the contact's o1 is the
  // mesh even when the sphere is passed first, so depth and normal are recomputed from
  // each reported triangle; FCL stops at num_max_contacts in arbitrary order, so up to
  // 4096 contacts (every overlapping triangle in practice) are requested and the
  // deepest taken;
  // libccd's EPA may throw std::logic_error, then the pair is retried with FCL's own
  // GJK/EPA (GST_INDEP), whose sphere-convex depth is negated as well (we take its
  // magnitude). fcl::distance is never called (it crashes on half-spaces).
  SphereContact sphere_contact(const Eigen::Vector3d& centre_W, double radius_m) const;

  // Moves object k: sets the FCL transform, recomputes its AABB (FCL does not) and
  // updates the broadphase tree.
  void set_pose(int object, const Eigen::Isometry3d& X_WS);

  int object_count() const;
  // The objects the broadphase returns for box_W (sorted indices), for tests/benchmarks.
  std::vector<int> broadphase(const Aabb& box_W) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bt::contact
