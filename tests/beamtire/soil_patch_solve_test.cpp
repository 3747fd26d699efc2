// The soil Jacobian's patch system (beamtire/soil_patch_solve.h) against a dense solve
// of the same equations written out row by row.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "beamtire/soil_patch_solve.h"

namespace bt::beamtire {
namespace {

// Residual-free dense reference: A x = r with A assembled from the stated equations.
// a_prev, a_next (optional, per contact element): the coefficients of x_(i-1,j) and
// x_(i+1,j) in place of -kc.
Eigen::MatrixXd dense_solution(int nc, int nl, const std::vector<int>& contact,
                               const std::vector<double>& diag, double kc, double kl,
                               const std::vector<double>& rhs, int m,
                               const std::vector<double>* a_prev = nullptr,
                               const std::vector<double>* a_next = nullptr) {
  const auto n = static_cast<Eigen::Index>(contact.size());
  std::vector<int> index(static_cast<std::size_t>(nc * nl), -1);
  for (Eigen::Index k = 0; k < n; ++k)
    index[static_cast<std::size_t>(contact[static_cast<std::size_t>(k)])] = static_cast<int>(k);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), R(n, m);
  for (Eigen::Index k = 0; k < n; ++k) {
    const int e = contact[static_cast<std::size_t>(k)], i = e / nl, j = e % nl;
    A(k, k) = diag[static_cast<std::size_t>(k)];
    const int nb[4] = {((i + 1) % nc) * nl + j, ((i + nc - 1) % nc) * nl + j, j > 0 ? e - 1 : -1,
                       j < nl - 1 ? e + 1 : -1};
    const auto kk_ = static_cast<std::size_t>(k);
    const double coef[4] = {a_next ? (*a_next)[kk_] : -kc, a_prev ? (*a_prev)[kk_] : -kc, -kl, -kl};
    for (int t = 0; t < 4; ++t) {
      if (nb[t] < 0) continue;
      const int q = index[static_cast<std::size_t>(nb[t])];
      if (q >= 0) A(k, q) += coef[t];
    }
    for (int c = 0; c < m; ++c) R(k, c) = rhs[static_cast<std::size_t>(k * m + c)];
  }
  return A.lu().solve(R);
}

TEST(SoilPatchSolve, MatchesADenseSolveAcrossTheRingSeamWithHoles) {
  const int nc = 40, nl = 3, m = 6;
  const double kc = 7.0e5, kl = 3.0e5;
  // A patch across the seam (i = 36 .. 39, 0 .. 5) with a missing element and a missing
  // position, plus a separate island.
  std::vector<int> contact;
  for (int i : {36, 37, 38, 39, 0, 1, 2, 4, 5, 20, 21})
    for (int j = 0; j < nl; ++j)
      if (!(i == 1 && j == 2)) contact.push_back(i * nl + j);
  std::vector<double> diag, rhs;
  for (std::size_t k = 0; k < contact.size(); ++k) {
    const int j = contact[k] % nl, deg = (j > 0) + (j < nl - 1);
    diag.push_back(1e5 + 2.0 * kc + kl * deg + 1e3 * static_cast<double>(k));
    for (int c = 0; c < m; ++c) rhs.push_back(std::sin(1.0 + static_cast<double>(k * m + c)));
  }
  std::vector<double> X(static_cast<std::size_t>(nc * nl * m), 42.0);
  SoilPatchSolve s;
  ASSERT_TRUE(s.solve(nc, nl, contact, diag.data(), kc, kl, rhs.data(), m, X.data()));
  const Eigen::MatrixXd ref = dense_solution(nc, nl, contact, diag, kc, kl, rhs, m);
  double scale = 0.0;
  for (Eigen::Index k = 0; k < ref.rows(); ++k)
    scale = std::max(scale, ref.row(k).cwiseAbs().maxCoeff());
  for (std::size_t k = 0; k < contact.size(); ++k)
    for (int c = 0; c < m; ++c)
      EXPECT_NEAR(X[static_cast<std::size_t>(contact[k] * m + c)],
                  ref(static_cast<Eigen::Index>(k), c), 1e-12 * scale);
  EXPECT_EQ(X[static_cast<std::size_t>((10 * nl) * m)], 42.0);  // not in contact: untouched
}

TEST(SoilPatchSolve, NonsymmetricCircumferentialCouplingMatchesADenseSolve) {
  // The soil's coupling through shared columns makes the coefficients of x_(i-1,j) and
  // x_(i+1,j) differ row by row (and from the transposed entries): -kc plus a share.
  const int nc = 30, nl = 4, m = 3;
  const double kc = 5.0e5, kl = 2.0e5;
  std::vector<int> contact;
  for (int i : {27, 28, 29, 0, 1, 2, 3, 5, 6})
    for (int j = 0; j < nl; ++j)
      if (!(i == 2 && j == 1)) contact.push_back(i * nl + j);
  std::vector<double> diag, rhs, a_prev, a_next;
  for (std::size_t k = 0; k < contact.size(); ++k) {
    const int j = contact[k] % nl, deg = (j > 0) + (j < nl - 1);
    const double x = static_cast<double>(k);
    a_prev.push_back(-kc + 3.0e5 * (1.0 + std::sin(x)));
    a_next.push_back(-kc + 2.0e5 * (1.0 + std::cos(0.7 * x)));
    diag.push_back(1e5 + 2.0 * kc + kl * deg + 1.5e6);
    for (int c = 0; c < m; ++c) rhs.push_back(std::cos(2.0 + static_cast<double>(k * m + c)));
  }
  std::vector<double> X(static_cast<std::size_t>(nc * nl * m), 0.0);
  SoilPatchSolve s;
  ASSERT_TRUE(s.solve(nc, nl, contact, diag.data(), kc, kl, rhs.data(), m, X.data(), a_prev.data(),
                      a_next.data()));
  const Eigen::MatrixXd ref =
      dense_solution(nc, nl, contact, diag, kc, kl, rhs, m, &a_prev, &a_next);
  const double scale = ref.cwiseAbs().maxCoeff();
  for (std::size_t k = 0; k < contact.size(); ++k)
    for (int c = 0; c < m; ++c)
      EXPECT_NEAR(X[static_cast<std::size_t>(contact[k] * m + c)],
                  ref(static_cast<Eigen::Index>(k), c), 1e-12 * scale);
}

TEST(SoilPatchSolve, TeamSplitsTheRightHandSidesAndMatchesTheDenseSolve) {
  // Six right-hand sides (as the soil Jacobian's) over a team of two: the leader
  // factorises, each thread substitutes its share; every thread reports the same verdict
  // and the solution is the dense one (and the serial solve's, bit for bit).
  const int nc = 24, nl = 3, m = 6;
  const double kc = 4.0e5, kl = 1.5e5;
  std::vector<int> contact;
  for (int i : {20, 21, 22, 23, 0, 1, 2, 4})
    for (int j = 0; j < nl; ++j) contact.push_back(i * nl + j);
  std::vector<double> diag, rhs, a_prev, a_next;
  for (std::size_t k = 0; k < contact.size(); ++k) {
    const double x = static_cast<double>(k);
    a_prev.push_back(-kc + 2.0e5 * (1.0 + std::sin(1.3 * x)));
    a_next.push_back(-kc + 1.0e5 * (1.0 + std::cos(x)));
    diag.push_back(2.0e5 + 2.0 * kc + 2.0 * kl + 1.0e6);
    for (int c = 0; c < m; ++c) rhs.push_back(std::sin(1.0 + static_cast<double>(k * m + c)));
  }
  const auto n_x = static_cast<std::size_t>(nc * nl * m);
  std::vector<double> serial(n_x, 0.0), team(n_x, 0.0);
  SoilPatchSolve s1;
  ASSERT_TRUE(s1.solve(nc, nl, contact, diag.data(), kc, kl, rhs.data(), m, serial.data(),
                       a_prev.data(), a_next.data()));
  SoilPatchSolve s2;
  int ok[2] = {-1, -1}, size = 0;
#pragma omp parallel num_threads(2)
  {
    const parallel::Team t{omp_get_thread_num(), omp_get_num_threads()};
    if (t.leader()) size = t.size;
    ok[t.id] = s2.solve(t, nc, nl, contact, diag.data(), kc, kl, rhs.data(), m, team.data(),
                        a_prev.data(), a_next.data())
                   ? 1
                   : 0;
  }
  ASSERT_EQ(size, 2) << "no team of two";
  EXPECT_EQ(ok[0], 1);
  EXPECT_EQ(ok[1], 1);
  EXPECT_TRUE(serial == team) << "the team's solution differs from the serial one";
  const Eigen::MatrixXd ref =
      dense_solution(nc, nl, contact, diag, kc, kl, rhs, m, &a_prev, &a_next);
  const double scale = ref.cwiseAbs().maxCoeff();
  for (std::size_t k = 0; k < contact.size(); ++k)
    for (int c = 0; c < m; ++c)
      EXPECT_NEAR(team[static_cast<std::size_t>(contact[k] * m + c)],
                  ref(static_cast<Eigen::Index>(k), c), 1e-12 * scale);
}

TEST(SoilPatchSolve, RefusesAContactClosingTheRing) {
  const int nc = 8, nl = 2;
  std::vector<int> contact;
  for (int i = 0; i < nc; ++i) contact.push_back(i * nl);
  std::vector<double> diag(contact.size(), 5.0), rhs(contact.size(), 1.0), X(16, 0.0);
  SoilPatchSolve s;
  EXPECT_FALSE(s.solve(nc, nl, contact, diag.data(), 1.0, 1.0, rhs.data(), 1, X.data()));
}

}  // namespace
}  // namespace bt::beamtire
