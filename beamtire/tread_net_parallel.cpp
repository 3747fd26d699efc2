// The parallel form of TreadNet::solve_free_run (see tread_net.h): the same
// operations in the same order for every number, spread over threads by columns (the
// mode transforms) and by modes (the tridiagonal solves along the run).
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "beamtire/parallel.h"
#include "beamtire/tread_net.h"

namespace bt::beamtire {

double TreadNet::solve_free_run_parallel(const DirectionStiffness& s, int i0, int L,
                                         const double* left, const double* right,
                                         const NodeSpec& spec, double* u, bool& changed) {
  const int nl = nl_;
  const int nc = nc_;
  if (strip_c_.size() < strip_.size()) strip_c_.resize(strip_.size());
  double* const strip = strip_.data();
  double* const strip_c = strip_c_.data();
  auto col = [&](int k) { return ((i0 + k) % nc + nc) % nc; };
  double change = 0.0;
  bool moved = false;
  const int threads = omp_get_max_threads();
  if (col_scratch_.size() < static_cast<std::size_t>(threads) * nl)
    col_scratch_.resize(static_cast<std::size_t>(threads) * nl);
  double* const scratch = col_scratch_.data();
#pragma omp parallel
  {
    parallel::note_region(parallel::Region::net_solve);
    double* const vcol = scratch + static_cast<std::size_t>(omp_get_thread_num()) * nl;
    // Mode amplitudes of the right-hand side, column by column.
#pragma omp for schedule(static)
    for (int k = 0; k < L; ++k)
      strip_rhs(s, k, L, col(k), left, right, spec, vcol, strip + static_cast<std::size_t>(k) * nl);
      // One tridiagonal system along the run per mode; the elimination factors go to
      // strip_c_, the eliminated right-hand side overwrites the amplitudes in place.
#pragma omp for schedule(static)
    for (int m = 0; m < nl; ++m) {
      const double d = s.k_0 + s.k_l * modes_.eigenvalue(m) + 2.0 * s.k_c;
      const double off = -s.k_c;
      double cprev = 0.0, dprev = 0.0;
      for (int k = 0; k < L; ++k) {
        const std::size_t km = static_cast<std::size_t>(k) * nl + m;
        const double r = strip[km];
        const double a = k == 0 ? 0.0 : off;
        const double piv = d - a * cprev;
        cprev = (k == L - 1 ? 0.0 : off) / piv;
        dprev = (r - a * dprev) / piv;
        strip_c[km] = cprev;
        strip[km] = dprev;
      }
      double x = strip[static_cast<std::size_t>(L - 1) * nl + m];
      for (int k = L - 2; k >= 0; --k) {
        const std::size_t km = static_cast<std::size_t>(k) * nl + m;
        x = strip[km] - strip_c[km] * x;
        strip[km] = x;
      }
    }
    // Back to the elements (the same row-by-row accumulation as solve_free_run).
#pragma omp for schedule(static) reduction(max : change) reduction(|| : moved)
    for (int k = 0; k < L; ++k) {
      bool m = false;
      change = std::max(
          change, strip_back(col(k), strip + static_cast<std::size_t>(k) * nl, vcol, spec, u, m));
      moved = moved || m;
    }
  }
  if (moved) changed = true;
  return change;
}

}  // namespace bt::beamtire
