#include "beamtire/soil_patch_solve.h"

#include <algorithm>
#include <cmath>

namespace bt::beamtire {

bool SoilPatchSolve::solve(int n_circ, int n_lat, const std::vector<int>& contact,
                           const double* diag, double k_c, double k_l, const double* rhs, int m,
                           double* X) {
  if (contact.empty()) return true;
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
  const int n = span * n_lat, w = n_lat;
  const auto row_of = [&](int e) {
    return ((e / n_lat - i0 + n_circ) % n_circ) * n_lat + e % n_lat;
  };
  slot_.assign(static_cast<std::size_t>(n), -1);
  for (std::size_t k = 0; k < contact.size(); ++k)
    slot_[static_cast<std::size_t>(row_of(contact[k]))] = static_cast<int>(k);
  // The matrix in the band: A(r, r - d) at band_[r (w + 1) + d].
  band_.assign(static_cast<std::size_t>(n * (w + 1)), 0.0);
  y_.assign(static_cast<std::size_t>(n * m), 0.0);
  auto at = [&](int r, int d) -> double& {
    return band_[static_cast<std::size_t>(r * (w + 1) + d)];
  };
  for (int r = 0; r < n; ++r) {
    const int k = slot_[static_cast<std::size_t>(r)];
    if (k < 0) {
      at(r, 0) = 1.0;  // not in contact: x = 0, uncoupled
      continue;
    }
    at(r, 0) = diag[k];
    for (int q = 0; q < m; ++q) y_[static_cast<std::size_t>(r * m + q)] = rhs[k * m + q];
    const int e = contact[static_cast<std::size_t>(k)];
    if (e % n_lat > 0 && slot_[static_cast<std::size_t>(r - 1)] >= 0) at(r, 1) = -k_l;
    if (r >= n_lat && slot_[static_cast<std::size_t>(r - n_lat)] >= 0) at(r, n_lat) -= k_c;
  }
  // Banded Cholesky, in place: L(r, c) for c in [r - w, r] at B[r (w + 1) + r - c].
  double* const B = band_.data();
  double* const Y = y_.data();
  const int bw = w + 1;
  for (int r = 0; r < n; ++r) {
    double* Lr = B + r * bw;
    for (int c = std::max(0, r - w); c <= r; ++c) {
      const double* Lc = B + c * bw;
      double sum = Lr[r - c];
      for (int t = std::max(0, r - w); t < c; ++t) sum -= Lr[r - t] * Lc[c - t];
      Lr[r - c] = r == c ? std::sqrt(sum) : sum / Lc[0];
    }
  }
  // L y = b, then L^T x = y; the m right-hand sides side by side.
  for (int r = 0; r < n; ++r) {
    double* yr = Y + r * m;
    const double* Lr = B + r * bw;
    for (int t = std::max(0, r - w); t < r; ++t) {
      const double l = Lr[r - t];
      const double* yt = Y + t * m;
      for (int q = 0; q < m; ++q) yr[q] -= l * yt[q];
    }
    const double inv = 1.0 / Lr[0];
    for (int q = 0; q < m; ++q) yr[q] *= inv;
  }
  for (int r = n - 1; r >= 0; --r) {
    double* yr = Y + r * m;
    for (int t = r + 1; t <= std::min(n - 1, r + w); ++t) {
      const double l = B[t * bw + t - r];
      const double* yt = Y + t * m;
      for (int q = 0; q < m; ++q) yr[q] -= l * yt[q];
    }
    const double inv = 1.0 / B[r * bw];
    for (int q = 0; q < m; ++q) yr[q] *= inv;
  }
  for (std::size_t k = 0; k < contact.size(); ++k) {
    const int r = row_of(contact[k]);
    for (int q = 0; q < m; ++q)
      X[static_cast<std::size_t>(contact[k] * m + q)] = y_[static_cast<std::size_t>(r * m + q)];
  }
  return true;
}

}  // namespace bt::beamtire
