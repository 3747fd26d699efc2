// The coloured solve of a large net in a single team stage (see TreadNet::solve_in_team):
// one stage per solve (inside a tyre's evaluation handed to its crew, otherwise one fork)
// instead of one per sweep, per large free run and for the reactions. Each step does the
// operations of its serial form on the same blocks, so the result does not depend on the
// thread count.
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "beamtire/parallel.h"
#include "beamtire/tread_net.h"

namespace bt::beamtire {

double TreadNet::run_share(const parallel::Team& t, const DirectionStiffness& s, int i0, int L,
                           const double* left, const double* right, const NodeSpec& spec, double* u,
                           double* vcol, bool& changed) {
  const int nl = nl_;
  const int nc = nc_;
  double* const strip = strip_.data();
  double* const strip_c = strip_c_.data();
  auto col = [&](int k) { return ((i0 + k) % nc + nc) % nc; };
  // Mode amplitudes of the right-hand side, column by column.
  for (long k = t.lo(L); k < t.hi(L); ++k)
    strip_rhs(s, static_cast<int>(k), L, col(static_cast<int>(k)), left, right, spec, vcol,
              strip + static_cast<std::size_t>(k) * nl);
  t.barrier();
  // One tridiagonal system along the run per mode; the elimination factors go to
  // strip_c_, the eliminated right-hand side overwrites the amplitudes in place.
  for (long m = t.lo(nl); m < t.hi(nl); ++m) {
    const double d = s.k_0 + s.k_l * modes_.eigenvalue(static_cast<int>(m)) + 2.0 * s.k_c;
    const double off = -s.k_c;
    double cprev = 0.0, dprev = 0.0;
    for (int k = 0; k < L; ++k) {
      const std::size_t km = static_cast<std::size_t>(k) * nl + static_cast<std::size_t>(m);
      const double r = strip[km];
      const double a = k == 0 ? 0.0 : off;
      const double piv = d - a * cprev;
      cprev = (k == L - 1 ? 0.0 : off) / piv;
      dprev = (r - a * dprev) / piv;
      strip_c[km] = cprev;
      strip[km] = dprev;
    }
    double x = strip[static_cast<std::size_t>(L - 1) * nl + static_cast<std::size_t>(m)];
    for (int k = L - 2; k >= 0; --k) {
      const std::size_t km = static_cast<std::size_t>(k) * nl + static_cast<std::size_t>(m);
      x = strip[km] - strip_c[km] * x;
      strip[km] = x;
    }
  }
  t.barrier();
  // Back to the elements (the same row-by-row accumulation as solve_free_run).
  double change = 0.0;
  for (long k = t.lo(L); k < t.hi(L); ++k)
    change = std::max(
        change, strip_back(col(static_cast<int>(k)), strip + static_cast<std::size_t>(k) * nl, vcol,
                           spec, u, changed));
  t.barrier();  // the next run reuses the strip
  return change;
}

double TreadNet::solve_free_run_parallel(const DirectionStiffness& s, int i0, int L,
                                         const double* left, const double* right,
                                         const NodeSpec& spec, double* u, bool& changed) {
  const int threads = parallel::team_threads();
  reserve_team(threads);
  parallel::team(true, parallel::Region::net_solve, [&](const parallel::Team& t) {
    double* const vcol = col_scratch_.data() + static_cast<std::size_t>(t.id) * nl_;
    bool moved = false;
    team_change_[static_cast<std::size_t>(t.id)] =
        run_share(t, s, i0, L, left, right, spec, u, vcol, moved);
    team_changed_[static_cast<std::size_t>(t.id)] = moved;
  });
  double change = 0.0;  // max and or: exact in any order
  for (int k = 0; k < threads; ++k) {
    change = std::max(change, team_change_[static_cast<std::size_t>(k)]);
    if (team_changed_[static_cast<std::size_t>(k)]) changed = true;
  }
  return change;
}

double TreadNet::runs_share(const parallel::Team& t, const DirectionStiffness& s,
                            const ColumnWindow& w, const NodeSpec& spec, double* u, const Sweep& sw,
                            double* vcol, bool& moved, long& skipped) {
  const bool ring = w.full_ring();
  double change = 0.0;
  const long n = static_cast<long>(runs_.size());
  long dealt = 0;  // small runs dealt out so far
  auto bounds = [&](const FreeRun& r, int& i0, int& i1, int& il, int& ir) {
    const int len = w.length(r.k);
    i0 = w.wrap(w.start(r.k) + r.m0);
    i1 = w.wrap(w.start(r.k) + r.m1);
    il = (r.m0 > 0 || ring) ? w.wrap(i0 - 1) : -1;
    ir = (r.m1 < len - 1 || ring) ? w.wrap(i1 + 1) : -1;
  };
  if (sw.skip) {
    // The clean runs decided before any is solved (a solved run's stamps would make it
    // look clean to a thread that decides later), so every thread deals the same runs.
    if (t.leader()) {
      run_clean_.assign(static_cast<std::size_t>(n), 0);
      for (long q = 0; q < n; ++q) {
        int i0 = 0, i1 = 0, il = 0, ir = 0;
        bounds(runs_[static_cast<std::size_t>(q)], i0, i1, il, ir);
        run_clean_[static_cast<std::size_t>(q)] = clean_run(il, i0, ir);
        skipped += run_clean_[static_cast<std::size_t>(q)];
      }
    }
    t.barrier();
  }
  for (long q = 0; q < n; ++q) {
    const long qq = sw.forward ? q : n - 1 - q;
    if (sw.skip && run_clean_[static_cast<std::size_t>(qq)]) continue;
    const FreeRun& r = runs_[static_cast<std::size_t>(qq)];
    const int L = r.m1 - r.m0 + 1;
    int i0 = 0, i1 = 0, il = 0, ir = 0;
    bounds(r, i0, i1, il, ir);
    const double* left = il < 0 ? nullptr : u + il * nl_;
    const double* right = ir < 0 ? nullptr : u + ir * nl_;
    if (L >= kTeamRunMinColumns || static_cast<long>(L) * nl_ >= parallel_min_elements_) {
      t.barrier();  // the small runs are done with the strip
      change = std::max(change, run_share(t, s, i0, L, left, right, spec, u, vcol, moved));
      if (t.leader()) stamp_run(i0, L, sw.run_tick());
    } else if (dealt++ % t.size == t.id) {
      const auto at = static_cast<std::size_t>(r.at);
      const RunScratch sc{strip_.data() + at * static_cast<std::size_t>(nl_), tri_c_.data() + at,
                          tri_d_.data() + at, vcol};
      change = std::max(change, free_run_serial(s, i0, L, left, right, spec, u, moved, sc));
      stamp_run(i0, L, sw.run_tick());
    }
  }
  t.barrier();  // the colours read the runs' columns
  return change;
}

SolveStats TreadNet::solve_in_team(const DirectionStiffness& s, const ColumnWindow& w,
                                   const NodeSpec& spec, double* u, double* f, double tol_m,
                                   int max_sweeps, double omega) {
  SolveStats st;
  const int threads = parallel::team_threads();
  reserve_team(threads);
  const std::uint64_t tick0 = tick_ + 1;  // sweep k's phases: tick0 + 4 (k - 1) + 0 .. 3
  long run_skips = 0;                     // written by the leader only
  parallel::team(true, solve_region(spec), [&](const parallel::Team& t) {
    const std::size_t id = static_cast<std::size_t>(t.id);
    ColumnScratch& sc = team_col_[id];
    double* const vcol = col_scratch_.data() + id * static_cast<std::size_t>(nl_);
    // The held nodes' values (solve()), this thread's columns; the first plan's barrier
    // orders them before any sweep.
    const long cols = w.columns();
    w.for_columns(t.lo(cols), t.hi(cols), [&](int i) { set_held(i, spec, u); });
    bool changed_before = true;  // the first sweep plans and relaxes every column
    for (int sweep = 1; sweep <= max_sweeps; ++sweep) {
      const Sweep sw{sweep_forward(sweep, true, spec), skip_clean_ && !changed_before,
                     changed_before, tick0 + 4 * static_cast<std::uint64_t>(sweep - 1)};
      // The plan of the last sweep stands unless it moved an active set (sweep_coloured).
      if (t.leader()) {
        if (sw.replan) plan_coloured(w, spec);
        for (long& n_next : soil_next_) n_next = 0;  // the soil colours' chunk counters
      }
      t.barrier();
      bool moved = false;
      double change = sw.forward ? 0.0 : runs_share(t, s, w, spec, u, sw, vcol, moved, run_skips);
      change = std::max(change, colours_share(t, s, w, spec, u, omega, sw, sc, moved));
      if (sw.forward)
        change = std::max(change, runs_share(t, s, w, spec, u, sw, vcol, moved, run_skips));
      team_change_[id] = change;
      team_changed_[id] = moved;
      t.barrier();
      // Every thread reduces (max and or: exact) and so takes the same decision; the
      // per-thread results are rewritten only after the next sweep's plan barrier.
      double all = 0.0;
      bool changed = false;
      for (int k = 0; k < t.size; ++k) {
        all = std::max(all, team_change_[static_cast<std::size_t>(k)]);
        if (team_changed_[static_cast<std::size_t>(k)]) changed = true;
      }
      const bool done = !std::isfinite(all) || (all <= tol_m && !changed);
      changed_before = changed;
      if (t.leader()) {
        st.sweeps = sweep;
        st.last_change_m = all;
        st.converged = std::isfinite(all) && all <= tol_m && !changed;
      }
      if (done) break;
    }
    reactions_share(t, s, w, spec, u, f);
  });
  tick_ = tick0 + 4 * static_cast<std::uint64_t>(st.sweeps);
  st.skipped = run_skips;
  for (const ColumnScratch& c : team_col_) st.skipped += c.skipped;
  st.plans = plans_;
  return st;
}

}  // namespace bt::beamtire
