// The scene's queries: broadphase candidates, ray casts, sphere contact, poses,
// description and display. Objects are built in scene_build.cpp, rays cast exactly in
// scene_ray.cpp.
#include "contact/scene_ground.h"

#include "contact/scene_object.h"
// (after scene_object.h: FCL's include order)
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/sphere.h>

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include "contact/display_mesh.h"
#include "contact/ray_cast.h"
#include "contact/scene_ground_testing.h"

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

using scene::Object;
using scene::type_name;
using Type = SceneShape::Type;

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
      if (scene::cast_local(ob, o, d, r.t_max_m, t, n) && t < best.t_m) {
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
        const scene::MeshData& m = *ob.mesh;
        const auto& t = m.tri[static_cast<std::size_t>(tri)];
        const Eigen::Vector3d cl = ob.X_SW * c;
        const Eigen::Vector3d p = scene::closest_on_triangle(
            cl, m.v[static_cast<std::size_t>(t[0])], m.v[static_cast<std::size_t>(t[1])],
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
    objs.push_back(scene::build_object(shapes[k], k));
    if (!objs.back().bounded) impl_->unbounded.push_back(static_cast<int>(k));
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
  // Serial inside an enclosing team (a tyre evaluation's ray stage) without entering a
  // nested region: LLVM's runtime keeps a nested serialized region's num_threads for the
  // next top-level region, which then got a team of one.
  if (threads() > 1 && n >= kParallelMinRays && !omp_in_parallel()) {
#pragma omp parallel for schedule(static) num_threads(threads())
    for (long k = 0; k < n; ++k) hits[k] = im.cast_one(rays[k], c);
  } else {
    for (long k = 0; k < n; ++k) hits[k] = im.cast_one(rays[k], c);
  }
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
