// Broadphase returns every object whose exact AABB overlaps the query and none whose
// bounding-sphere box misses it (brute force), the nearest object wins across many, and 1 and 2
// threads give bit-identical ray results on every ground type.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "contact/heightfield_ground.h"
#include "contact/heightfield_mesh.h"
#include "contact/scene_ground.h"
#include "contact_test_util.h"

namespace bt::contact {
namespace {

using testing_util::pose;
using testing_util::ray;

std::vector<SceneShape> many_boxes(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-50, 50), us(0.05, 0.5), ua(-1, 1);
  std::vector<SceneShape> out;
  for (int k = 0; k < n; ++k) {
    SceneShape s;
    s.type = SceneShape::Type::box;
    s.size_m = {us(rng), us(rng), us(rng)};
    s.X_WS = pose({ux(rng), ux(rng), 0.0}, 0.1 * ua(rng), 0.1 * ua(rng), 3 * ua(rng));
    out.push_back(s);
  }
  return out;
}

std::vector<Ray> tyre_rays(const Eigen::Vector3d& hub, int n_circ, int n_lat, double r) {
  std::vector<Ray> rays;
  for (int j = 0; j < n_lat; ++j) {
    const double y = -0.1 + 0.2 * (j + 0.5) / n_lat;
    for (int k = 0; k < n_circ; ++k) {
      const double th = 2 * M_PI * k / n_circ;
      rays.push_back(ray(hub + Eigen::Vector3d(0, y, 0), {std::sin(th), 0, -std::cos(th)}, r));
    }
  }
  return rays;
}

TEST(Broadphase, ReturnsEveryOverlappingObjectAndNoFarOne) {
  const auto shapes = many_boxes(1000, 3);
  const SceneGround g(shapes);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-50, 50);
  int total_exact = 0;
  for (int q = 0; q < 50; ++q) {
    const Eigen::Vector3d c(u(rng), u(rng), 0.0);
    const Aabb box{c - Eigen::Vector3d(2, 2, 1), c + Eigen::Vector3d(2, 2, 1)};
    // FCL bounds a rotated box by its circumscribed sphere: the broadphase must
    // return every object whose exact AABB overlaps and none whose sphere box does not.
    const std::vector<int> got = g.broadphase(box);
    int exact_count = 0;
    for (int k = 0; k < 1000; ++k) {
      const Eigen::Vector3d p = shapes[k].X_WS.translation();
      const Eigen::Vector3d e = shapes[k].X_WS.linear().cwiseAbs() * (0.5 * shapes[k].size_m);
      const Eigen::Vector3d s = Eigen::Vector3d::Constant((0.5 * shapes[k].size_m).norm());
      auto overlaps = [&](const Eigen::Vector3d& h) {
        return ((p + h).array() >= box.lo_W.array()).all() &&
               ((p - h).array() <= box.hi_W.array()).all();
      };
      const bool returned = std::binary_search(got.begin(), got.end(), k);
      if (overlaps(e)) {
        ++exact_count;
        EXPECT_TRUE(returned) << "query " << q << " missed object " << k;
      }
      if (!overlaps(s * (1 + 1e-12))) {
        EXPECT_FALSE(returned) << "query " << q << " object " << k;
      }
    }
    total_exact += exact_count;
  }
  EXPECT_GT(total_exact, 20);
}

TEST(Broadphase, NearestObjectWinsAndOthersAreIgnored) {
  auto shapes = many_boxes(1000, 8);
  // Two cleats under the hub: the higher one (nearer) must win.
  SceneShape a, b;
  a.type = b.type = SceneShape::Type::box;
  a.size_m = {0.02, 0.5, 0.02};
  b.size_m = {0.02, 0.5, 0.05};
  a.X_WS = pose({100.0, 0.0, 0.01}, 0, 0, 0);
  b.X_WS = pose({100.0, 0.0, 0.025}, 0, 0, 0);
  shapes.push_back(a);
  shapes.push_back(b);
  const SceneGround g(shapes);
  const RayHit h = g.cast_ray(ray({100.0, 0.0, 0.3}, {0, 0, -1}));
  EXPECT_EQ(h.object, 1001);
  EXPECT_NEAR(h.t_m, 0.25, 1e-12);
}

template <class G>
void expect_thread_invariant(G& g, const std::vector<Ray>& rays, int min_hits) {
  std::vector<RayHit> h1(rays.size()), h2(rays.size());
  g.set_threads(1);
  g.cast_rays(rays.data(), h1.data(), rays.size());
  g.set_threads(2);
  g.cast_rays(rays.data(), h2.data(), rays.size());
  int hits = 0;
  for (std::size_t k = 0; k < rays.size(); ++k) {
    hits += h1[k].hit();
    ASSERT_EQ(std::memcmp(&h1[k].t_m, &h2[k].t_m, sizeof(double)), 0) << k;
    ASSERT_EQ(std::memcmp(h1[k].normal_W.data(), h2[k].normal_W.data(), 3 * sizeof(double)), 0);
    ASSERT_EQ(h1[k].object, h2[k].object);
  }
  EXPECT_GE(hits, min_hits);
}

TEST(Threads, OneAndTwoThreadsAreBitIdentical) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  std::vector<double> h;
  for (int k = 0; k < 201 * 101; ++k) h.push_back(u(rng));
  auto grid = std::make_shared<terrain::HeightGrid>(201, 101, -1.0, -0.5, 0.01, 0.01, h);
  const auto rays = tyre_rays({0.0, 0.0, 0.27}, 360, 30, 0.3);
  HeightfieldGround fast(grid);
  expect_thread_invariant(fast, rays, 1000);
  SceneShape m;
  m.type = SceneShape::Type::mesh;
  m.mesh = std::make_shared<TriangleMesh>(heightfield_mesh(*grid, 1.0));
  SceneGround mesh({m});
  expect_thread_invariant(mesh, rays, 1000);
  auto shapes = many_boxes(200, 1);
  SceneShape cleat;
  cleat.type = SceneShape::Type::box;
  cleat.size_m = {0.02, 1.0, 0.02};
  cleat.X_WS = pose({0.05, 0.0, 0.01}, 0, 0, 0);
  SceneShape floor;
  floor.type = SceneShape::Type::halfspace;
  shapes.push_back(cleat);
  shapes.push_back(floor);
  SceneGround scene(shapes);
  expect_thread_invariant(scene, rays, 1000);
}

}  // namespace
}  // namespace bt::contact
