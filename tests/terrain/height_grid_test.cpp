// The heightfield surface: two linear triangles per cell (documented in height_grid.h).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "terrain/height_grid.h"

namespace bt::terrain {
namespace {

HeightGrid plane_grid(double a, double b, double c) {
  const int nx = 7, ny = 5;
  std::vector<double> h;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) h.push_back(a + b * (-1.0 + 0.25 * i) + c * (2.0 + 0.5 * j));
  return HeightGrid(nx, ny, -1.0, 2.0, 0.25, 0.5, h);
}

TEST(HeightGrid, ReproducesAnInclinedPlaneExactly) {
  // Linear interpolation on triangles is exact for a linear function.
  const double a = 0.1, b = 0.3, c = -0.2;
  const HeightGrid g = plane_grid(a, b, c);
  const Eigen::Vector3d n_exact = Eigen::Vector3d(-b, -c, 1.0).normalized();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(g.x0_m(), g.x1_m()), uy(g.y0_m(), g.y1_m());
  for (int k = 0; k < 200; ++k) {
    const double x = ux(rng), y = uy(rng);
    EXPECT_NEAR(g.height(x, y), a + b * x + c * y, 1e-14);
    EXPECT_NEAR((g.normal(x, y) - n_exact).norm(), 0.0, 1e-14);
  }
}

TEST(HeightGrid, MatchesNodesAndCellEdges) {
  std::vector<double> h = {0.0, 0.1, 0.4, 0.2, -0.3, 0.5, 0.7, 0.0, 0.2};
  const HeightGrid g(3, 3, 0.0, 0.0, 1.0, 2.0, h);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(g.height(i * 1.0, j * 2.0), g.node(i, j));
  // On a cell edge the surface is the linear interpolation of the two end nodes.
  EXPECT_NEAR(g.height(0.3, 0.0), 0.7 * 0.0 + 0.3 * 0.1, 1e-15);
  EXPECT_NEAR(g.height(1.0, 3.0), 0.5 * (-0.3) + 0.5 * 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(g.min_height_m(), -0.3);
  EXPECT_DOUBLE_EQ(g.max_height_m(), 0.7);
}

TEST(HeightGrid, DiffersFromBilinearByTheStatedBoundAtCellCentre) {
  // Saddle cell h = x y: bilinear gives 1/4 at the centre, the diagonal (0,0)-(1,1)
  // triangulation gives 1/2; the documented bound is |h00 - h10 - h01 + h11| / 4.
  const HeightGrid g(2, 2, 0.0, 0.0, 1.0, 1.0, {0.0, 0.0, 0.0, 1.0});
  EXPECT_NEAR(g.height(0.5, 0.5) - 0.25, 0.25, 1e-15);
  // Off the diagonal, in the lower triangle (u > v) nodes 00, 10, 11: h = v.
  EXPECT_NEAR(g.height(0.8, 0.3), 0.3, 1e-15);
  EXPECT_NEAR(g.height(0.3, 0.8), 0.3, 1e-15);  // upper triangle: h = u
}

TEST(HeightGrid, RefusesCoordinatesBeyondTheLimit) {
  std::vector<double> h(4, 0.0);
  h[3] = 2e9;
  try {
    HeightGrid(2, 2, 0, 0, 1, 1, h);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("reaches 2e+09 m"), std::string::npos) << e.what();
  }
  // The far corner counts: x0 + dx = 2e9 m.
  EXPECT_THROW(HeightGrid(2, 2, 0, 0, 2e9, 1, std::vector<double>(4, 0.0)), std::invalid_argument);
  EXPECT_NO_THROW(HeightGrid(2, 2, -5e8, 0, 1e9, 1, std::vector<double>(4, 0.0)));
}

TEST(HeightGrid, RefusesUnusableGrids) {
  EXPECT_THROW(HeightGrid(1, 5, 0, 0, 1, 1, std::vector<double>(5, 0.0)), std::invalid_argument);
  EXPECT_THROW(HeightGrid(2, 2, 0, 0, 0.0, 1, std::vector<double>(4, 0.0)), std::invalid_argument);
  EXPECT_THROW(HeightGrid(2, 2, 0, 0, 1, -1, std::vector<double>(4, 0.0)), std::invalid_argument);
  EXPECT_THROW(HeightGrid(2, 2, 0, 0, 1, 1, std::vector<double>(3, 0.0)), std::invalid_argument);
  try {
    HeightGrid(2, 2, 0, 0, 1, 1, {0.0, std::nan(""), 0.0, 0.0});
    FAIL() << "NaN accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(i=1, j=0)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bt::terrain
