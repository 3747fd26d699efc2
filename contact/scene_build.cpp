// Building and checking the scene's objects from their shapes.
#include "contact/scene_object.h"
// (after scene_object.h: FCL's include order)
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "terrain/height_grid.h"

namespace bt::contact::scene {
namespace {

// FCL's BVH fit (fcl::eigen_old, a Jacobi eigen-solver for the OBB axes) writes
// "eigen: too many iterations in Jacobi transform." to std::cerr when the covariance
// of a node's triangles is not finite: coordinates beyond sqrt(DBL_MAX) ~ 1.3e154 m
// overflow its squares to inf and inf - inf to NaN, the solver never converges and the
// node's box is NaN (no ray is culled correctly any more). Coordinates are limited to
// 1e9 m before this point, so the message cannot come from a mesh we accept; should
// it come anyway it is turned into an error naming the shape instead of reaching the
// console. Anything else FCL prints passes through.
class FclFitOutput {
 public:
  FclFitOutput() : saved_(std::cerr.rdbuf(buffer_.rdbuf())) {}
  ~FclFitOutput() { std::cerr.rdbuf(saved_); }
  FclFitOutput(const FclFitOutput&) = delete;
  FclFitOutput& operator=(const FclFitOutput&) = delete;
  // Passes FCL's other lines on; the number of Jacobi failures.
  int finish() {
    std::cerr.rdbuf(saved_);
    int jacobi = 0;
    std::istringstream lines(buffer_.str());
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("eigen: too many iterations in Jacobi transform", 0) == 0) {
        ++jacobi;
      } else {
        std::cerr << line << "\n";
      }
    }
    return jacobi;
  }

 private:
  std::ostringstream buffer_;
  std::streambuf* saved_;
};

std::shared_ptr<MeshData> make_mesh(const TriangleMesh& tm, const std::string& label) {
  if (tm.triangles.empty() || tm.vertices_m.empty()) {
    throw std::invalid_argument(label + ": mesh has no triangles");
  }
  for (std::size_t k = 0; k < tm.vertices_m.size(); ++k) {
    const Eigen::Vector3d& p = tm.vertices_m[k];
    if (!(p.cwiseAbs().maxCoeff() <= terrain::kMaxCoordinate_m)) {
      std::ostringstream s;
      s << label << ": vertex " << k << " at (" << p.x() << ", " << p.y() << ", " << p.z()
        << ") m is not finite or beyond 1e9 m from the origin";
      throw std::invalid_argument(s.str());
    }
  }
  auto m = std::make_shared<MeshData>();
  m->v = tm.vertices_m;
  m->lo = m->hi = m->v.front();
  for (const auto& p : m->v) {
    m->lo = m->lo.cwiseMin(p);
    m->hi = m->hi.cwiseMax(p);
  }
  std::vector<fcl::Triangle> tris;
  tris.reserve(tm.triangles.size());
  m->tri.reserve(tm.triangles.size());
  m->n.reserve(tm.triangles.size());
  for (const auto& t : tm.triangles) {
    for (int k : t) {
      if (k < 0 || k >= static_cast<int>(m->v.size())) {
        throw std::invalid_argument(label + ": triangle index out of range");
      }
    }
    const Eigen::Vector3d& a = m->v[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d c =
        (m->v[static_cast<std::size_t>(t[1])] - a).cross(m->v[static_cast<std::size_t>(t[2])] - a);
    if (!(c.norm() > 0.0)) continue;  // zero area: no normal, never hit
    m->tri.push_back(t);
    m->n.push_back(c.normalized());
    tris.emplace_back(t[0], t[1], t[2]);
  }
  if (m->tri.empty())
    throw std::invalid_argument(label + ": mesh has no triangles of non-zero area");
  m->bvh = std::make_shared<Mesh>();
  FclFitOutput fcl_output;
  m->bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(m->v.size()));
  m->bvh->addSubModel(m->v, tris);
  m->bvh->endModel();
  m->bvh->computeLocalAABB();
  if (fcl_output.finish() > 0) {
    throw std::invalid_argument(label +
                                ": FCL could not fit bounding volumes to the mesh (its "
                                "covariance is not finite)");
  }
  return m;
}

// A convex polytope from a closed mesh: its face planes (checked convex and outward)
// for the exact ray cast, and FCL's Convex for the sphere query.
void build_convex(const SceneShape& s, Object& ob) {
  const std::string& L = ob.label;
  ob.hull = s.mesh;
  if (!s.mesh || s.mesh->triangles.size() < 4) {
    throw std::invalid_argument(L + ": a convex shape needs a closed mesh of >= 4 faces");
  }
  const auto& v = s.mesh->vertices_m;
  Eigen::Vector3d lo = v.front(), hi = v.front(), centroid = Eigen::Vector3d::Zero();
  for (const auto& p : v) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    centroid += p;
  }
  centroid /= static_cast<double>(v.size());
  const double tol = 1e-9 * (1.0 + (hi - lo).norm());
  auto faces = std::make_shared<std::vector<int>>();
  int nfaces = 0;
  for (const auto& t : s.mesh->triangles) {
    const Eigen::Vector3d& a = v[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d c =
        (v[static_cast<std::size_t>(t[1])] - a).cross(v[static_cast<std::size_t>(t[2])] - a);
    if (!(c.norm() > 0.0)) continue;
    const Eigen::Vector3d n = c.normalized();
    const double off = n.dot(a);
    for (const auto& p : v) {
      if (n.dot(p) > off + tol) {
        throw std::invalid_argument(
            L +
            ": mesh is not convex (a vertex lies outside a face plane); use type = "
            "\"mesh\" for non-convex shapes");
      }
    }
    if (n.dot(centroid) >= off - tol) {
      throw std::invalid_argument(L +
                                  ": convex mesh has an inward or flat face (faces must "
                                  "be counter-clockwise seen from outside)");
    }
    ob.planes.emplace_back(n.x(), n.y(), n.z(), off);
    faces->insert(faces->end(), {3, t[0], t[1], t[2]});
    ++nfaces;
  }
  auto verts = std::make_shared<std::vector<Eigen::Vector3d>>(v);
  ob.geom = std::make_shared<fcl::Convexd>(verts, nfaces, faces);
}

}  // namespace

const char* type_name(Type t) {
  switch (t) {
    case Type::halfspace:
      return "halfspace";
    case Type::box:
      return "box";
    case Type::sphere:
      return "sphere";
    case Type::cylinder:
      return "cylinder";
    case Type::convex:
      return "convex";
    case Type::mesh:
      return "mesh";
  }
  return "?";
}

Object build_object(const SceneShape& s, std::size_t k) {
  Object ob;
  ob.type = s.type;
  ob.label = s.label.empty() ? std::string(type_name(s.type)) + " #" + std::to_string(k) : s.label;
  ob.X_WS = s.X_WS;
  ob.X_SW = s.X_WS.inverse();
  const std::string& L = ob.label;
  auto positive = [&L](double v, const char* what) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(L + ": " + what + " must be finite and > 0");
    }
  };
  switch (s.type) {
    case Type::halfspace: {
      const double len = s.normal.norm();
      if (!(len > 0.0) || !std::isfinite(len) || !std::isfinite(s.offset_m)) {
        throw std::invalid_argument(L + ": half-space normal must be finite and non-zero");
      }
      ob.n = s.normal / len;
      ob.offset = s.offset_m / len;
      ob.geom = std::make_shared<fcl::Halfspaced>(ob.n, ob.offset);
      ob.bounded = false;
      break;
    }
    case Type::box:
      for (int a = 0; a < 3; ++a) positive(s.size_m[a], "box size");
      ob.half = 0.5 * s.size_m;
      ob.geom = std::make_shared<fcl::Boxd>(s.size_m);
      break;
    case Type::sphere:
      positive(s.radius_m, "sphere radius");
      ob.radius = s.radius_m;
      ob.geom = std::make_shared<fcl::Sphered>(s.radius_m);
      break;
    case Type::cylinder:
      positive(s.radius_m, "cylinder radius");
      positive(s.length_m, "cylinder length");
      ob.radius = s.radius_m;
      ob.half_len = 0.5 * s.length_m;
      ob.geom = std::make_shared<fcl::Cylinderd>(s.radius_m, s.length_m);
      break;
    case Type::convex:
      build_convex(s, ob);
      break;
    case Type::mesh:
      if (!s.mesh) throw std::invalid_argument(L + ": no mesh");
      ob.mesh = make_mesh(*s.mesh, L);
      ob.geom = ob.mesh->bvh;
      break;
  }
  ob.geom->computeLocalAABB();
  ob.obj = std::make_unique<fcl::CollisionObjectd>(ob.geom);
  ob.obj->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(k + 1)));
  ob.refresh_aabb();
  return ob;
}

}  // namespace bt::contact::scene

namespace bt::contact {

double mesh_object_bytes(std::size_t vertices, std::size_t triangles) {
  const double per_vertex = sizeof(Eigen::Vector3d) + sizeof(fcl::Vector3d);  // ours + FCL's
  const double per_triangle = sizeof(std::array<int, 3>) + sizeof(Eigen::Vector3d) +  // ours
                              sizeof(fcl::Triangle) +                                 // FCL's
                              2.0 * (sizeof(fcl::BVNode<fcl::OBBRSSd>) + sizeof(unsigned int));
  return per_vertex * static_cast<double>(vertices) + per_triangle * static_cast<double>(triangles);
}

}  // namespace bt::contact
