// The exact ray geometry of the scene's objects: analytic shapes through ray_cast.h,
// meshes by Möller-Trumbore over the leaves of their FCL BVH (exact ray/OBB culling).
#include <algorithm>
#include <cmath>
#include <vector>

#include "contact/ray_cast.h"
#include "contact/scene_object.h"

namespace bt::contact::scene {
namespace {

// Ray against an OBB (box axes as columns, centre, half extents), padded by 1e-9 m so
// triangles lying in a face of their box are never culled by rounding.
bool ray_obb(const fcl::OBBd& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_lo,
             double t_hi) {
  const Eigen::Vector3d ol = b.axis.transpose() * (o - b.To);
  const Eigen::Vector3d dl = b.axis.transpose() * d;
  double tn = t_lo, tf = t_hi;
  for (int a = 0; a < 3; ++a) {
    const double e = b.extent[a] + 1e-9 * (1.0 + b.extent[a]);
    if (dl[a] == 0.0) {
      if (std::abs(ol[a]) > e) return false;
      continue;
    }
    const double inv = 1.0 / dl[a];
    double t0 = (-e - ol[a]) * inv, t1 = (e - ol[a]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    tn = std::max(tn, t0);
    tf = std::min(tf, t1);
    if (tn > tf) return false;
  }
  return true;
}

// First triangle crossed by the ray for t in [t_lo, t_hi] (BVH traversal).
bool mesh_first(const MeshData& m, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_lo,
                double t_hi, double& t_best, int& tri_best, bool& front_best) {
  thread_local std::vector<int> stack;
  stack.clear();
  stack.push_back(0);
  bool found = false;
  double limit = t_hi;
  while (!stack.empty()) {
    const int id = stack.back();
    stack.pop_back();
    const auto& node = m.bvh->getBV(id);
    if (!ray_obb(node.bv.obb, o, d, t_lo, limit)) continue;
    if (node.isLeaf()) {
      const int k = node.primitiveId();
      const auto& t = m.tri[static_cast<std::size_t>(k)];
      double th = 0.0;
      bool front = false;
      if (ray::triangle(o, d, m.v[static_cast<std::size_t>(t[0])],
                        m.v[static_cast<std::size_t>(t[1])], m.v[static_cast<std::size_t>(t[2])],
                        th, front) &&
          th >= t_lo && (th < limit || (!found && th <= limit))) {
        found = true;
        limit = th;
        t_best = th;
        tri_best = k;
        front_best = front;
      }
    } else {
      stack.push_back(node.rightChild());
      stack.push_back(node.leftChild());
    }
  }
  return found;
}

}  // namespace

bool cast_local(const Object& ob, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
                double& t, Eigen::Vector3d& n) {
  switch (ob.type) {
    case Type::halfspace:
      return ray::first_entry(ray::halfspace(o, d, ob.n, ob.offset), t_max, t, n);
    case Type::box:
      return ray::first_entry(ray::box(o, d, ob.half), t_max, t, n);
    case Type::sphere:
      return ray::first_entry(ray::sphere(o, d, ob.radius), t_max, t, n);
    case Type::cylinder:
      return ray::first_entry(ray::cylinder(o, d, ob.radius, ob.half_len), t_max, t, n);
    case Type::convex:
      return ray::first_entry(ray::convex(o, d, ob.planes), t_max, t, n);
    case Type::mesh: {
      const MeshData& m = *ob.mesh;
      int tri = -1;
      bool front = false;
      double th = 0.0;
      if (mesh_first(m, o, d, 0.0, t_max, th, tri, front)) {
        t = front ? th : 0.0;  // a back face first: the origin is inside
        n = m.n[static_cast<std::size_t>(tri)];
        return true;
      }
      // Nothing within reach; the origin may still be inside a closed mesh whose far
      // side lies beyond t_max (only possible inside the mesh's bounding box).
      const bool in_box = (o.array() >= m.lo.array()).all() && (o.array() <= m.hi.array()).all();
      if (in_box && mesh_first(m, o, d, t_max, ray::kInf, th, tri, front) && !front) {
        t = 0.0;
        n = m.n[static_cast<std::size_t>(tri)];
        return true;
      }
      return false;
    }
  }
  return false;
}

Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  }
  const double den = 1.0 / (va + vb + vc);
  return a + ab * (vb * den) + ac * (vc * den);
}

}  // namespace bt::contact::scene
