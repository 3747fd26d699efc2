#include "beamtire/soil_patch_solve.h"

#include <algorithm>
#include <cmath>

namespace bt::beamtire {

bool SoilPatchSolve::solve(const parallel::Team& t, int n_circ, int n_lat,
                           const std::vector<int>& contact, const double* diag, double k_c,
                           double k_l, const double* rhs, int m, double* X, const double* a_prev,
                           const double* a_next) {
  if (contact.empty()) return true;
  if (t.leader()) banded_ = factor(n_circ, n_lat, contact, diag, k_c, k_l, rhs, m, a_prev, a_next);
  t.barrier();
  if (!banded_) return false;
  substitute(n_circ, n_lat, contact, m, static_cast<int>(t.lo(m)), static_cast<int>(t.hi(m)), X);
  t.barrier();  // every column of X is written
  return true;
}

bool SoilPatchSolve::factor(int n_circ, int n_lat, const std::vector<int>& contact,
                            const double* diag, double k_c, double k_l, const double* rhs, int m,
                            const double* a_prev, const double* a_next) {
  // The patch's span around the ring: it starts after the largest run of free positions.
  occupied_.assign(static_cast<std::size_t>(n_circ), 0);
  for (int e : contact) occupied_[static_cast<std::size_t>(e / n_lat)] = 1;
  int best_gap = 0, best_end = 0, gap = 0;
  for (int t = 0; t < 2 * n_circ; ++t) {
    if (occupied_[static_cast<std::size_t>(t % n_circ)]) {
      gap = 0;
      continue;
    }
    if (++gap > best_gap && gap <= n_circ) {
      best_gap = gap;
      best_end = t % n_circ;
    }
  }
  if (best_gap == 0) return false;  // the whole ring: cyclic
  const int i0 = (best_end + 1) % n_circ, span = n_circ - best_gap;
  const int n = span * n_lat, w = n_lat, bw = 2 * w + 1;
  i0_ = i0;
  n_ = n;
  const auto row_of = [&](int e) {
    return ((e / n_lat - i0 + n_circ) % n_circ) * n_lat + e % n_lat;
  };
  slot_.assign(static_cast<std::size_t>(n), -1);
  for (std::size_t k = 0; k < contact.size(); ++k)
    slot_[static_cast<std::size_t>(row_of(contact[k]))] = static_cast<int>(k);
  // The matrix in the band: A(r, c) at band_[r bw + c - r + w], |c - r| <= w.
  band_.assign(static_cast<std::size_t>(n * bw), 0.0);
  y_.assign(static_cast<std::size_t>(n * m), 0.0);
  double* const B = band_.data();
  auto at = [&](int r, int c) -> double& { return B[r * bw + c - r + w]; };
  for (int r = 0; r < n; ++r) {
    const int k = slot_[static_cast<std::size_t>(r)];
    if (k < 0) {
      at(r, r) = 1.0;  // not in contact: x = 0, uncoupled
      continue;
    }
    at(r, r) = diag[k];
    for (int q = 0; q < m; ++q) y_[static_cast<std::size_t>(q * n + r)] = rhs[k * m + q];
    const int e = contact[static_cast<std::size_t>(k)];
    const int j = e % n_lat;
    if (j > 0 && slot_[static_cast<std::size_t>(r - 1)] >= 0) at(r, r - 1) = -k_l;
    if (j < n_lat - 1 && slot_[static_cast<std::size_t>(r + 1)] >= 0) at(r, r + 1) = -k_l;
    if (r >= n_lat && slot_[static_cast<std::size_t>(r - n_lat)] >= 0)
      at(r, r - n_lat) = a_prev ? a_prev[k] : -k_c;
    if (r + n_lat < n && slot_[static_cast<std::size_t>(r + n_lat)] >= 0)
      at(r, r + n_lat) = a_next ? a_next[k] : -k_c;
  }
  // Banded LU (Doolittle, row by row, in place): L below the diagonal (unit diagonal), U
  // on and above it.
  for (int r = 0; r < n; ++r) {
    const int c0 = std::max(0, r - w), c1 = std::min(n - 1, r + w);
    for (int c = c0; c <= c1; ++c) {
      double sum = at(r, c);
      for (int t = std::max(c0, c - w); t < std::min(r, c); ++t) sum -= at(r, t) * at(t, c);
      at(r, c) = c < r ? sum / at(c, c) : sum;
    }
  }
  return true;
}

void SoilPatchSolve::substitute(int n_circ, int n_lat, const std::vector<int>& contact, int m,
                                int q0, int q1, double* X) {
  const int n = n_, w = n_lat, bw = 2 * w + 1;
  const double* const B = band_.data();
  auto at = [&](int r, int c) { return B[r * bw + c - r + w]; };
  // L y = b, then U x = y, for each right-hand side q0 .. q1 - 1 (stored one after
  // another: threads writing different right-hand sides share no cache line).
  for (int q = q0; q < q1; ++q) {
    double* const Y = y_.data() + static_cast<std::size_t>(q) * static_cast<std::size_t>(n);
    for (int r = 0; r < n; ++r)
      for (int t = std::max(0, r - w); t < r; ++t) Y[r] -= at(r, t) * Y[t];
    for (int r = n - 1; r >= 0; --r) {
      for (int t = r + 1; t <= std::min(n - 1, r + w); ++t) Y[r] -= at(r, t) * Y[t];
      Y[r] *= 1.0 / at(r, r);
    }
    for (int e : contact) {
      const int r = ((e / n_lat - i0_ + n_circ) % n_circ) * n_lat + e % n_lat;
      X[static_cast<std::size_t>(e * m + q)] = Y[r];
    }
  }
}

}  // namespace bt::beamtire
