// The two heightfield back-ends, grid lookup (fast path) and FCL mesh, describe the
// same solid: they must agree on gaps and normals to 1e-9 m at random rays; the hit
// point must lie on the HeightGrid surface; a flat heightfield must answer like a plane.
#include <gtest/gtest.h>

#include <malloc.h>

#include <cstdio>
#include <random>

#include "contact/heightfield_ground.h"
#include "contact/heightfield_mesh.h"
#include "contact/scene_ground.h"
#include "contact_test_util.h"

namespace bt::contact {
namespace {

using testing_util::ray;

std::shared_ptr<const terrain::HeightGrid> rough_grid(int nx, int ny, double amp, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amp, amp);
  std::vector<double> h;
  for (int k = 0; k < nx * ny; ++k) h.push_back(u(rng));
  return std::make_shared<terrain::HeightGrid>(nx, ny, -0.7, -0.4, 0.05, 0.04, h);
}

std::unique_ptr<SceneGround> fcl_path(const terrain::HeightGrid& g, double base_depth) {
  SceneShape s;
  s.type = SceneShape::Type::mesh;
  s.mesh = std::make_shared<TriangleMesh>(heightfield_mesh(g, base_depth));
  return std::make_unique<SceneGround>(std::vector<SceneShape>{s});
}

TEST(HeightfieldPaths, GridAndFclAgreeOnRandomRays) {
  const auto grid = rough_grid(31, 23, 0.03, 5);
  const HeightfieldGround fast(grid, 0.5);
  const auto mesh = fcl_path(*grid, 0.5);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> ux(-0.9, 1.0), uy(-0.6, 0.7), uz(-0.1, 0.5), s(-1, 1);
  int hits = 0, surface = 0, inside = 0, walls = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d o(ux(rng), uy(rng), uz(rng));
    // Mostly downward rays like a tyre's lower elements, some in any direction.
    Eigen::Vector3d d(s(rng), s(rng), k % 4 == 0 ? s(rng) : -1.0 - s(rng) * s(rng));
    const Ray r = ray(o, d, 0.6);
    const RayHit a = fast.cast_ray(r), b = mesh->cast_ray(r);
    ASSERT_EQ(a.hit(), b.hit()) << "ray " << k << " t " << a.t_m << " vs " << b.t_m;
    if (!a.hit()) continue;
    ++hits;
    EXPECT_NEAR(a.t_m, b.t_m, 1e-9) << k;
    EXPECT_NEAR((a.normal_W - b.normal_W).norm(), 0.0, 1e-9) << k;
    const Eigen::Vector3d p = o + a.t_m * r.dir_W;
    if (a.t_m == 0.0) {
      ++inside;
    } else if (std::abs(a.normal_W.z()) > 1e-12) {
      ++surface;  // on the top surface: the point lies on HeightGrid's surface
      EXPECT_NEAR(p.z(), grid->height(p.x(), p.y()), 1e-9) << k;
      EXPECT_NEAR((a.normal_W - grid->normal(p.x(), p.y())).norm(), 0.0, 1e-9) << k;
    } else {
      ++walls;
    }
  }
  EXPECT_GT(surface, 3000);
  EXPECT_GT(inside, 100);
  EXPECT_GT(walls, 10);
  EXPECT_GT(hits, surface);
}

TEST(HeightfieldPaths, FlatHeightfieldAnswersLikeAPlane) {
  const auto grid = std::make_shared<terrain::HeightGrid>(41, 41, -2.0, -2.0, 0.1, 0.1,
                                                          std::vector<double>(1681, 0.02));
  const HeightfieldGround fast(grid);
  const auto mesh = fcl_path(*grid, 1.0);
  const PlaneGround plane(Eigen::Vector3d::UnitZ(), 0.02);
  // A tyre's 1080 radial rays from a hub at 0.28 m, well inside the extent.
  std::vector<Ray> rays;
  for (int k = 0; k < 1080; ++k) {
    const double th = 2 * M_PI * k / 1080.0;
    rays.push_back(ray({0.13, -0.21, 0.28}, {std::sin(th), 0.0, -std::cos(th)}, 0.3));
  }
  std::vector<RayHit> hp(rays.size()), hf(rays.size()), hm(rays.size());
  plane.cast_rays(rays.data(), hp.data(), rays.size());
  fast.cast_rays(rays.data(), hf.data(), rays.size());
  mesh->cast_rays(rays.data(), hm.data(), rays.size());
  int n_hit = 0;
  for (std::size_t k = 0; k < rays.size(); ++k) {
    ASSERT_EQ(hp[k].hit(), hf[k].hit()) << k;
    ASSERT_EQ(hp[k].hit(), hm[k].hit()) << k;
    if (!hp[k].hit()) continue;
    ++n_hit;
    EXPECT_NEAR(hf[k].t_m, hp[k].t_m, 1e-12);
    EXPECT_NEAR(hm[k].t_m, hp[k].t_m, 1e-12);
    EXPECT_NEAR((hf[k].normal_W - hp[k].normal_W).norm(), 0.0, 1e-15);
    EXPECT_NEAR((hm[k].normal_W - hp[k].normal_W).norm(), 0.0, 1e-15);
  }
  // The sector within reach: |angle| < acos(0.26 / 0.3) = 29.93 deg, 2 x 89 rays + 1.
  EXPECT_EQ(n_hit, 179);
}

TEST(HeightfieldPaths, OutsideTheExtentThereIsNoGround) {
  const auto grid = rough_grid(5, 5, 0.01, 1);
  const HeightfieldGround fast(grid);
  EXPECT_FALSE(fast.cast_ray(ray({5.0, 0.0, 0.3}, {0, 0, -1}, 10.0)).hit());
  EXPECT_TRUE(fast.cast_ray(ray({-0.6, -0.3, 0.3}, {0, 0, -1}, 10.0)).hit());
  EXPECT_FALSE(fast.may_touch({{5, 5, -1}, {6, 6, 1}}));
  EXPECT_TRUE(fast.may_touch({{-1, -1, -0.005}, {0, 0, 1}}));
}

}  // namespace
}  // namespace bt::contact

namespace bt::contact {
namespace {

TEST(BadRays, NonFiniteRaysAreMissesNotCrashes) {
  const auto grid = rough_grid(9, 9, 0.01, 3);
  const HeightfieldGround fast(grid);
  const auto mesh = fcl_path(*grid, 1.0);
  SceneShape b;
  b.type = SceneShape::Type::box;
  b.size_m = {1, 1, 1};
  const SceneGround box({b});
  const double nan = std::nan("");
  for (const Ground* g : {static_cast<const Ground*>(&fast), static_cast<const Ground*>(mesh.get()),
                          static_cast<const Ground*>(&box)}) {
    Ray r = ray({0.0, 0.0, 0.3}, {0, 0, -1});
    r.origin_W.x() = nan;
    EXPECT_FALSE(g->cast_ray(r).hit());
    r = ray({0.0, 0.0, 0.3}, {0, 0, -1});
    r.dir_W.z() = nan;
    EXPECT_FALSE(g->cast_ray(r).hit());
    r = ray({0.0, 0.0, 0.3}, {0, 0, -1});
    r.t_max_m = nan;
    EXPECT_FALSE(g->cast_ray(r).hit());
  }
}

}  // namespace
}  // namespace bt::contact

#if defined(__SANITIZE_ADDRESS__)
#define BT_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BT_UNDER_ASAN 1
#endif
#endif

namespace bt::contact {
namespace {

#ifndef BT_UNDER_ASAN
// Heap bytes in use (glibc's allocator: small chunks plus mmapped ones).
std::size_t heap_in_use() {
  const struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
}
#endif

// The FCL back-end's memory per heightfield cell is what docs/contact.md states and
// the ground factory's warning uses: measured on two grid sizes, each within 15 %.
TEST(HeightfieldPaths, FclBackEndHoldsTheDocumentedBytesPerCell) {
#ifdef BT_UNDER_ASAN
  GTEST_SKIP() << "ASan's allocator does not report through mallinfo2";
#else
  for (const auto& [nx, ny] : {std::pair{401, 41}, std::pair{201, 161}}) {
    const auto grid = rough_grid(nx, ny, 0.03, 3);
    const double cells = static_cast<double>((nx - 1) * (ny - 1));
    const std::size_t before = heap_in_use();
    const auto scene = fcl_path(*grid, 0.5);
    const double measured = static_cast<double>(heap_in_use() - before) / cells;
    const double predicted = fcl_heightfield_bytes(nx, ny) / cells;
    std::printf("%d x %d nodes: %.0f bytes per cell measured, %.0f predicted\n", nx, ny, measured,
                predicted);
    EXPECT_NEAR(measured, predicted, 0.15 * predicted) << nx << " x " << ny;
  }
#endif
}

}  // namespace
}  // namespace bt::contact
