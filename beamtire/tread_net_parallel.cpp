// The parallel (block-coloured) form of TreadNet::solve(); see tread_net.h.
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "beamtire/parallel.h"
#include "beamtire/tread_net.h"

namespace bt::beamtire {

namespace {
struct Block {
  int k, m0, m1;  // interval k, columns m0 .. m1
};
}  // namespace

TreadNet& TreadNet::worker(int t) {
  return t == 0 ? *this : *workers_[static_cast<std::size_t>(t - 1)];
}

double TreadNet::sweep_range(const DirectionStiffness& s, const ColumnWindow& w,
                             const NodeSpec& spec, int k, int m0, int m1, bool forward,
                             double omega, double* u, bool& changed) {
  const bool ring = w.full_ring();
  const int len = w.length(k);
  auto col_at = [&](int m) { return w.wrap(w.start(k) + m); };
  // The same condition as solve(): a run covering a whole periodic ring has no bounding
  // column (only possible when one block is the whole ring).
  bool use_runs = modes_;
  if (use_runs && ring && m1 - m0 + 1 == nc_) {
    bool all_free = true;
    for (int m = m0; m <= m1 && all_free; ++m) all_free = column_free(col_at(m), spec);
    use_runs = !all_free;
  }
  double change = 0.0;
  const int step = forward ? 1 : -1;
  int m = forward ? m0 : m1;
  while (m >= m0 && m <= m1) {
    const int i = col_at(m);
    if (use_runs && column_free(i, spec)) {
      int m_end = m;
      while (m_end + step >= m0 && m_end + step <= m1 && column_free(col_at(m_end + step), spec))
        m_end += step;
      const int a = std::min(m, m_end), b = std::max(m, m_end);
      const int i0 = col_at(a), i1 = col_at(b);
      const double* left = (a > 0 || ring) ? u + w.wrap(i0 - 1) * nl_ : nullptr;
      const double* right = (b < len - 1 || ring) ? u + w.wrap(i1 + 1) * nl_ : nullptr;
      change = std::max(change, solve_free_run(s, i0, b - a + 1, left, right, spec, u, changed));
      m = m_end + step;
    } else {
      const double* up = (m > 0 || ring) ? u + w.wrap(i - 1) * nl_ : nullptr;
      const double* un = (m < len - 1 || ring) ? u + w.wrap(i + 1) * nl_ : nullptr;
      change = std::max(change, relax_column(s, i, up, un, spec, u, omega, changed));
      m += step;
    }
  }
  return change;
}

SolveStats TreadNet::solve_blocked(const DirectionStiffness& s, const ColumnWindow& w,
                                   const NodeSpec& spec, double* u, double* f, double tol_m,
                                   int max_sweeps) {
  SolveStats st;
  if (w.empty()) {
    st.converged = true;
    return st;
  }
  const double rho = 2.0 * s.k_c / (s.k_0 + 2.0 * s.k_c);
  const double omega = 2.0 / (1.0 + std::sqrt(std::max(0.0, 1.0 - rho * rho)));
  const bool ring = w.full_ring();

  // Blocks and colours from the window alone. A periodic ring needs an even number of
  // blocks (its last block touches its first).
  std::vector<Block> colour[2];
  for (int k = 0; k < w.intervals(); ++k) {
    const int len = w.length(k);
    int nb = std::clamp(len / kBlockColumns, 1, kMaxBlocks);
    if (ring && nb % 2 == 1 && nb > 1) --nb;
    for (int b = 0; b < nb; ++b) {
      const int m0 = static_cast<int>(static_cast<long>(len) * b / nb);
      const int m1 = static_cast<int>(static_cast<long>(len) * (b + 1) / nb) - 1;
      colour[b % 2].push_back({k, m0, m1});
    }
  }
  // Column list (interval, position) for the element-wise passes.
  std::vector<Block> cols;
  cols.reserve(static_cast<std::size_t>(w.columns()));
  for (int k = 0; k < w.intervals(); ++k)
    for (int m = 0; m < w.length(k); ++m) cols.push_back({k, m, m});
  const long ncols = static_cast<long>(cols.size());

  const int threads = omp_get_max_threads();
  while (static_cast<int>(workers_.size()) < threads - 1)
    workers_.push_back(std::make_unique<TreadNet>(nc_, nl_));

  // Held nodes take their values first (as in solve()).
#pragma omp parallel for schedule(static)
  for (long c = 0; c < ncols; ++c) {
    if (c == 0) parallel::note_region();
    const int i = w.wrap(w.start(cols[static_cast<std::size_t>(c)].k) +
                         cols[static_cast<std::size_t>(c)].m0);
    const int base = i * nl_;
    for (int j = 0; j < nl_; ++j) {
      const std::uint8_t t = spec.type[base + j];
      if (t == kFixed || (t == kObstacle && spec.active[base + j]))
        u[base + j] = spec.value[base + j];
    }
  }

  for (int sweep = 1; sweep <= max_sweeps; ++sweep) {
    bool changed = false;
    double change = 0.0;
    const bool forward = sweep % 2 == 1;
    for (int c = 0; c < 2; ++c) {
      const std::vector<Block>& blocks = colour[forward ? c : 1 - c];
      const long nb = static_cast<long>(blocks.size());
#pragma omp parallel for schedule(static) reduction(max : change) reduction(|| : changed)
      for (long b = 0; b < nb; ++b) {
        if (b == 0) parallel::note_region();
        const Block& bl = blocks[static_cast<std::size_t>(b)];
        bool ch = false;
        change = std::max(change, worker(omp_get_thread_num())
                                      .sweep_range(s, w, spec, bl.k, bl.m0, bl.m1, forward,
                                                   omega, u, ch));
        changed = changed || ch;
      }
    }
    st.sweeps = sweep;
    st.last_change_m = change;
    if (!std::isfinite(change)) break;
    if (change <= tol_m && !changed) {
      st.converged = true;
      break;
    }
  }

  // Reactions at constrained nodes.
#pragma omp parallel for schedule(static)
  for (long c = 0; c < ncols; ++c) {
    if (c == 0) parallel::note_region();
    const int k = cols[static_cast<std::size_t>(c)].k, m = cols[static_cast<std::size_t>(c)].m0;
    const int len = w.length(k);
    const int i = w.wrap(w.start(k) + m);
    const double* up = (m > 0 || ring) ? u + w.wrap(i - 1) * nl_ : nullptr;
    const double* un = (m < len - 1 || ring) ? u + w.wrap(i + 1) * nl_ : nullptr;
    const int base = i * nl_;
    for (int j = 0; j < nl_; ++j) {
      const std::uint8_t t = spec.type[base + j];
      const bool held = t == kFixed || (t == kObstacle && spec.active[base + j]);
      f[base + j] =
          held ? apply_row(s, u + base, up, un, j) - (spec.rhs ? spec.rhs[base + j] : 0.0) : 0.0;
    }
  }
  return st;
}

}  // namespace bt::beamtire
