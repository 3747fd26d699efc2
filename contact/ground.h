// The narrow interface through which tyre models ask where the ground is.
// Implementations live in contact/ (analytic plane here, FCL-backed geometry and
// heightfields elsewhere in this folder). Nothing outside contact/ includes FCL.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace bt::contact {

// A ray from origin_W along the unit direction dir_W, searched for t in [0, t_max_m].
// Tyres cast one ray per tread element: from the hub centre outward along the
// element's radial direction.
struct Ray {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();  // (m) world frame
  Eigen::Vector3d dir_W = -Eigen::Vector3d::UnitZ();   // unit vector
  double t_max_m = 1.0;                                // (m) search length
};

// Where a ray first enters the solid ground.
//  - t_m = +inf: no ground within [0, t_max_m] (the element is free).
//  - t_m = 0:    the origin itself is inside the ground.
// normal_W is the outward unit surface normal at the entry point; object is the
// index of the ground object hit (0 for single-object grounds, -1 for none).
struct RayHit {
  double t_m = std::numeric_limits<double>::infinity();  // (m) distance along the ray
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
  int object = -1;
  bool hit() const { return t_m < std::numeric_limits<double>::infinity(); }
};

// Axis-aligned box in world coordinates, for broad-phase rejection.
struct Aabb {
  Eigen::Vector3d lo_W = Eigen::Vector3d::Zero();  // (m)
  Eigen::Vector3d hi_W = Eigen::Vector3d::Zero();  // (m)
};

// Triangles that show a ground (OUT/vtk/ground.vtp), outward and counter-clockwise,
// with the index of the ground object each one belongs to. For display only: the
// contact queries never use it.
struct DisplayMesh {
  std::vector<Eigen::Vector3d> vertices_m;
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> object;  // per triangle
  // Per-vertex scalars written as point data under their names (units in the name),
  // e.g. a deformable ground's sinkage_m; each has one value per vertex.
  std::vector<std::pair<std::string, std::vector<float>>> point_fields;
};

class Ground {
 public:
  virtual ~Ground() = default;

  // Appends the ground's surface inside (at least) region_W to out: unbounded grounds
  // (planes, half-spaces) as a patch covering the region, bounded objects whole,
  // heightfields as their cells under the region. Grounds without a display surface
  // append nothing.
  virtual void display_mesh(const Aabb& region_W, DisplayMesh& out) const {
    (void)region_W;
    (void)out;
  }
  // True for a ground whose surface changes during a run (deformable soil): its
  // display mesh is then written at every VTK step (OUT/vtk/soil_NNNNNN.vtp) instead
  // of once as OUT/vtk/ground.vtp.
  virtual bool display_changes() const { return false; }

  // First entry of each ray into the ground: hits[k] answers rays[k].
  // Must be const and safe to call concurrently from several threads.
  virtual void cast_rays(const Ray* rays, RayHit* hits, std::size_t count) const = 0;

  // Conservative broad-phase test: false only if no ground lies inside box_W.
  virtual bool may_touch(const Aabb& box_W) const = 0;

  // One line for logs and run.json, e.g. "plane n=(0,0,1) h=0 m".
  virtual std::string describe() const = 0;

  // Worker threads cast_rays may use for a large batch (OpenMP; batches of fewer than
  // kParallelMinRays rays run serially: a 1080-element tyre's batch takes ~20 us, less
  // than what a parallel region costs when the other core is busy). Results do not
  // depend on it: every ray is answered independently, bit for bit.
  static constexpr long kParallelMinRays = 4096;
  void set_threads(int n) { threads_ = n < 1 ? 1 : n; }
  int threads() const { return threads_; }

  // Convenience for point-contact tyres: a single ray.
  RayHit cast_ray(const Ray& ray) const {
    RayHit h;
    cast_rays(&ray, &h, 1);
    return h;
  }

 private:
  int threads_ = 1;
};

// Rigid infinite plane {x : normal_W . x <= offset_m} is solid (a half-space).
// Analytic, needs no FCL; the default ground of the scenarios.
class PlaneGround final : public Ground {
 public:
  // normal_W need not be unit; it is normalised. offset_m: height of the plane along
  // the normal (for a level plane at height h: normal (0,0,1), offset h).
  PlaneGround(const Eigen::Vector3d& normal_W, double offset_m);

  void cast_rays(const Ray* rays, RayHit* hits, std::size_t count) const override;
  bool may_touch(const Aabb& box_W) const override;
  std::string describe() const override;
  void display_mesh(const Aabb& region_W, DisplayMesh& out) const override;

  const Eigen::Vector3d& normal_W() const { return normal_W_; }
  double offset_m() const { return offset_m_; }

 private:
  Eigen::Vector3d normal_W_;
  double offset_m_;
};

}  // namespace bt::contact
