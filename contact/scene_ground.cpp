#include "contact/scene_ground.h"

// FCL: collision.h must come before BVH_model.h (docs/contact.md).
#include <fcl/narrowphase/collision.h>
// (keep this order)
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include "contact/display_mesh.h"
#include "contact/ray_cast.h"

namespace bt::contact {

namespace detail {
namespace {
std::atomic<NarrowPhaseThrowHook> g_throw_hook{nullptr};
}
void set_libccd_throw_hook(NarrowPhaseThrowHook hook) {
  g_throw_hook.store(hook);
}
}  // namespace detail

namespace {

using Type = SceneShape::Type;
using Mesh = fcl::BVHModel<fcl::OBBRSSd>;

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

std::shared_ptr<MeshData> make_mesh(const TriangleMesh& tm, const std::string& label) {
  if (tm.triangles.empty() || tm.vertices_m.empty()) {
    throw std::invalid_argument(label + ": mesh has no triangles");
  }
  auto m = std::make_shared<MeshData>();
  m->v = tm.vertices_m;
  m->lo = m->hi = m->v.front();
  for (const auto& p : m->v) {
    m->lo = m->lo.cwiseMin(p);
    m->hi = m->hi.cwiseMax(p);
  }
  std::vector<fcl::Triangle> tris;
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
  m->bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(m->v.size()));
  m->bvh->addSubModel(m->v, tris);
  m->bvh->endModel();
  m->bvh->computeLocalAABB();
  return m;
}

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

// Exact first entry of a ray (in the object's frame) into one object.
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

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection §5.1.5).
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

bool collect(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
  auto* out = static_cast<std::vector<int>*>(data);
  // The query box carries no user data; the scene object carries index + 1.
  const auto id1 = reinterpret_cast<std::intptr_t>(o1->getUserData());
  const auto id2 = reinterpret_cast<std::intptr_t>(o2->getUserData());
  out->push_back(static_cast<int>((id1 != 0 ? id1 : id2) - 1));
  return false;  // keep going: we want every overlapping object
}

}  // namespace

struct SceneGround::Impl {
  std::vector<Object> objects;
  std::vector<int> unbounded;  // half-spaces: always candidates
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> manager;

  // Candidate objects whose AABB overlaps [lo, hi], sorted, unbounded included.
  void candidates(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                  std::vector<int>& out) const {
    out.clear();
    if (manager->size() > 0) {
      struct Query {
        std::shared_ptr<fcl::Boxd> box = std::make_shared<fcl::Boxd>(1.0, 1.0, 1.0);
        fcl::CollisionObjectd obj{box};
      };
      thread_local Query q;
      q.box->side = (hi - lo).cwiseMax(Eigen::Vector3d::Constant(1e-9));
      q.box->computeLocalAABB();
      q.obj.setTranslation(0.5 * (lo + hi));
      q.obj.computeAABB();  // setTranslation leaves the AABB stale (docs/contact.md)
      manager->collide(&q.obj, &out, collect);
    }
    out.insert(out.end(), unbounded.begin(), unbounded.end());
    std::sort(out.begin(), out.end());
  }

  RayHit cast_one(const Ray& r, const std::vector<int>& cand) const {
    RayHit best;
    if (!r.origin_W.allFinite() || !r.dir_W.allFinite() || std::isnan(r.t_max_m)) return best;
    for (int k : cand) {
      const Object& ob = objects[static_cast<std::size_t>(k)];
      if (ob.bounded) {
        const ray::Span s = ray::aabb(r.origin_W, r.dir_W, ob.lo_W, ob.hi_W);
        if (!s.valid() || s.t_out < 0.0 || s.t_in > std::min(r.t_max_m, best.t_m)) continue;
      }
      const Eigen::Vector3d o = ob.X_SW * r.origin_W;
      const Eigen::Vector3d d = ob.X_SW.linear() * r.dir_W;
      double t = 0.0;
      Eigen::Vector3d n;
      if (cast_local(ob, o, d, r.t_max_m, t, n) && t < best.t_m) {
        best.t_m = t;
        best.normal_W = ob.X_WS.linear() * n;
        best.object = k;
      }
    }
    return best;
  }

  // One object's contribution to sphere_contact.
  void sphere_object(int k, const fcl::Sphered& sphere, const fcl::Transform3d& X,
                     const Eigen::Vector3d& c, double r, SphereContact& best) const {
    const Object& ob = objects[static_cast<std::size_t>(k)];
    // Every overlapping triangle (FCL stops at num_max_contacts), so the deepest is among them.
    fcl::CollisionRequestd req(4096, true);
    fcl::CollisionResultd res;
    try {
      const auto hook = detail::g_throw_hook.load();
      if (hook != nullptr && hook(k)) throw std::logic_error("libccd EPA failure (test hook)");
      fcl::collide(&sphere, X, ob.geom.get(), ob.X_WS, req, res);
    } catch (const std::logic_error&) {
      // libccd's EPA gave up on a degenerate polytope: FCL's own GJK/EPA instead.
      req.gjk_solver_type = fcl::GST_INDEP;
      res.clear();
      fcl::collide(&sphere, X, ob.geom.get(), ob.X_WS, req, res);
    }
    for (std::size_t q = 0; q < res.numContacts(); ++q) {
      const fcl::Contactd& ct = res.getContact(q);
      double depth = 0.0;
      Eigen::Vector3d n_out;
      if (ob.type == Type::mesh) {
        // FCL's sphere-mesh depth is negative and o1 is the mesh: recompute from the
        // triangle itself (the contact only tells us which triangle).
        const int tri = ct.o1 == &sphere ? static_cast<int>(ct.b2) : static_cast<int>(ct.b1);
        const MeshData& m = *ob.mesh;
        const auto& t = m.tri[static_cast<std::size_t>(tri)];
        const Eigen::Vector3d cl = ob.X_SW * c;
        const Eigen::Vector3d p = closest_on_triangle(cl, m.v[static_cast<std::size_t>(t[0])],
                                                      m.v[static_cast<std::size_t>(t[1])],
                                                      m.v[static_cast<std::size_t>(t[2])]);
        const Eigen::Vector3d gap = cl - p;
        const double dist = gap.norm();
        const Eigen::Vector3d& nt = m.n[static_cast<std::size_t>(tri)];
        const bool outside = gap.dot(nt) >= 0.0;
        depth = outside ? r - dist : r + dist;
        n_out = ob.X_WS.linear() * (outside && dist > 1e-12 ? Eigen::Vector3d(gap / dist) : nt);
      } else {
        // A reported contact overlaps, so the depth is >= 0; FCL's own solver
        // (GST_INDEP) returns it negated for sphere-convex, as for sphere-mesh.
        depth = std::abs(ct.penetration_depth);
        // FCL's normal points from o1 to o2; we want it out of the ground.
        n_out = ct.o1 == &sphere ? Eigen::Vector3d(-ct.normal) : Eigen::Vector3d(ct.normal);
      }
      if (depth > 0.0 && (!best.hit || depth > best.depth_m)) {
        best.hit = true;
        best.depth_m = depth;
        best.normal_W = n_out.normalized();
        best.point_W = c - (r - depth) * best.normal_W;
        best.object = k;
      }
    }
  }
};

SceneGround::SceneGround(const std::vector<SceneShape>& shapes) : impl_(std::make_unique<Impl>()) {
  if (shapes.empty()) throw std::invalid_argument("scene ground: no shapes");
  auto& objs = impl_->objects;
  objs.reserve(shapes.size());
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const SceneShape& s = shapes[k];
    Object ob;
    ob.type = s.type;
    ob.label =
        s.label.empty() ? std::string(type_name(s.type)) + " #" + std::to_string(k) : s.label;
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
      case Type::convex: {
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
        break;
      }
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
    if (!ob.bounded) impl_->unbounded.push_back(static_cast<int>(k));
    objs.push_back(std::move(ob));
  }
  impl_->manager = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
  std::vector<fcl::CollisionObjectd*> bounded;
  for (auto& ob : objs) {
    if (ob.bounded) bounded.push_back(ob.obj.get());
  }
  impl_->manager->registerObjects(bounded);
  impl_->manager->setup();
  // Warm-up: the first collide() fills FCL's function-local dispatch tables; do it
  // here, single-threaded, for both GJK solvers, before any parallel region.
  const fcl::Sphered probe(1e-3);
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = objs.front().X_WS.translation() + Eigen::Vector3d(0.0, 0.0, 1e3);
  for (auto solver : {fcl::GST_LIBCCD, fcl::GST_INDEP}) {
    fcl::CollisionRequestd req(1, true);
    req.gjk_solver_type = solver;
    fcl::CollisionResultd res;
    for (const auto& ob : objs) fcl::collide(&probe, X, ob.geom.get(), ob.X_WS, req, res);
  }
}

SceneGround::~SceneGround() = default;

int SceneGround::object_count() const {
  return static_cast<int>(impl_->objects.size());
}

std::vector<int> SceneGround::broadphase(const Aabb& b) const {
  std::vector<int> out;
  impl_->candidates(b.lo_W, b.hi_W, out);
  return out;
}

void SceneGround::cast_rays(const Ray* rays, RayHit* hits, std::size_t count) const {
  if (count == 0) return;
  // Bounding box of all segments: the tyre's bounding volume for the broadphase.
  Eigen::Vector3d lo = rays[0].origin_W, hi = rays[0].origin_W;
  for (std::size_t k = 0; k < count; ++k) {
    const Ray& r = rays[k];
    const double reach = std::isfinite(r.t_max_m) ? r.t_max_m : 1e30;
    const Eigen::Vector3d e = r.origin_W + reach * r.dir_W;
    lo = lo.cwiseMin(r.origin_W).cwiseMin(e);
    hi = hi.cwiseMax(r.origin_W).cwiseMax(e);
  }
  thread_local std::vector<int> cand;
  impl_->candidates(lo, hi, cand);
  const std::vector<int>& c = cand;
  const long n = static_cast<long>(count);
  const Impl& im = *impl_;
#pragma omp parallel for schedule(static) \
    num_threads(threads()) if (threads() > 1 && n >= kParallelMinRays)
  for (long k = 0; k < n; ++k) hits[k] = im.cast_one(rays[k], c);
}

bool SceneGround::may_touch(const Aabb& b) const {
  for (int k : impl_->unbounded) {
    const Object& ob = impl_->objects[static_cast<std::size_t>(k)];
    const Eigen::Vector3d n_W = ob.X_WS.linear() * ob.n;
    const double off_W = ob.offset + n_W.dot(ob.X_WS.translation());
    Eigen::Vector3d lowest;
    for (int a = 0; a < 3; ++a) lowest[a] = n_W[a] >= 0.0 ? b.lo_W[a] : b.hi_W[a];
    if (n_W.dot(lowest) <= off_W) return true;
  }
  thread_local std::vector<int> c;  // no allocation per call once warm
  impl_->candidates(b.lo_W, b.hi_W, c);
  for (int k : c) {
    if (impl_->objects[static_cast<std::size_t>(k)].bounded) return true;
  }
  return false;
}

std::string SceneGround::describe() const {
  std::ostringstream s;
  s << "scene of " << impl_->objects.size() << " FCL object(s):";
  std::size_t shown = 0;
  for (const auto& ob : impl_->objects) {
    if (++shown > 8) {
      s << " ...";
      break;
    }
    s << " " << type_name(ob.type) << " '" << ob.label << "'";
  }
  return s.str();
}

SphereContact SceneGround::sphere_contact(const Eigen::Vector3d& c, double r) const {
  SphereContact best;
  if (!(r > 0.0)) return best;
  std::vector<int> cand;
  const Eigen::Vector3d e = Eigen::Vector3d::Constant(r);
  impl_->candidates(c - e, c + e, cand);
  const fcl::Sphered sphere(r);
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = c;
  for (int k : cand) impl_->sphere_object(k, sphere, X, c, r, best);
  return best;
}

void SceneGround::set_pose(int k, const Eigen::Isometry3d& X_WS) {
  Object& ob = impl_->objects.at(static_cast<std::size_t>(k));
  ob.X_WS = X_WS;
  ob.X_SW = X_WS.inverse();
  ob.refresh_aabb();
  if (ob.bounded) impl_->manager->update(ob.obj.get());
}

void SceneGround::display_mesh(const Aabb& region_W, DisplayMesh& out) const {
  const auto& objs = impl_->objects;
  for (std::size_t k = 0; k < objs.size(); ++k) {
    const Object& ob = objs[k];
    const int id = static_cast<int>(k);
    switch (ob.type) {
      case Type::halfspace: {
        const Eigen::Vector3d n = ob.X_WS.linear() * ob.n;
        append_plane_patch(n, ob.offset + n.dot(ob.X_WS.translation()), region_W, id, out);
        break;
      }
      case Type::box:
        append_mesh(box_mesh(2.0 * ob.half), ob.X_WS, id, out);
        break;
      case Type::sphere:
        append_sphere(ob.radius, ob.X_WS, id, out);
        break;
      case Type::cylinder:
        append_cylinder(ob.radius, 2.0 * ob.half_len, ob.X_WS, id, out);
        break;
      case Type::convex:
        if (ob.hull) append_mesh(*ob.hull, ob.X_WS, id, out);
        break;
      case Type::mesh: {
        TriangleMesh m;
        m.vertices_m = ob.mesh->v;
        m.triangles = ob.mesh->tri;
        append_mesh(m, ob.X_WS, id, out);
        break;
      }
    }
  }
}

}  // namespace bt::contact
