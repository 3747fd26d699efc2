// Ray gaps and normals against closed-form geometry: level and inclined planes, box
// faces, edges and corners, cylinders, spheres, a convex octahedron; origins above
// (outside) and below (inside) the surface. Also: a box mesh answers like the box.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "contact/ground.h"
#include "contact/scene_ground.h"
#include "contact_test_util.h"

namespace bt::contact {
namespace {

using testing_util::pose;
using testing_util::ray;
constexpr double kTol = 1e-12;

SceneShape halfspace(const Eigen::Vector3d& n, double offset) {
  SceneShape s;
  s.type = SceneShape::Type::halfspace;
  s.normal = n;
  s.offset_m = offset;
  return s;
}

SceneShape box(const Eigen::Vector3d& size, const Eigen::Isometry3d& X) {
  SceneShape s;
  s.type = SceneShape::Type::box;
  s.size_m = size;
  s.X_WS = X;
  return s;
}

TEST(RayAnalytic, LevelPlaneAboveAndBelow) {
  const PlaneGround plane(Eigen::Vector3d::UnitZ(), 0.1);
  const SceneGround scene({halfspace(Eigen::Vector3d::UnitZ(), 0.1)});
  for (const Ground* g : {static_cast<const Ground*>(&plane), static_cast<const Ground*>(&scene)}) {
    // Straight down from 0.4 m: gap 0.3 m. At 30 deg from vertical: 0.3 / cos 30.
    RayHit h = g->cast_ray(ray({0.2, -0.1, 0.4}, {0, 0, -1}));
    EXPECT_NEAR(h.t_m, 0.3, kTol);
    EXPECT_NEAR((h.normal_W - Eigen::Vector3d::UnitZ()).norm(), 0.0, kTol);
    EXPECT_EQ(h.object, 0);
    h = g->cast_ray(ray({0, 0, 0.4}, {std::sin(M_PI / 6), 0, -std::cos(M_PI / 6)}));
    EXPECT_NEAR(h.t_m, 0.3 / std::cos(M_PI / 6), kTol);
    // Out of reach, parallel, and pointing away: no hit.
    EXPECT_FALSE(g->cast_ray(ray({0, 0, 0.4}, {0, 0, -1}, 0.29)).hit());
    EXPECT_FALSE(g->cast_ray(ray({0, 0, 0.4}, {1, 0, 0})).hit());
    EXPECT_FALSE(g->cast_ray(ray({0, 0, 0.4}, {0, 0, 1})).hit());
    // Origin below the surface: t = 0, the plane normal.
    h = g->cast_ray(ray({0, 0, 0.05}, {0, 0, -1}));
    EXPECT_EQ(h.t_m, 0.0);
    EXPECT_NEAR(h.normal_W.z(), 1.0, kTol);
  }
}

TEST(RayAnalytic, InclinedPlane) {
  // Plane z = x tan(a) rising in +x; outward normal (-sin a, 0, cos a).
  const double a = 20.0 * M_PI / 180.0;
  const Eigen::Vector3d n(-std::sin(a), 0.0, std::cos(a));
  const PlaneGround plane(n, 0.0);
  SceneShape hs = halfspace(Eigen::Vector3d::UnitZ(), 0.0);
  hs.X_WS = pose({0, 0, 0}, 0.0, -a, 0.0);  // the level half-space pitched up by a
  const SceneGround scene({hs});
  for (const Ground* g : {static_cast<const Ground*>(&plane), static_cast<const Ground*>(&scene)}) {
    for (double x : {-0.5, 0.0, 0.3, 1.2}) {
      const double zs = x * std::tan(a);
      RayHit h = g->cast_ray(ray({x, 0.7, zs + 0.25}, {0, 0, -1}));
      EXPECT_NEAR(h.t_m, 0.25, kTol) << x;
      EXPECT_NEAR((h.normal_W - n).norm(), 0.0, kTol);
      // Along the normal the gap is the perpendicular distance 0.25 cos a.
      h = g->cast_ray(ray({x, 0.7, zs + 0.25}, -n));
      EXPECT_NEAR(h.t_m, 0.25 * std::cos(a), kTol);
      h = g->cast_ray(ray({x, 0.7, zs - 0.01}, {0, 0, -1}));
      EXPECT_EQ(h.t_m, 0.0);
      EXPECT_NEAR((h.normal_W - n).norm(), 0.0, kTol);
    }
  }
}

TEST(RayAnalytic, BoxFacesEdgesAndCorners) {
  // A 20 mm x 20 mm cleat across the lane: x in [1, 1.02], z in [0, 0.02].
  const SceneGround g({box({0.02, 2.0, 0.02}, pose({1.01, 0.0, 0.01}, 0, 0, 0))});
  // Top face from above.
  RayHit h = g.cast_ray(ray({1.005, 0.3, 0.3}, {0, 0, -1}));
  EXPECT_NEAR(h.t_m, 0.28, kTol);
  EXPECT_NEAR(h.normal_W.z(), 1.0, kTol);
  // Radial ray from a hub at (0.8, 0, 0.3) at angle th forward of straight down.
  const Eigen::Vector3d hub(0.8, 0.0, 0.3);
  // Front face x = 1 at height 0.01: direction to (1, 0, 0.01).
  const Eigen::Vector3d aim_front = Eigen::Vector3d(1.0, 0.0, 0.01) - hub;
  h = g.cast_ray(ray(hub, aim_front));
  EXPECT_NEAR(h.t_m, aim_front.norm(), kTol);
  EXPECT_NEAR(h.normal_W.x(), -1.0, kTol);
  // Just below and just above the front-top edge (1, ., 0.02): front face vs top face.
  for (double dz : {-1e-6, 1e-6}) {
    const Eigen::Vector3d p =
        Eigen::Vector3d(1.0 + (dz > 0 ? 1e-6 : 0.0), 0.0, 0.02 + std::min(dz, 0.0));
    h = g.cast_ray(ray(hub, p - hub));
    EXPECT_NEAR(h.t_m, (p - hub).norm(), 1e-11);
    EXPECT_NEAR(dz < 0 ? -h.normal_W.x() : h.normal_W.z(), 1.0, kTol);
  }
  // Passing 0.1 um over the back-top edge (and so over the whole top face): a miss.
  const Eigen::Vector3d over = Eigen::Vector3d(1.02, 0.0, 0.02 + 1e-7) - hub;
  EXPECT_FALSE(g.cast_ray(ray(hub, over, 2.0 * over.norm())).hit());
  // Origin inside the cleat: t = 0, the normal of the face the ray leaves through.
  h = g.cast_ray(ray({1.01, 0.0, 0.015}, {0, 0, -1}));
  EXPECT_EQ(h.t_m, 0.0);
  EXPECT_NEAR(h.normal_W.z(), -1.0, kTol);
  h = g.cast_ray(ray({1.01, 0.0, 0.015}, {1, 0, 0.2}));
  EXPECT_EQ(h.t_m, 0.0);
  EXPECT_NEAR(h.normal_W.x(), 1.0, kTol);
}

TEST(RayAnalytic, RotatedBoxCorner) {
  // A cube of side 2 turned about two axes: rays aimed at points just inside each
  // face next to a corner hit that face at the aim point; just outside, they miss.
  const Eigen::Isometry3d X = pose({0.3, -0.2, 1.5}, 0.4, -0.7, 1.1);
  const SceneGround g({box({2.0, 2.0, 2.0}, X)});
  const Eigen::Vector3d corner(1, 1, 1);
  const Eigen::Vector3d from_S(4, 3.5, 5);  // outside, facing the corner's three faces
  const Eigen::Vector3d from_W = X * from_S;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d in = corner - Eigen::Vector3d::Constant(1e-4);
    in[a] = 1.0;  // on face a, 0.1 mm from the corner's edges
    const Eigen::Vector3d p_W = X * in;
    const RayHit h = g.cast_ray(ray(from_W, p_W - from_W));
    EXPECT_NEAR(h.t_m, (p_W - from_W).norm(), 1e-11) << a;
    EXPECT_NEAR((h.normal_W - X.linear() * Eigen::Vector3d::Unit(a)).norm(), 0.0, kTol);
  }
  // Parallel to the +x face, 1 um inside or outside the corner's two other faces.
  const Eigen::Vector3d dir_W = X.linear() * Eigen::Vector3d(-1, 0, 0);
  for (double ey : {-1e-6, 1e-6}) {
    for (double ez : {-1e-6, 1e-6}) {
      const RayHit h = g.cast_ray(ray(X * Eigen::Vector3d(5, 1 + ey, 1 + ez), dir_W));
      const bool inside = ey < 0 && ez < 0;
      ASSERT_EQ(h.hit(), inside) << ey << " " << ez;
      if (inside) {
        EXPECT_NEAR(h.t_m, 4.0, kTol);
        EXPECT_NEAR((h.normal_W - X.linear() * Eigen::Vector3d::UnitX()).norm(), 0.0, kTol);
      }
    }
  }
}

TEST(RayAnalytic, CylinderLogAcrossThePath) {
  // Radius 0.1 log along y, axis at (1, 0, 0.1) (the shape's z turned onto world y).
  SceneShape s;
  s.type = SceneShape::Type::cylinder;
  s.radius_m = 0.1;
  s.length_m = 1.0;
  s.X_WS = pose({1.0, 0.0, 0.1}, M_PI / 2, 0, 0);
  const SceneGround g({s});
  for (double a : {-0.09, -0.05, 0.0, 0.03, 0.0999}) {
    const double zs = 0.1 + std::sqrt(0.01 - a * a);
    RayHit h = g.cast_ray(ray({1.0 + a, 0.2, 0.5}, {0, 0, -1}));
    EXPECT_NEAR(h.t_m, 0.5 - zs, kTol) << a;
    EXPECT_NEAR((h.normal_W - Eigen::Vector3d(a, 0, zs - 0.1) / 0.1).norm(), 0.0, 1e-10);
  }
  EXPECT_FALSE(g.cast_ray(ray({1.1001, 0.2, 0.5}, {0, 0, -1})).hit());
  // End cap y = 0.5 from the side along -y.
  RayHit h = g.cast_ray(ray({1.0, 2.0, 0.12}, {0, -1, 0}));
  EXPECT_NEAR(h.t_m, 1.5, kTol);
  EXPECT_NEAR(h.normal_W.y(), 1.0, kTol);
  // Beyond the end: no hit.
  EXPECT_FALSE(g.cast_ray(ray({1.0, 0.6, 0.5}, {0, 0, -1})).hit());
  // Inside, on the axis, going up: leaves through the top of the mantle.
  h = g.cast_ray(ray({1.0, 0.0, 0.1}, {0, 0, 1}));
  EXPECT_EQ(h.t_m, 0.0);
  EXPECT_NEAR(h.normal_W.z(), 1.0, kTol);
}

TEST(RayAnalytic, SphereBoulder) {
  SceneShape s;
  s.type = SceneShape::Type::sphere;
  s.radius_m = 0.25;
  s.X_WS = pose({2.0, 1.0, 0.0}, 0.3, 0.2, 0.1);
  const SceneGround g({s});
  for (double a : {0.0, 0.1, 0.2}) {
    const double zs = std::sqrt(0.0625 - a * a);
    const RayHit h = g.cast_ray(ray({2.0, 1.0 + a, 1.0}, {0, 0, -1}));
    EXPECT_NEAR(h.t_m, 1.0 - zs, kTol);
    EXPECT_NEAR((h.normal_W - Eigen::Vector3d(0, a, zs) / 0.25).norm(), 0.0, 1e-12);
  }
  const RayHit h = g.cast_ray(ray({2.1, 1.0, 0.0}, {1, 0, 0}));
  EXPECT_EQ(h.t_m, 0.0);
  EXPECT_NEAR(h.normal_W.x(), 1.0, kTol);
}

TriangleMesh octahedron() {
  TriangleMesh m;
  m.vertices_m = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int sx : {0, 1})
    for (int sy : {2, 3})
      for (int sz : {4, 5}) {
        std::array<int, 3> t{sx, sy, sz};
        // Counter-clockwise seen from outside: flip when the octant's sign product is -1.
        const double sgn = (sx == 0 ? 1 : -1) * (sy == 2 ? 1 : -1) * (sz == 4 ? 1 : -1);
        if (sgn < 0) std::swap(t[1], t[2]);
        m.triangles.push_back(t);
      }
  return m;
}

TEST(RayAnalytic, ConvexOctahedronRock) {
  SceneShape s;
  s.type = SceneShape::Type::convex;
  s.mesh = std::make_shared<TriangleMesh>(octahedron());
  s.X_WS = pose({0, 0, 0}, 0, 0, 0);
  const SceneGround g({s});
  // |x| + |y| + |z| <= 1: vertical ray at (x, y) meets z = 1 - |x| - |y|.
  for (auto [x, y] : {std::pair{0.1, 0.2}, std::pair{-0.3, 0.05}, std::pair{0.4, -0.4}}) {
    const RayHit h = g.cast_ray(ray({x, y, 2.0}, {0, 0, -1}));
    EXPECT_NEAR(h.t_m, 2.0 - (1.0 - std::abs(x) - std::abs(y)), kTol);
    const Eigen::Vector3d n = Eigen::Vector3d(x > 0 ? 1 : -1, y > 0 ? 1 : -1, 1) / std::sqrt(3.0);
    EXPECT_NEAR((h.normal_W - n).norm(), 0.0, kTol);
  }
  EXPECT_FALSE(g.cast_ray(ray({0.6, 0.6, 2.0}, {0, 0, -1})).hit());
  // A non-convex mesh is refused as "convex".
  TriangleMesh dent = octahedron();
  dent.vertices_m[4] = {0, 0, -0.5};  // top vertex pushed below the equator
  SceneShape bad = s;
  bad.mesh = std::make_shared<TriangleMesh>(dent);
  EXPECT_THROW(SceneGround({bad}), std::invalid_argument);
}

TEST(RayAnalytic, BoxMeshAnswersLikeTheBox) {
  const Eigen::Isometry3d X = pose({0.5, 0.2, 0.05}, 0.2, 0.1, 0.7);
  const Eigen::Vector3d size(0.3, 0.5, 0.1);
  const SceneGround prim({box(size, X)});
  SceneShape m;
  m.type = SceneShape::Type::mesh;
  m.mesh = std::make_shared<TriangleMesh>(box_mesh(size));
  m.X_WS = X;
  const SceneGround mesh({m});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0, inside = 0;
  for (int k = 0; k < 4000; ++k) {
    const Eigen::Vector3d o = X * Eigen::Vector3d(0.4 * u(rng), 0.6 * u(rng), 0.2 * u(rng));
    const Eigen::Vector3d target = X * Eigen::Vector3d(0.2 * u(rng), 0.3 * u(rng), 0.1 * u(rng));
    const Ray r = ray(o, target - o, 0.5 + 0.5 * u(rng));
    const RayHit a = prim.cast_ray(r), b = mesh.cast_ray(r);
    ASSERT_EQ(a.hit(), b.hit()) << k;
    if (!a.hit()) continue;
    ++hits;
    inside += a.t_m == 0.0;
    EXPECT_NEAR(a.t_m, b.t_m, 1e-12);
    // Exactly on an edge the two may pick different faces; skip those (measure zero).
    const Eigen::Vector3d p = X.inverse() * (r.origin_W + a.t_m * r.dir_W);
    const Eigen::Vector3d rel = (0.5 * size - p.cwiseAbs()).cwiseAbs();
    int on_faces = 0;
    for (int c = 0; c < 3; ++c) on_faces += rel[c] < 1e-9;
    if (on_faces <= 1) {
      EXPECT_NEAR((a.normal_W - b.normal_W).norm(), 0.0, 1e-12) << k;
    }
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(inside, 100);
}

}  // namespace
}  // namespace bt::contact
