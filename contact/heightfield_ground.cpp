#include "contact/heightfield_ground.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "contact/display_mesh.h"
#include "contact/ray_cast.h"

namespace bt::contact {

HeightfieldGround::HeightfieldGround(std::shared_ptr<const terrain::HeightGrid> grid,
                                     double base_depth_m)
    : grid_(std::move(grid)) {
  if (!grid_) throw std::invalid_argument("heightfield ground: no grid");
  if (!(base_depth_m > 0.0) || !std::isfinite(base_depth_m)) {
    throw std::invalid_argument("heightfield ground: base depth must be finite and > 0");
  }
  z_base_ = grid_->min_height_m() - base_depth_m;
  lo_W_ = Eigen::Vector3d(grid_->x0_m(), grid_->y0_m(), z_base_);
  hi_W_ = Eigen::Vector3d(grid_->x1_m(), grid_->y1_m(), grid_->max_height_m());
}

namespace {

// The ray's height above the surface, f(t) = f0 + f1 t, on one triangle plane.
struct Linear {
  double f0, f1;
};

Linear above(const terrain::HeightGrid::Plane& p, const Eigen::Vector3d& o,
             const Eigen::Vector3d& d) {
  return {o.z() - p.at(o.x(), o.y()), d.z() - p.sx * d.x() - p.sy * d.y()};
}

// Walks the cells crossed by the ray for t in [t_a, t_b] and returns the first t at
// which the ray passes the surface in the wanted direction (down: from above to on or
// below; up: from on or below to strictly above), with that triangle's normal.
bool march(const terrain::HeightGrid& g, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
           double t_a, double t_b, bool down, double& t_hit, Eigen::Vector3d& n_hit) {
  const double dx = g.dx_m(), dy = g.dy_m();
  const double idx = 1.0 / dx, idy = 1.0 / dy;
  const int nx = g.nx(), ny = g.ny();
  const double* h = g.heights_m().data();
  const Eigen::Vector3d pa = o + t_a * d;
  int i = std::clamp(static_cast<int>(std::floor((pa.x() - g.x0_m()) * idx)), 0, nx - 2);
  int j = std::clamp(static_cast<int>(std::floor((pa.y() - g.y0_m()) * idy)), 0, ny - 2);
  const int si = d.x() > 0.0 ? 1 : (d.x() < 0.0 ? -1 : 0);
  const int sj = d.y() > 0.0 ? 1 : (d.y() < 0.0 ? -1 : 0);
  const double inv_x = si != 0 ? 1.0 / d.x() : 0.0, inv_y = sj != 0 ? 1.0 / d.y() : 0.0;
  const double g1 = d.x() * idx - d.y() * idy;  // d(u - v)/dt
  double t0 = t_a;
  for (;;) {
    // Where the ray leaves cell (i, j) (node coordinates as the FCL mesh has them).
    const double xi = g.x0_m() + dx * i, yj = g.y0_m() + dy * j;
    const double tx = si > 0   ? (g.x0_m() + dx * (i + 1) - o.x()) * inv_x
                      : si < 0 ? (xi - o.x()) * inv_x
                               : ray::kInf;
    const double ty = sj > 0   ? (g.y0_m() + dy * (j + 1) - o.y()) * inv_y
                      : sj < 0 ? (yj - o.y()) * inv_y
                               : ray::kInf;
    const double t1 = std::min({tx, ty, t_b});
    const std::size_t n00 = static_cast<std::size_t>(i + nx * j);
    const double h00 = h[n00], h10 = h[n00 + 1];
    const double h01 = h[n00 + static_cast<std::size_t>(nx)];
    const double h11 = h[n00 + static_cast<std::size_t>(nx) + 1];
    // Cheap reject: the ray stays above every node of the cell (the surface in a cell
    // lies below its highest node).
    const double z_low = o.z() + d.z() * (d.z() < 0.0 ? t1 : t0);
    const bool above_cell = down && z_low > std::max(std::max(h00, h10), std::max(h01, h11));
    if (t1 >= t0 && !above_cell) {
      // The diagonal u = v splits the cell: g(t) = u - v along the ray.
      const double g0 = (o.x() - xi) * idx - (o.y() - yj) * idy;
      double cut[3] = {t0, t1, t1};
      int pieces = 1;
      if (g1 != 0.0 && (g0 + g1 * t0 < 0.0) != (g0 + g1 * t1 < 0.0)) {
        const double td = -g0 / g1;
        if (td > t0 && td < t1) {
          cut[1] = td;
          pieces = 2;
        }
      }
      for (int k = 0; k < pieces; ++k) {
        const double ta = cut[k], tb = cut[k + 1];
        const double tm = 0.5 * (ta + tb);
        const bool upper = g0 + g1 * tm < 0.0;  // v > u
        // The triangle's plane, as HeightGrid::triangle (slopes from the same nodes).
        terrain::HeightGrid::Plane p;
        if (!upper) {
          p.sx = (h10 - h00) * idx;
          p.sy = (h11 - h10) * idy;
        } else {
          p.sx = (h11 - h01) * idx;
          p.sy = (h01 - h00) * idy;
        }
        p.a = h00 - p.sx * xi - p.sy * yj;
        const Linear f = above(p, o, d);
        const double fa = f.f0 + f.f1 * ta;
        double t = ray::kInf;
        if (down) {
          if (fa <= 0.0) {
            t = ta;
          } else if (f.f1 < 0.0) {
            t = -f.f0 / f.f1;
          }
        } else {
          if (fa > 0.0) {
            t = ta;
          } else if (f.f1 > 0.0) {
            t = -f.f0 / f.f1;
          }
        }
        if (t <= tb) {
          t_hit = std::max(t, ta);
          n_hit = p.normal();
          return true;
        }
      }
    }
    if (t1 >= t_b) return false;
    // Step into the next cell (both indices on an exact corner crossing).
    if (tx <= ty) i += si;
    if (ty <= tx) j += sj;
    if (i < 0 || j < 0 || i > nx - 2 || j > ny - 2) return false;
    t0 = t1;
  }
}

}  // namespace

RayHit HeightfieldGround::cast_one(const Ray& r) const {
  RayHit h;
  // A non-finite ray has no answer (and would index the grid with garbage).
  if (!r.origin_W.allFinite() || !r.dir_W.allFinite() || std::isnan(r.t_max_m)) return h;
  const terrain::HeightGrid& g = *grid_;
  const ray::Span box = ray::aabb(r.origin_W, r.dir_W, lo_W_, hi_W_);
  if (!box.valid() || box.t_out < 0.0) return h;
  const Eigen::Vector3d& o = r.origin_W;
  const Eigen::Vector3d& d = r.dir_W;
  if (box.t_in <= 0.0) {
    // The origin is inside the bounding box: inside the solid if on or below the surface.
    if (o.z() <= g.height(o.x(), o.y())) {
      h.t_m = 0.0;
      h.object = 0;
      double t = 0.0;
      // Normal where the ray leaves the solid: through the surface or the box.
      if (!march(g, o, d, 0.0, box.t_out, false, t, h.normal_W)) h.normal_W = box.n_out;
      return h;
    }
    double t = 0.0;
    if (march(g, o, d, 0.0, std::min(box.t_out, r.t_max_m), true, t, h.normal_W)) {
      h.t_m = t;
      h.object = 0;
    }
    return h;
  }
  if (box.t_in > r.t_max_m) return h;
  const Eigen::Vector3d pa = o + box.t_in * d;
  // Entering through a side wall or the base below the surface: the wall is hit.
  if (box.n_in.z() <= 0.0 && pa.z() <= g.height(pa.x(), pa.y())) {
    h.t_m = box.t_in;
    h.normal_W = box.n_in;
    h.object = 0;
    return h;
  }
  double t = 0.0;
  if (march(g, o, d, box.t_in, std::min(box.t_out, r.t_max_m), true, t, h.normal_W)) {
    h.t_m = t;
    h.object = 0;
  }
  return h;
}

void HeightfieldGround::cast_rays(const Ray* rays, RayHit* hits, std::size_t count) const {
  const long n = static_cast<long>(count);
  // Serial inside an enclosing team (a tyre evaluation's ray stage) without entering a
  // nested region: LLVM's runtime keeps a nested serialized region's num_threads for the
  // next top-level region, which then got a team of one.
  if (threads() > 1 && n >= kParallelMinRays && !omp_in_parallel()) {
#pragma omp parallel for schedule(static) num_threads(threads())
    for (long k = 0; k < n; ++k) hits[k] = cast_one(rays[k]);
  } else {
    for (long k = 0; k < n; ++k) hits[k] = cast_one(rays[k]);
  }
}

bool HeightfieldGround::may_touch(const Aabb& b) const {
  for (int a = 0; a < 3; ++a) {
    if (b.hi_W[a] < lo_W_[a] || b.lo_W[a] > hi_W_[a]) return false;
  }
  return true;
}

std::string HeightfieldGround::describe() const {
  std::ostringstream s;
  s << grid_->describe() << ", base z " << z_base_ << " m, grid back-end";
  return s.str();
}

}  // namespace bt::contact

namespace bt::contact {
void HeightfieldGround::display_mesh(const Aabb& region_W, DisplayMesh& out) const {
  append_grid_surface(*grid_, region_W, 0, out);
}
}  // namespace bt::contact
