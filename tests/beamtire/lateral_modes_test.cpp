// The lateral mode transforms: both back-ends against the closed-form modes, against
// each other (1e-12), and the tread net's solution with each back-end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "beamtire/lateral_modes.h"
#include "beamtire/tread_net.h"

namespace bt::beamtire {
namespace {

using Method = LateralModes::Method;

// phi_m(j) = c_m cos(pi m (j + 1/2) / N), written out from the definition.
double mode(int n, int m, int j) {
  const double c = m == 0 ? std::sqrt(1.0 / n) : std::sqrt(2.0 / n);
  return c * std::cos(std::numbers::pi * m * (j + 0.5) / n);
}

std::vector<double> random_column(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  std::vector<double> r(static_cast<std::size_t>(n));
  for (double& x : r) x = d(gen);
  return r;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) m = std::max(m, std::abs(a[k] - b[k]));
  return m;
}

TEST(LateralModes, BothMethodsGiveTheClosedFormModes) {
  for (int n : {1, 2, 3, 5, 8, 24, 47, 48, 64, 101}) {
    for (Method method : {Method::dense, Method::fftw}) {
      const LateralModes modes(n, method);
      for (int j : {0, n / 2, n - 1}) {
        std::vector<double> e(static_cast<std::size_t>(n), 0.0), a(e.size());
        e[static_cast<std::size_t>(j)] = 1.0;
        modes.to_modes(e.data(), a.data());
        for (int m = 0; m < n; ++m)
          ASSERT_NEAR(a[static_cast<std::size_t>(m)], mode(n, m, j), 1e-14) << n << " " << m;
      }
      for (int m = 0; m < n; ++m)
        EXPECT_NEAR(modes.eigenvalue(m), 2.0 - 2.0 * std::cos(std::numbers::pi * m / n), 1e-15);
    }
  }
}

TEST(LateralModes, DenseAndFftwAgreeTo1e12AndInvertEachOther) {
  for (int n : {1, 2, 7, 24, 48, 100, 257, 1024}) {
    const LateralModes dense(n, Method::dense), fftw(n, Method::fftw);
    const std::vector<double> r = random_column(n, static_cast<unsigned>(n));
    std::vector<double> ad(r.size()), af(r.size()), vd(r.size()), vf(r.size());
    dense.to_modes(r.data(), ad.data());
    fftw.to_modes(r.data(), af.data());
    EXPECT_LT(max_abs_diff(ad, af), 1e-12) << n;
    std::vector<double> ad_copy = ad;
    dense.from_modes(ad_copy.data(), vd.data());
    fftw.from_modes(ad.data(), vf.data());
    EXPECT_LT(max_abs_diff(vd, vf), 1e-12) << n;
    // Orthonormal basis: back from the modes is the column itself.
    EXPECT_LT(max_abs_diff(vf, r), 1e-12) << n;
  }
}

TEST(LateralModes, FftwServesMoreLayersThanTheDenseTable) {
  const int n = 3 * LateralModes::kDenseMaxLayers;
  EXPECT_THROW(LateralModes(n, Method::dense), std::invalid_argument);
  EXPECT_EQ(LateralModes::automatic(n), Method::fftw);
  const LateralModes fftw(n, Method::fftw);
  const std::vector<double> r = random_column(n, 7u);
  std::vector<double> a(r.size()), v(r.size());
  fftw.to_modes(r.data(), a.data());
  // Parseval: an orthonormal transform keeps the 2-norm.
  double nr = 0.0, na = 0.0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    nr += r[k] * r[k];
    na += a[k] * a[k];
  }
  EXPECT_NEAR(na, nr, 1e-12 * nr);
  fftw.from_modes(a.data(), v.data());
  EXPECT_LT(max_abs_diff(v, r), 1e-12);
}

// The same net solved with either back-end: a loaded free strip around an obstacle
// patch, so that free runs (the transforms) and constrained columns both take part.
TEST(LateralModes, TreadNetSolutionIsTheSameWithEitherMethod) {
  const int nc = 90;
  const DirectionStiffness s{400.0, 250.0, 1000.0};
  for (int nl : {6, 64}) {
    std::vector<double> u_of[2];
    for (Method method : {Method::dense, Method::fftw}) {
      TreadNet net(nc, nl, method);
      ASSERT_EQ(net.lateral_method(), method);
      const auto n = static_cast<std::size_t>(nc * nl);
      std::vector<NodeType> type(n, NodeType::free);
      std::vector<std::uint8_t> active(n, 0);
      std::vector<double> value(n, 0.0), rhs(n, 0.0), u(n, 0.0), f(n, 0.0);
      for (int i = 30; i < 45; ++i)
        for (int j = 0; j < nl; ++j) {
          const auto e = static_cast<std::size_t>(i * nl + j);
          type[e] = NodeType::obstacle;
          value[e] = -0.01 * std::sin(std::numbers::pi * (i - 30) / 15.0) *
                     (1.0 + 0.3 * std::cos(3.0 * j / nl));
        }
      rhs[static_cast<std::size_t>(70 * nl + nl / 3)] = 2.0;
      ColumnWindow w;
      w.reset(nc);
      std::vector<int> seeds{35, 70};
      w.build(seeds, 20);
      const NodeSpec spec{type.data(), value.data(), rhs.data(), active.data()};
      ASSERT_TRUE(net.solve(s, w, spec, u.data(), f.data(), 1e-15, 100000).converged) << nl;
      u_of[method == Method::dense ? 0 : 1] = u;
    }
    double peak = 0.0;
    for (double x : u_of[0]) peak = std::max(peak, std::abs(x));
    EXPECT_LT(max_abs_diff(u_of[0], u_of[1]), 1e-12 * peak) << nl;
  }
}

}  // namespace
}  // namespace bt::beamtire
