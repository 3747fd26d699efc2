// The net's equilibrium against closed forms and an independent dense assembly of the
// force equations (3.6)/(3.12)/(3.18).
#include <gtest/gtest.h>

#include <omp.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "beamtire/parallel.h"
#include "beamtire/tread_net.h"

namespace bt::beamtire {
namespace {

// Green's function of a periodic chain of N nodes, neighbour springs k, anchors s, for
// a unit point load: u_i = cosh(a (N/2 - |i|)) / (2 k sinh a sinh(a N / 2)),
// cosh a = 1 + s / (2 k).
double chain_green(int N, double k, double s, int di) {
  di = std::abs(di) % N;
  const double a = std::acosh(1.0 + s / (2.0 * k));
  return std::cosh(a * (0.5 * N - di)) / (2.0 * k * std::sinh(a) * std::sinh(0.5 * a * N));
}

// The full matrix A of one direction, assembled element by element from the force
// laws (circumferential neighbours periodic, lateral neighbours open).
Eigen::MatrixXd dense_A(int nc, int nl, const DirectionStiffness& s) {
  const int n = nc * nl;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  auto id = [&](int i, int j) { return ((i + nc) % nc) * nl + j; };
  for (int i = 0; i < nc; ++i)
    for (int j = 0; j < nl; ++j) {
      const int e = id(i, j);
      A(e, e) += s.k_0;
      for (int di : {-1, 1}) {
        A(e, e) += s.k_c;
        A(e, id(i + di, j)) -= s.k_c;
      }
      for (int dj : {-1, 1}) {
        if (j + dj < 0 || j + dj >= nl) continue;
        A(e, e) += s.k_l;
        A(e, id(i, j + dj)) -= s.k_l;
      }
    }
  return A;
}

struct Arrays {
  explicit Arrays(int n)
      : type(static_cast<std::size_t>(n), NodeType::free),
        active(static_cast<std::size_t>(n), 0),
        value(static_cast<std::size_t>(n), 0.0),
        rhs(static_cast<std::size_t>(n), 0.0),
        u(static_cast<std::size_t>(n), 0.0),
        f(static_cast<std::size_t>(n), 0.0) {}
  NodeSpec spec() { return {type.data(), value.data(), rhs.data(), active.data()}; }
  std::vector<NodeType> type;
  std::vector<std::uint8_t> active;
  std::vector<double> value, rhs, u, f;
};

ColumnWindow full_window(int nc) {
  ColumnWindow w;
  w.reset(nc);
  std::vector<int> seeds{0};
  w.build(seeds, nc);
  return w;
}

TEST(TreadNet, PeriodicChainPointLoadMatchesClosedForm) {
  const int nc = 41;
  const DirectionStiffness s{2000.0, 0.0, 500.0};
  TreadNet net(nc, 1);
  Arrays a(nc);
  const int load = 7;
  a.rhs[load] = 10.0;
  const ColumnWindow w = full_window(nc);
  ASSERT_TRUE(w.full_ring());
  const SolveStats st = net.solve(s, w, a.spec(), a.u.data(), a.f.data(), 1e-16, 100000);
  ASSERT_TRUE(st.converged);
  for (int i = 0; i < nc; ++i) {
    const double expect = 10.0 * chain_green(nc, s.k_c, s.k_0, i - load);
    EXPECT_NEAR(a.u[i], expect, 1e-10 * 10.0 * chain_green(nc, s.k_c, s.k_0, 0)) << i;
  }
}

TEST(TreadNet, NetPointLoadMatchesLateralModeSumAndDenseSolve) {
  const int nc = 24, nl = 5;
  const DirectionStiffness s{300.0, 800.0, 100.0};
  TreadNet net(nc, nl);
  Arrays a(nc * nl);
  const int li = 3, lj = 1;
  a.rhs[li * nl + lj] = 1.0;
  const ColumnWindow w = full_window(nc);
  ASSERT_TRUE(net.solve(s, w, a.spec(), a.u.data(), a.f.data(), 1e-16, 100000).converged);
  // Lateral modes of the open chain: cos(pi n (j + 1/2) / nl), eigenvalue 2 - 2cos(pi n/nl).
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nc * nl);
  rhs(li * nl + lj) = 1.0;
  const Eigen::VectorXd dense = dense_A(nc, nl, s).ldlt().solve(rhs);
  for (int i = 0; i < nc; ++i)
    for (int j = 0; j < nl; ++j) {
      double g = 0.0;
      for (int m = 0; m < nl; ++m) {
        const double norm = m == 0 ? 1.0 / nl : 2.0 / nl;
        const double phi_j = std::cos(std::numbers::pi * m * (j + 0.5) / nl);
        const double phi_l = std::cos(std::numbers::pi * m * (lj + 0.5) / nl);
        const double sm = s.k_0 + s.k_l * (2.0 - 2.0 * std::cos(std::numbers::pi * m / nl));
        g += norm * phi_j * phi_l * chain_green(nc, s.k_c, sm, i - li);
      }
      EXPECT_NEAR(a.u[i * nl + j], g, 1e-10 * a.u[li * nl + lj]);
      EXPECT_NEAR(dense(i * nl + j), g, 1e-12 * a.u[li * nl + lj]);
    }
}

TEST(TreadNet, HaloTruncationErrorBoundedByGreenTolerance) {
  const int nc = 400;
  const DirectionStiffness s{100.0, 100.0, 5000.0};
  const double tol = 1e-8;
  const int halo = halo_columns(s, tol, nc);
  EXPECT_LT(halo, 12);  // thesis stiffnesses: the response dies within a few elements
  TreadNet net(nc, 3);
  Arrays full(nc * 3), local(nc * 3);
  full.rhs[100 * 3 + 1] = local.rhs[100 * 3 + 1] = 50.0;
  ColumnWindow w;
  w.reset(nc);
  std::vector<int> seeds{100};
  w.build(seeds, halo);
  EXPECT_EQ(w.columns(), 2 * halo + 1);
  ASSERT_TRUE(
      net.solve(s, full_window(nc), full.spec(), full.u.data(), full.f.data(), 1e-18, 100000)
          .converged);
  ASSERT_TRUE(
      net.solve(s, w, local.spec(), local.u.data(), local.f.data(), 1e-18, 100000).converged);
  const double peak = full.u[100 * 3 + 1];
  for (int e = 0; e < nc * 3; ++e) EXPECT_NEAR(local.u[e], full.u[e], 2.0 * tol * peak) << e;
}

TEST(TreadNet, ObstacleProblemSatisfiesComplementarityAgainstDenseCheck) {
  // A bumpy obstacle under part of the net: verify u <= g, f <= 0, f (g - u) = 0 and
  // equilibrium A u = f with the independently assembled matrix; on 4 layers and on the
  // thesis's 3 (their column relaxation has its own instantiation, relax_column_n<3>).
  for (const int nl : {4, 3}) {
    SCOPED_TRACE(std::to_string(nl) + " layers");
    const int nc = 30;
    const DirectionStiffness s{400.0, 250.0, 1000.0};
    TreadNet net(nc, nl);
    Arrays a(nc * nl);
    for (int i = 8; i < 20; ++i)
      for (int j = 0; j < nl; ++j) {
        const int e = i * nl + j;
        a.type[e] = NodeType::obstacle;
        a.value[e] = -0.01 * std::sin(std::numbers::pi * (i - 8) / 12.0) * (1.0 + 0.3 * j) +
                     0.004 * std::cos(1.7 * i);
      }
    ASSERT_TRUE(
        net.solve(s, full_window(nc), a.spec(), a.u.data(), a.f.data(), 1e-16, 100000).converged);
    const Eigen::Map<Eigen::VectorXd> u(a.u.data(), nc * nl), f(a.f.data(), nc * nl);
    const Eigen::VectorXd r = dense_A(nc, nl, s) * u - f;
    EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-9);
    int held = 0;
    for (int e = 0; e < nc * nl; ++e) {
      EXPECT_LE(f[e], 1e-12);
      if (a.type[e] == NodeType::obstacle) {
        EXPECT_LE(u[e], a.value[e] + 1e-14);
        EXPECT_NEAR(f[e] * (a.value[e] - u[e]), 0.0, 1e-12);
        held += a.active[e];
      } else {
        EXPECT_EQ(f[e], 0.0);
      }
    }
    EXPECT_GT(held, 10);
    EXPECT_LT(held, 12 * nl);  // some obstacle nodes lift off (the bumps)
  }
}

// (A u - f)_e with A assembled from the force laws element by element (u = 0 outside the
// solved columns), for nets too large for dense_A.
double max_residual(int nc, int nl, const DirectionStiffness& s, const Arrays& a) {
  double r = 0.0;
  auto at = [&](int i, int j) { return a.u[static_cast<std::size_t>(((i + nc) % nc) * nl + j)]; };
  for (int i = 0; i < nc; ++i)
    for (int j = 0; j < nl; ++j) {
      double Au = (s.k_0 + 2.0 * s.k_c) * at(i, j) - s.k_c * (at(i - 1, j) + at(i + 1, j));
      for (int dj : {-1, 1}) {
        if (j + dj < 0 || j + dj >= nl) continue;
        Au += s.k_l * (at(i, j) - at(i, j + dj));
      }
      r = std::max(r, std::abs(Au - a.f[static_cast<std::size_t>(i * nl + j)]));
    }
  return r;
}

// The obstacle problem's sign and complementarity conditions: f <= 0 everywhere, and at
// obstacle nodes u <= g and f (g - u) = 0, with at least one node held.
void expect_obstacle_conditions(int n, const Arrays& a) {
  int held = 0;
  for (int e = 0; e < n; ++e) {
    EXPECT_LE(a.f[e], 1e-12);
    if (a.type[e] != NodeType::obstacle) continue;
    EXPECT_LE(a.u[e], a.value[e] + 1e-14);
    EXPECT_NEAR(a.f[e] * (a.value[e] - a.u[e]), 0.0, 1e-12);
    held += a.active[e];
  }
  EXPECT_GT(held, 0);
}

// Nets of TreadNet::kColouredMinElements or more sweep in colours: the obstacle problem's
// conditions (u <= g, f <= 0, f (g - u) = 0, A u = f) hold, and 1 and 2 threads give the
// same bits with the colours relaxed in parallel; on a window of two patches and on an
// odd periodic ring held everywhere (its last column is a colour of its own).
TEST(TreadNet, ColouredSweepSolvesLargeObstacleProblemsThreadIndependently) {
  const DirectionStiffness s{400.0, 250.0, 1000.0};
  for (const int nc : {1440, 1441}) {
    const int nl = 12;
    ASSERT_GE(static_cast<long>(nc) * nl, TreadNet::kColouredMinElements);
    const bool ring = nc % 2 == 1;
    ColumnWindow w;
    w.reset(nc);
    std::vector<int> seeds = ring ? std::vector<int>{0} : std::vector<int>{300, 700};
    w.build(seeds, ring ? nc : 120);
    ASSERT_EQ(w.full_ring(), ring);
    std::vector<Arrays> runs;
    for (int threads : {1, 2}) {
      SCOPED_TRACE(std::to_string(nc) + " columns, " + std::to_string(threads) + " threads");
      omp_set_num_threads(threads);
      TreadNet net(nc, nl);
      net.set_parallel_min_elements(0);
      Arrays a(nc * nl);
      for (int i = 0; i < nc; ++i) {
        const bool patch = ring || std::abs(i - 300) <= 60 || std::abs(i - 700) <= 60;
        for (int j = 0; patch && j < nl; ++j) {
          const int e = i * nl + j;
          a.type[e] = NodeType::obstacle;
          a.value[e] = -0.01 * (1.0 + 0.3 * j) + 0.004 * std::cos(1.7 * i);
        }
      }
      const long r0 = parallel::regions_entered(parallel::Region::net_solve);
      ASSERT_TRUE(net.solve(s, w, a.spec(), a.u.data(), a.f.data(), 1e-15, 100000).converged);
      if (threads == 2) {
        EXPECT_GE(parallel::regions_entered(parallel::Region::net_solve) - r0, 1);
      }
      EXPECT_LT(max_residual(nc, nl, s, a), 1e-9);
      expect_obstacle_conditions(nc * nl, a);
      runs.push_back(std::move(a));
    }
    EXPECT_TRUE(runs[0].u == runs[1].u);
    EXPECT_TRUE(runs[0].f == runs[1].f);
  }
  omp_set_num_threads(1);
}

// A large coloured net solves in a single team: one parallel region per solve (not one per
// sweep, per free run and for the reactions), with the free runs split over the team
// (threshold 0) or by the leader alone (the default threshold), and the same bits as on
// one thread; the obstacle conditions hold.
TEST(TreadNet, LargeColouredSolveForksOneTeamPerSolve) {
  const DirectionStiffness s{400.0, 250.0, 1000.0};
  const int nc = 1440, nl = 12;
  ColumnWindow w;
  w.reset(nc);
  std::vector<int> seeds{300, 700};
  w.build(seeds, 120);
  for (const long min_elements : {0L, 16384L}) {
    std::vector<Arrays> runs;
    for (int threads : {1, 2}) {
      SCOPED_TRACE(std::to_string(min_elements) + ", " + std::to_string(threads) + " threads");
      omp_set_num_threads(threads);
      TreadNet net(nc, nl);
      net.set_parallel_min_elements(min_elements);
      Arrays a(nc * nl);
      for (int i = 0; i < nc; ++i)
        for (int j = 0; j < nl; ++j) {
          const int e = i * nl + j;
          a.rhs[e] = 1.0 + 0.1 * j;  // pushes the free runs outward against the held patches
          if (std::abs(i - 300) > 40 && std::abs(i - 700) > 40) continue;
          a.type[e] = NodeType::obstacle;
          a.value[e] = -0.01 * (1.0 + 0.3 * j) + 0.004 * std::cos(1.7 * i);
        }
      const long r0 = parallel::regions_entered(parallel::Region::net_solve);
      const SolveStats st = net.solve(s, w, a.spec(), a.u.data(), a.f.data(), 1e-15, 100000);
      ASSERT_TRUE(st.converged);
      EXPECT_GE(st.sweeps, 3);
      EXPECT_EQ(parallel::regions_entered(parallel::Region::net_solve) - r0, threads == 2 ? 1 : 0);
      expect_obstacle_conditions(nc * nl, a);
      runs.push_back(std::move(a));
    }
    EXPECT_TRUE(runs[0].u == runs[1].u);
    EXPECT_TRUE(runs[0].f == runs[1].f);
  }
  omp_set_num_threads(1);
}

// A bumpy obstacle patch (types and bounds) on columns lo .. hi of an nc x nl net, shifted
// by `shift` (m): the warm-started solves of a rolling tyre see slightly moved bounds.
void bumpy_patch(Arrays& a, int nl, int lo, int hi, double shift) {
  for (int i = lo; i <= hi; ++i)
    for (int j = 0; j < nl; ++j) {
      const int e = i * nl + j;
      a.type[e] = NodeType::obstacle;
      a.value[e] =
          -0.01 * std::sin(std::numbers::pi * (i - lo + 1) / (hi - lo + 2)) * (1.0 + 0.3 * j) +
          0.004 * std::cos(1.7 * i) + shift;
    }
}

// One solve from the same start with the clean steps skipped and with every step run.
struct SkipPair {
  Arrays on, off;
  SolveStats st_on, st_off;
};

template <class Setup>
SkipPair solve_both(int nc, int nl, const DirectionStiffness& s, const ColumnWindow& w,
                    long min_elements, Setup&& setup) {
  SkipPair p{Arrays(nc * nl), Arrays(nc * nl), {}, {}};
  for (const bool skip : {true, false}) {
    TreadNet net(nc, nl);
    net.set_parallel_min_elements(min_elements);
    net.set_skip_clean(skip);
    Arrays& a = skip ? p.on : p.off;
    SolveStats& st = skip ? p.st_on : p.st_off;
    // A cold solve, then two warm-started ones on bounds moved a little each time.
    for (int solve = 0; solve < 3; ++solve) {
      setup(a, solve);
      st = net.solve(s, w, a.spec(), a.u.data(), a.f.data(), 1e-15, 100000);
      EXPECT_TRUE(st.converged) << solve;
      if (!skip) {
        EXPECT_EQ(st.skipped, 0);
      }
    }
  }
  return p;
}

void expect_same_bits(const SkipPair& p) {
  EXPECT_TRUE(p.on.u == p.off.u);
  EXPECT_TRUE(p.on.f == p.off.f);
  EXPECT_TRUE(p.on.active == p.off.active);
  EXPECT_EQ(p.st_on.sweeps, p.st_off.sweeps);
  EXPECT_EQ(p.st_on.last_change_m, p.st_off.last_change_m);
  EXPECT_GT(p.st_on.skipped, 0);  // the shortcut ran
}

// Skipping the clean steps (TreadNet::set_skip_clean) gives the bits, sweep counts and last
// changes of the full sweeps: lexicographic sweeps on a window with halo runs (the obstacle
// conditions hold) and on a whole periodic ring with fixed nodes and a point load.
TEST(TreadNet, CleanStepSkipGivesTheFullSweepsBits) {
  const DirectionStiffness s{400.0, 250.0, 1000.0};
  const int nc = 120, nl = 3;
  ColumnWindow w;
  w.reset(nc);
  std::vector<int> seeds{40, 60};
  w.build(seeds, 12);
  ASSERT_FALSE(w.full_ring());
  const SkipPair p = solve_both(nc, nl, s, w, 1L << 62, [&](Arrays& a, int solve) {
    bumpy_patch(a, nl, 40, 60, 1e-4 * solve);
  });
  expect_same_bits(p);
  expect_obstacle_conditions(nc * nl, p.on);

  const SkipPair ring = solve_both(nc, nl, s, full_window(nc), 1L << 62, [&](Arrays& a, int solve) {
    bumpy_patch(a, nl, 10, 30, -2e-4 * solve);
    for (int j = 0; j < nl; ++j) {  // a clamped column across the ring from the patch
      a.type[80 * nl + j] = NodeType::fixed;
      a.value[80 * nl + j] = 0.002 * (j + 1);
    }
    a.rhs[100 * nl + 1] = 3.0 + solve;
  });
  expect_same_bits(ring);
}

// The same on coloured nets, serial and in one team on 1 and 2 threads (also the same bits
// across thread counts), and the coloured sweep's plan is built again only after a sweep
// that moved an active set.
TEST(TreadNet, CleanStepSkipGivesTheFullColouredSweepsBits) {
  const DirectionStiffness s{400.0, 250.0, 1000.0};
  const int nc = 1440, nl = 12;
  ColumnWindow w;
  w.reset(nc);
  std::vector<int> seeds{300, 700};
  w.build(seeds, 120);
  std::vector<Arrays> team;
  for (const long min_elements : {1L << 62, 0L}) {
    for (int threads : {1, 2}) {
      if (min_elements != 0 && threads == 2) continue;
      SCOPED_TRACE(std::to_string(min_elements) + ", " + std::to_string(threads) + " threads");
      omp_set_num_threads(threads);
      const SkipPair p = solve_both(nc, nl, s, w, min_elements, [&](Arrays& a, int solve) {
        bumpy_patch(a, nl, 250, 350, 1e-4 * solve);
        bumpy_patch(a, nl, 660, 740, -1e-4 * solve);
      });
      expect_same_bits(p);
      expect_obstacle_conditions(nc * nl, p.on);
      EXPECT_LT(max_residual(nc, nl, s, p.on), 1e-9);
      EXPECT_GE(p.st_on.plans, 1);
      EXPECT_LT(p.st_on.plans, p.st_on.sweeps);
      EXPECT_EQ(p.st_on.plans, p.st_off.plans);
      if (min_elements == 0) team.push_back(p.on);
    }
  }
  ASSERT_EQ(team.size(), 2u);
  EXPECT_TRUE(team[0].u == team[1].u);
  EXPECT_TRUE(team[0].f == team[1].f);
  omp_set_num_threads(1);
}

TEST(ColumnWindow, MergesAndWrapsIntervals) {
  ColumnWindow w;
  w.reset(20);
  std::vector<int> seeds{18, 1, 9};
  w.build(seeds, 1);
  // [17..19] and [0..2] merge across 0; [8..10] separate.
  ASSERT_EQ(w.intervals(), 2);
  EXPECT_EQ(w.columns(), 9);
  std::vector<int> cols;
  w.for_each_column([&](int i) { cols.push_back(i); });
  EXPECT_EQ(cols, (std::vector<int>{8, 9, 10, 17, 18, 19, 0, 1, 2}));
  // The same columns as contiguous ranges: the wrapping interval in two.
  std::vector<std::pair<int, int>> ranges;
  w.for_each_range([&](int i0, int count) { ranges.emplace_back(i0, count); });
  EXPECT_EQ(ranges, (std::vector<std::pair<int, int>>{{8, 3}, {17, 3}, {0, 3}}));
  seeds = {0, 10};
  w.build(seeds, 5);
  EXPECT_TRUE(w.full_ring());
  EXPECT_EQ(w.columns(), 20);
  ranges.clear();
  w.for_each_range([&](int i0, int count) { ranges.emplace_back(i0, count); });
  EXPECT_EQ(ranges, (std::vector<std::pair<int, int>>{{0, 20}}));
}

}  // namespace
}  // namespace bt::beamtire
