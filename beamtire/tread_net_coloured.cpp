// The coloured sweep of TreadNet::solve (tread_net.h) on large nets: the columns with held
// nodes are relaxed in colours by their position in the window interval (even, odd; on an
// odd periodic ring the last column alone), every column of a colour at once, since it
// reads only its neighbours, which have the other colour; the free runs (each bounded by
// held columns) are then solved exactly, one after another. Backward sweeps take the
// steps in reverse (runs, then the colours from the last), so the sweeps stay symmetric.
// The split into colours depends on the window and the node conditions only, and each
// column's relaxation on its neighbours only: the result is the same for every number of
// threads.
#include <algorithm>
#include <cmath>

#include "beamtire/parallel.h"
#include "beamtire/tread_net.h"

namespace bt::beamtire {

bool TreadNet::interval_uses_runs(const ColumnWindow& w, int k, const NodeSpec& spec) const {
  // A run covering a whole periodic ring has no bounding column: relax instead.
  const int len = w.length(k);
  if (!(w.full_ring() && len == nc_)) return true;
  for (int m = 0; m < len; ++m)
    if (!column_free(w.wrap(w.start(k) + m), spec)) return true;
  return false;
}

double TreadNet::colours_share(const parallel::Team& t, const DirectionStiffness& s,
                               const ColumnWindow& w, const NodeSpec& spec, double* u, double omega,
                               const Sweep& sw, ColumnScratch& sc, bool& moved) {
  const bool ring = w.full_ring();
  double change = 0.0;
  std::uint64_t tick = 0;  // the colour's phase
  auto relax = [&](const std::vector<std::pair<int, int>>& cols, long q) {
    const auto [k, m] = cols[static_cast<std::size_t>(q)];
    const int len = w.length(k);
    const int i = w.wrap(w.start(k) + m);
    const int ip = (m > 0 || ring) ? w.wrap(i - 1) : -1;
    const int in = (m < len - 1 || ring) ? w.wrap(i + 1) : -1;
    // The neighbours have the other colours: their stamps are of earlier phases.
    if (sw.skip && clean_column(ip, i, in)) {
      ++sc.skipped;
      return;
    }
    change =
        std::max(change, relax_column(s, i, ip < 0 ? nullptr : u + ip * nl_,
                                      in < 0 ? nullptr : u + in * nl_, spec, u, omega, moved, sc));
    stamp_column(i, sc, tick);
  };
  for (int cc = 0; cc < 3; ++cc) {
    const int colour = sw.forward ? cc : 2 - cc;
    tick = sw.colour_tick(colour);
    const std::vector<std::pair<int, int>>& cols = colour_[colour];
    const long nc = static_cast<long>(cols.size());
    if (spec.reaction) {
      // Why the columns of one colour may relax at once on soil: column i's Newton writes
      // only u and memo of its own elements and the pressure caches of spans i - 1 and i
      // (each span's cache is written by the elements of its two columns), and reads the
      // u of columns i - 1 and i + 1. Two columns of a colour are at least two apart
      // around the ring (column_colour), so they write disjoint spans and never read
      // what the other writes; the spans' weights (SoilContact::prepare) are set before
      // the solve. The dealing below only decides which thread takes a column.
      // A soil column's cost follows its load, which varies along the patch and over the
      // sweeps (of two contiguous halves one took twice the other's time): each thread
      // takes the next chunk of the colour when it is done with its last, chunks long
      // enough that few columns read a neighbour another thread wrote (chunks of 4 were
      // slower). Who takes which chunk varies from run to run; the bits do not.
      long& next = soil_next_[static_cast<std::size_t>(colour)];
      for (;;) {
        long c0 = 0;
#pragma omp atomic capture
        {
          c0 = next;
          next += kSoilChunk;
        }
        if (c0 >= nc) break;
        for (long q = c0; q < std::min(nc, c0 + kSoilChunk); ++q) relax(cols, q);
      }
    } else {
      for (long q = t.lo(nc); q < t.hi(nc); ++q) relax(cols, q);
    }
    t.barrier();  // a colour reads the last
  }
  return change;
}

void TreadNet::reserve_team(int threads) {
  if (team_col_.size() < static_cast<std::size_t>(threads)) {
    team_col_.resize(static_cast<std::size_t>(threads));
    for (ColumnScratch& sc : team_col_) sc.resize(static_cast<std::size_t>(nl_));
  }
  if (col_scratch_.size() < static_cast<std::size_t>(threads) * nl_)
    col_scratch_.resize(static_cast<std::size_t>(threads) * nl_);
  if (strip_c_.size() < strip_.size()) strip_c_.resize(strip_.size());
  team_change_.assign(static_cast<std::size_t>(threads), 0.0);
  team_changed_.assign(static_cast<std::size_t>(threads), 0);
}

double TreadNet::relax_colours(const DirectionStiffness& s, const ColumnWindow& w,
                               const NodeSpec& spec, double* u, double omega, const Sweep& sw,
                               bool& changed) {
  long n = 0;
  for (const auto& c : colour_) n += static_cast<long>(c.size());
  const bool par = parallel::use_team(size() >= parallel_min_elements_, n / kColumnBlock);
  const int threads = par ? parallel::team_threads() : 1;
  reserve_team(threads);
  for (long& n_next : soil_next_) n_next = 0;
  // One team for the three colours, a barrier between them.
  parallel::team(par, solve_region(spec), [&](const parallel::Team& t) {
    ColumnScratch& sc = par ? team_col_[static_cast<std::size_t>(t.id)] : col_;
    bool moved = false;
    const double change = colours_share(t, s, w, spec, u, omega, sw, sc, moved);
    team_change_[static_cast<std::size_t>(t.id)] = change;
    team_changed_[static_cast<std::size_t>(t.id)] = moved;
  });
  // max and or: exact in any order.
  double change = 0.0;
  for (int k = 0; k < threads; ++k) {
    change = std::max(change, team_change_[static_cast<std::size_t>(k)]);
    if (team_changed_[static_cast<std::size_t>(k)]) changed = true;
  }
  return change;
}

void TreadNet::plan_coloured(const ColumnWindow& w, const NodeSpec& spec) {
  ++plans_;
  const bool ring = w.full_ring();
  for (auto& c : colour_) c.clear();
  runs_.clear();
  int before = 0;  // columns of the intervals before k
  for (int k = 0; k < w.intervals(); before += w.length(k), ++k) {
    const int len = w.length(k);
    const bool use_runs = interval_uses_runs(w, k, spec);
    for (int m = 0; m < len;) {
      if (use_runs && column_free(w.wrap(w.start(k) + m), spec)) {
        int m_end = m;
        while (m_end + 1 < len && column_free(w.wrap(w.start(k) + m_end + 1), spec)) ++m_end;
        runs_.push_back({k, m, m_end, before + m});
        m = m_end + 1;
        continue;
      }
      const int c = column_colour(ring, len, m);
      colour_[c].push_back({k, m});
      ++m;
    }
  }
}

double TreadNet::sweep_coloured(const DirectionStiffness& s, const ColumnWindow& w,
                                const NodeSpec& spec, double* u, double omega, const Sweep& sw,
                                bool& changed) {
  const bool ring = w.full_ring();
  // The steps of this sweep, from the node conditions at its start: they are those of
  // the last sweep unless it moved an active set (column_free reads only the types and
  // the obstacle nodes' flags).
  if (sw.replan) plan_coloured(w, spec);
  auto runs = [&] {
    double change = 0.0;
    const long n = static_cast<long>(runs_.size());
    for (long q = 0; q < n; ++q) {
      const FreeRun& r = runs_[static_cast<std::size_t>(sw.forward ? q : n - 1 - q)];
      const int len = w.length(r.k);
      const int L = r.m1 - r.m0 + 1;
      const int i0 = w.wrap(w.start(r.k) + r.m0), i1 = w.wrap(w.start(r.k) + r.m1);
      const int il = (r.m0 > 0 || ring) ? w.wrap(i0 - 1) : -1;
      const int ir = (r.m1 < len - 1 || ring) ? w.wrap(i1 + 1) : -1;
      if (sw.skip && clean_run(il, i0, ir)) {
        ++col_.skipped;
        continue;
      }
      change = std::max(change, solve_free_run(s, i0, L, il < 0 ? nullptr : u + il * nl_,
                                               ir < 0 ? nullptr : u + ir * nl_, spec, u, changed));
      stamp_run(i0, L, sw.run_tick());
    }
    return change;
  };
  double change = sw.forward ? 0.0 : runs();
  change = std::max(change, relax_colours(s, w, spec, u, omega, sw, changed));
  if (sw.forward) change = std::max(change, runs());
  return change;
}

}  // namespace bt::beamtire
