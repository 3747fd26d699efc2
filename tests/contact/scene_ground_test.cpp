// One test per FCL 0.7 pitfall in docs/contact.md; each would fail if its workaround in
// scene_ground.cpp were removed.
#include <gtest/gtest.h>
#include <omp.h>

#include <iostream>
#include <random>
#include <sstream>

#include "contact/heightfield_mesh.h"
#include "contact/scene_ground.h"
#include "contact/scene_ground_testing.h"
#include "contact_test_util.h"

namespace bt::contact {
namespace {

using testing_util::pose;
using testing_util::ray;

SceneShape box_shape(const Eigen::Vector3d& size, const Eigen::Isometry3d& X, bool as_mesh) {
  SceneShape s;
  s.X_WS = X;
  if (as_mesh) {
    s.type = SceneShape::Type::mesh;
    s.mesh = std::make_shared<TriangleMesh>(box_mesh(size));
  } else {
    s.type = SceneShape::Type::box;
    s.size_m = size;
  }
  return s;
}

// Pitfalls 1 and 2: sphere-mesh depth comes back negative, and the contact's o1 is
// the mesh, so the raw normal would point the other way. The box mesh must give the
// box primitive's depth and outward normal.
TEST(FclPitfalls, SphereOnMeshHasPositiveDepthAndOutwardNormal) {
  const Eigen::Isometry3d X = pose({0.2, 0.1, -0.05}, 0.0, 0.0, 0.3);
  const Eigen::Vector3d size(1.0, 0.8, 0.1);
  const SceneGround prim({box_shape(size, X, false)});
  const SceneGround mesh({box_shape(size, X, true)});
  // Sphere of radius 0.05 whose centre sits 0.03 above the top face: depth 0.02.
  const double r = 0.05;
  for (double x : {-0.3, 0.0, 0.25}) {
    const Eigen::Vector3d c = X * Eigen::Vector3d(x, 0.1, 0.05 + 0.03);
    const SphereContact a = prim.sphere_contact(c, r);
    const SphereContact b = mesh.sphere_contact(c, r);
    ASSERT_TRUE(a.hit);
    ASSERT_TRUE(b.hit);
    EXPECT_NEAR(a.depth_m, 0.02, 1e-6);
    EXPECT_NEAR(b.depth_m, 0.02, 1e-12);
    EXPECT_NEAR(a.normal_W.z(), 1.0, 1e-6);
    EXPECT_NEAR(b.normal_W.z(), 1.0, 1e-12);
    EXPECT_NEAR((b.point_W - X * Eigen::Vector3d(x, 0.1, 0.05)).norm(), 0.0, 1e-12);
  }
  // Over an edge the normal is diagonal; both agree.
  const Eigen::Vector3d c = X * Eigen::Vector3d(0.5 + 0.02, 0.0, 0.05 + 0.02);
  const SphereContact a = prim.sphere_contact(c, r), b = mesh.sphere_contact(c, r);
  ASSERT_TRUE(a.hit && b.hit);
  EXPECT_NEAR(b.depth_m, r - 0.02 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(a.depth_m, b.depth_m, 1e-6);
  EXPECT_NEAR((a.normal_W - b.normal_W).norm(), 0.0, 1e-5);
  // Clear of the mesh: no contact.
  EXPECT_FALSE(mesh.sphere_contact(X * Eigen::Vector3d(0, 0, 0.2), r).hit);
}

// Pitfall 3: fcl::distance on a Halfspace segfaults under GST_LIBCCD. sphere_contact
// answers half-spaces (touching, separated, deep) through collide only.
TEST(FclPitfalls, HalfspaceQueriesNeverCrash) {
  SceneShape hs;
  hs.type = SceneShape::Type::halfspace;
  hs.normal = {0.0, 0.0, 2.0};  // not unit on purpose
  hs.offset_m = 0.2;            // plane z = 0.1
  const SceneGround g({hs});
  SphereContact c = g.sphere_contact({0.0, 0.0, 0.12}, 0.05);
  ASSERT_TRUE(c.hit);
  EXPECT_NEAR(c.depth_m, 0.03, 1e-12);
  EXPECT_NEAR(c.normal_W.z(), 1.0, 1e-12);
  EXPECT_NEAR(c.point_W.z(), 0.1, 1e-12);
  EXPECT_FALSE(g.sphere_contact({0.0, 0.0, 0.3}, 0.05).hit);
  c = g.sphere_contact({0.0, 0.0, 0.0}, 0.05);  // centre below the surface
  ASSERT_TRUE(c.hit);
  EXPECT_NEAR(c.depth_m, 0.15, 1e-12);
}

// Pitfall 4: setTransform does not update the AABB the broadphase uses. A box posed
// far from the origin at construction, then moved with set_pose, must be found.
TEST(FclPitfalls, PosedAndMovedObjectsAreFoundByTheBroadphase) {
  SceneGround g({box_shape({0.2, 0.2, 0.2}, pose({50.0, 0.0, 0.1}, 0, 0, 0), false),
                 box_shape({0.2, 0.2, 0.2}, pose({-30.0, 4.0, 0.1}, 0, 0, 0), true)});
  EXPECT_NEAR(g.cast_ray(ray({50.0, 0.0, 1.0}, {0, 0, -1})).t_m, 0.8, 1e-12);
  EXPECT_NEAR(g.cast_ray(ray({-30.0, 4.0, 1.0}, {0, 0, -1})).t_m, 0.8, 1e-12);
  EXPECT_EQ(g.broadphase({{49, -1, 0}, {51, 1, 1}}), std::vector<int>{0});
  g.set_pose(0, pose({7.0, 3.0, 0.1}, 0, 0, 0));
  g.set_pose(1, pose({9.0, 3.0, 0.1}, 0, 0, 0.5));
  EXPECT_FALSE(g.cast_ray(ray({50.0, 0.0, 1.0}, {0, 0, -1})).hit());
  EXPECT_FALSE(g.cast_ray(ray({-30.0, 4.0, 1.0}, {0, 0, -1})).hit());
  const RayHit h = g.cast_ray(ray({7.0, 3.0, 1.0}, {0, 0, -1}));
  EXPECT_EQ(h.object, 0);
  EXPECT_NEAR(h.t_m, 0.8, 1e-12);
  EXPECT_EQ(g.cast_ray(ray({9.0, 3.0, 1.0}, {0, 0, -1})).object, 1);
  EXPECT_TRUE(g.sphere_contact({9.0, 3.0, 0.22}, 0.05).hit);
  EXPECT_EQ(g.broadphase({{6, 2, 0}, {8, 4, 1}}), std::vector<int>{0});
}

// Pitfall 5: libccd's EPA can throw std::logic_error on degenerate configurations.
// The hook makes the libccd call throw for the convex rock; the query must fall back
// to FCL's own solver and still return the exact answer.
TriangleMesh tetra() {
  TriangleMesh m;
  m.vertices_m = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

TEST(FclPitfalls, EpaLogicErrorFallsBackToIndependentSolver) {
  SceneShape rock;
  rock.type = SceneShape::Type::convex;
  rock.mesh = std::make_shared<TriangleMesh>(tetra());
  const SceneGround g({rock});
  // Sphere above the slanted face x + y + z = 1 near its centroid, 0.01 into it.
  const Eigen::Vector3d n = Eigen::Vector3d::Ones().normalized();
  const Eigen::Vector3d c = Eigen::Vector3d::Constant(1.0 / 3.0) + 0.04 * n;
  const SphereContact ref = g.sphere_contact(c, 0.05);
  ASSERT_TRUE(ref.hit);
  EXPECT_NEAR(ref.depth_m, 0.01, 1e-4);
  detail::set_libccd_throw_hook([](int) { return true; });
  SphereContact fb;
  EXPECT_NO_THROW(fb = g.sphere_contact(c, 0.05));
  detail::set_libccd_throw_hook(nullptr);
  ASSERT_TRUE(fb.hit);
  EXPECT_NEAR(fb.depth_m, 0.01, 1e-4);
  EXPECT_NEAR((fb.normal_W - n).norm(), 0.0, 1e-3);
}

// Pitfall 6: FCL's dispatch tables are function-local statics filled by the first
// collide(); the constructor warms them up. The first ever queries on a fresh scene run
// inside a parallel region and must equal the serial answers. (With gcc's thread-safe
// statics this does not fail without the warm-up; it guards the parallel use itself.)
TEST(FclPitfalls, FirstQueriesInAParallelRegionMatchSerial) {
  std::vector<SceneShape> shapes{box_shape({0.3, 0.3, 0.3}, pose({0, 0, 0}, 0, 0, 0), true),
                                 box_shape({0.3, 0.3, 0.3}, pose({1, 0, 0}, 0.1, 0, 0), false)};
  SceneShape cyl;
  cyl.type = SceneShape::Type::cylinder;
  cyl.radius_m = 0.1;
  cyl.length_m = 0.5;
  cyl.X_WS = pose({2, 0, 0}, 0, 0, 0);
  shapes.push_back(cyl);
  const SceneGround g(shapes);
  const int n = 600;
  std::vector<SphereContact> par(n), ser(n);
  auto centre = [](int k) {
    return Eigen::Vector3d(0.005 * k - 0.5, 0.0, 0.16 + 0.0001 * (k % 7));
  };
#pragma omp parallel for num_threads(2) schedule(static, 1)
  for (int k = 0; k < n; ++k) par[k] = g.sphere_contact(centre(k), 0.05);
  for (int k = 0; k < n; ++k) ser[k] = g.sphere_contact(centre(k), 0.05);
  int hits = 0;
  for (int k = 0; k < n; ++k) {
    ASSERT_EQ(par[k].hit, ser[k].hit);
    hits += ser[k].hit;
    EXPECT_EQ(par[k].depth_m, ser[k].depth_m);
    EXPECT_EQ(par[k].object, ser[k].object);
  }
  EXPECT_GT(hits, 100);
}

}  // namespace
}  // namespace bt::contact

namespace bt::contact {
namespace {

// FCL returns at most num_max_contacts contacts, in no particular order: over a fine
// mesh the deepest can be left out. A sphere over a flat grid with one raised node
// must report the raised node (depth 0.02), not a flat triangle (depth 0.015).
TEST(FclPitfalls, DeepestOfManyMeshContacts) {
  std::vector<double> h(41 * 41, 0.025);
  h[20 + 41 * 20] = 0.03;
  const terrain::HeightGrid grid(41, 41, -0.2, -0.2, 0.01, 0.01, h);
  SceneShape m;
  m.type = SceneShape::Type::mesh;
  m.mesh = std::make_shared<TriangleMesh>(heightfield_mesh(grid, 0.5));
  const SceneGround g({m});
  const SphereContact c = g.sphere_contact({0.0, 0.0, 0.11}, 0.1);
  ASSERT_TRUE(c.hit);
  EXPECT_NEAR(c.depth_m, 0.02, 1e-12);
  EXPECT_NEAR((c.point_W - Eigen::Vector3d(0.0, 0.0, 0.03)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(c.normal_W.z(), 1.0, 1e-12);
}

// FCL's OBB fit fails (and prints "eigen: too many iterations in Jacobi transform.")
// when coordinates are so large that their squares overflow: such meshes are refused
// with the vertex named, and a mesh of ordinary size builds without a word on stderr.
TEST(SceneGround, HugeCoordinatesAreRefusedAndFclPrintsNothing) {
  auto flat_mesh = [](double scale) {
    TriangleMesh m;
    for (int j = 0; j < 30; ++j) {
      for (int i = 0; i < 30; ++i) m.vertices_m.emplace_back(scale * i, scale * j, 0.0);
    }
    for (int j = 0; j + 1 < 30; ++j) {
      for (int i = 0; i + 1 < 30; ++i) {
        m.triangles.push_back({i + 30 * j, i + 1 + 30 * j, i + 1 + 30 * (j + 1)});
        m.triangles.push_back({i + 30 * j, i + 1 + 30 * (j + 1), i + 30 * (j + 1)});
      }
    }
    SceneShape s;
    s.type = SceneShape::Type::mesh;
    s.label = "flat";
    s.mesh = std::make_shared<TriangleMesh>(std::move(m));
    return s;
  };
  std::ostringstream captured;
  std::streambuf* saved = std::cerr.rdbuf(captured.rdbuf());
  std::string error;
  try {
    const SceneGround huge({flat_mesh(1e160)});
  } catch (const std::invalid_argument& e) {
    error = e.what();
  }
  const SceneGround ordinary({flat_mesh(0.1)});
  std::cerr.rdbuf(saved);
  EXPECT_NE(error.find("flat: vertex 1 at (1e+160, 0, 0) m is not finite or beyond 1e9 m"),
            std::string::npos)
      << error;
  EXPECT_EQ(captured.str(), "");
  const RayHit hit = [&] {
    RayHit h;
    const Ray r = testing_util::ray({1.0, 1.0, 1.0}, {0.0, 0.0, -1.0});
    ordinary.cast_rays(&r, &h, 1);
    return h;
  }();
  EXPECT_NEAR(hit.t_m, 1.0, 1e-12);
}

}  // namespace
}  // namespace bt::contact
