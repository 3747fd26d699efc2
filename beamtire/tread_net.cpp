#include "beamtire/tread_net.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "beamtire/parallel.h"

namespace bt::beamtire {

void ColumnWindow::reset(int n_circ) {
  n_circ_ = n_circ;
  start_.clear();
  len_.clear();
  start_.reserve(static_cast<std::size_t>(n_circ));
  len_.reserve(static_cast<std::size_t>(n_circ));
  total_ = 0;
  full_ = false;
}

void ColumnWindow::build(std::vector<int>& seeds, int halo) {
  start_.clear();
  len_.clear();
  total_ = 0;
  full_ = false;
  if (seeds.empty()) return;
  // Seeds come one per candidate element, a column's N_l in a row: dropping the
  // adjacent repeats first leaves the sort a column list.
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  if (2 * static_cast<long>(halo) + 1 >= n_circ_) {
    full_ = true;
  } else {
    // Intervals [lo, hi] inclusive, possibly beyond [0, N_c) before wrapping.
    int lo = seeds[0] - halo, hi = seeds[0] + halo;
    for (std::size_t k = 1; k < seeds.size(); ++k) {
      if (seeds[k] - halo <= hi + 1) {
        hi = seeds[k] + halo;
      } else {
        start_.push_back(lo);
        len_.push_back(hi - lo + 1);
        lo = seeds[k] - halo;
        hi = seeds[k] + halo;
      }
    }
    start_.push_back(lo);
    len_.push_back(hi - lo + 1);
    // The last interval may reach around to the first one.
    if (start_.size() > 1) {
      const int last_hi = start_.back() + len_.back() - 1;
      if (start_.front() + n_circ_ <= last_hi + 1) {
        const int merged_hi = start_.front() + len_.front() - 1 + n_circ_;
        len_.back() = merged_hi - start_.back() + 1;
        start_.erase(start_.begin());
        len_.erase(len_.begin());
      }
    }
    for (std::size_t k = 0; k < start_.size(); ++k) {
      if (len_[k] >= n_circ_) full_ = true;
      total_ += len_[k];
    }
  }
  if (full_) {
    start_.assign(1, 0);
    len_.assign(1, n_circ_);
    total_ = n_circ_;
    return;
  }
  for (int& s : start_) s = wrap(s);
}

TreadNet::TreadNet(int n_circ, int n_lat)
    : TreadNet(n_circ, n_lat, LateralModes::automatic(n_lat)) {}

TreadNet::TreadNet(int n_circ, int n_lat, LateralModes::Method lateral)
    : nc_(n_circ), nl_(n_lat), modes_(std::max(n_lat, 1), lateral) {
  if (n_circ < 3 || n_lat < 1) throw std::invalid_argument("tread net: need N_c >= 3, N_l >= 1");
  const auto n = static_cast<std::size_t>(n_lat);
  col_.resize(n);
  strip_.resize(static_cast<std::size_t>(n_circ) * n);
  tri_c_.resize(static_cast<std::size_t>(n_circ));
  tri_d_.resize(static_cast<std::size_t>(n_circ));
  tri_r_.resize(static_cast<std::size_t>(n_circ));
  relaxed_at_.assign(static_cast<std::size_t>(n_circ), 0);
  changed_at_.assign(static_cast<std::size_t>(n_circ), 0);
  settled_.assign(static_cast<std::size_t>(n_circ), 0);
}

bool TreadNet::column_free(int i, const NodeSpec& spec) const {
  const int base = i * nl_;
  for (int j = 0; j < nl_; ++j) {
    const NodeType t = spec.type[base + j];
    if (t == NodeType::fixed || t == NodeType::soil ||
        (t == NodeType::obstacle && spec.active[base + j]))
      return false;
  }
  return true;
}

void TreadNet::strip_rhs(const DirectionStiffness& s, int k, int L, int i, const double* left,
                         const double* right, const NodeSpec& spec, double* rcol, double* a) const {
  // Mode amplitudes of the right-hand side: the bounding columns' pull on the end
  // columns plus any on-site force.
  const int nl = nl_;
  std::fill_n(a, nl, 0.0);
  const bool first = k == 0, last = k == L - 1;
  const double* rhs = spec.rhs ? spec.rhs + i * nl : nullptr;
  if (!rhs && !(first && left) && !(last && right)) return;
  for (int j = 0; j < nl; ++j) {
    double r = rhs ? rhs[j] : 0.0;
    if (first && left) r += s.k_c * left[j];
    if (last && right) r += s.k_c * right[j];
    rcol[j] = r;
  }
  modes_.to_modes(rcol, a);
}

double TreadNet::solve_free_run(const DirectionStiffness& s, int i0, int L, const double* left,
                                const double* right, const NodeSpec& spec, double* u,
                                bool& changed) {
  // Inside an outer team (several tyres evaluated at once) the serial form: the same
  // numbers without a nested fork.
  if (static_cast<long>(L) * nl_ >= parallel_min_elements_ && parallel::team_available())
    return solve_free_run_parallel(s, i0, L, left, right, spec, u, changed);
  return free_run_serial(s, i0, L, left, right, spec, u, changed,
                         RunScratch{strip_.data(), tri_c_.data(), tri_d_.data(), col_.x.data()});
}

double TreadNet::free_run_serial(const DirectionStiffness& s, int i0, int L, const double* left,
                                 const double* right, const NodeSpec& spec, double* u,
                                 bool& changed, const RunScratch& sc) const {
  const int nl = nl_;
  double* const strip = sc.strip;
  auto col = [&](int k) { return ((i0 + k) % nc_ + nc_) % nc_; };
  for (int k = 0; k < L; ++k)
    strip_rhs(s, k, L, col(k), left, right, spec, sc.x, strip + static_cast<std::size_t>(k) * nl);
  // One tridiagonal system along the run per mode.
  for (int m = 0; m < nl; ++m) {
    const double d = s.k_0 + s.k_l * modes_.eigenvalue(m) + 2.0 * s.k_c;
    const double off = -s.k_c;
    double cprev = 0.0, dprev = 0.0;
    for (int k = 0; k < L; ++k) {
      const double r = strip[static_cast<std::size_t>(k) * nl + m];
      const double a = k == 0 ? 0.0 : off;
      const double piv = d - a * cprev;
      cprev = (k == L - 1 ? 0.0 : off) / piv;
      dprev = (r - a * dprev) / piv;
      sc.tri_c[k] = cprev;
      sc.tri_d[k] = dprev;
    }
    double x = sc.tri_d[L - 1];
    strip[static_cast<std::size_t>(L - 1) * nl + m] = x;
    for (int k = L - 2; k >= 0; --k) {
      x = sc.tri_d[k] - sc.tri_c[k] * x;
      strip[static_cast<std::size_t>(k) * nl + m] = x;
    }
  }
  // Back to the elements: v_j = sum over m of phi_m,j a_m.
  double change = 0.0;
  for (int k = 0; k < L; ++k) {
    change = std::max(change, strip_back(col(k), strip + static_cast<std::size_t>(k) * nl, sc.x,
                                         spec, u, changed));
  }
  return change;
}

double TreadNet::strip_back(int i, double* a, double* vcol, const NodeSpec& spec, double* u,
                            bool& changed) const {
  const int nl = nl_;
  double* uc = u + i * nl;
  modes_.from_modes(a, vcol);
  double change = 0.0;
  for (int j = 0; j < nl; ++j) {
    const double v = vcol[j];
    change = std::max(change, std::abs(v - uc[j]));
    uc[j] = v;
    // An inactive obstacle node pushed through its bound joins the active set; the
    // next sweep treats its column as constrained.
    const int e = i * nl + j;
    if (spec.type[e] == NodeType::obstacle && v > spec.value[e]) {
      spec.active[e] = 1;
      changed = true;
    }
  }
  return change;
}

double TreadNet::apply_row(const DirectionStiffness& s, const double* u, const double* up,
                           const double* un, int j) const {
  double lat = 0.0;
  int deg = 0;
  if (j > 0) {
    lat += u[j - 1];
    ++deg;
  }
  if (j < nl_ - 1) {
    lat += u[j + 1];
    ++deg;
  }
  const double circ = (up ? up[j] : 0.0) + (un ? un[j] : 0.0);
  return (s.k_0 + 2.0 * s.k_c + s.k_l * deg) * u[j] - s.k_l * lat - s.k_c * circ;
}

double TreadNet::relax_column(const DirectionStiffness& s, int i, const double* up,
                              const double* un, const NodeSpec& spec, double* u_all, double omega,
                              bool& changed, ColumnScratch& sc) const {
  // The thesis net's three layers with the loops' bounds known (the same operations).
  if (nl_ == 3) return relax_column_n<3>(s, i, up, un, spec, u_all, omega, changed, sc);
  return relax_column_n<0>(s, i, up, un, spec, u_all, omega, changed, sc);
}

template <int NL>
double TreadNet::relax_column_n(const DirectionStiffness& s, int i, const double* up,
                                const double* un, const NodeSpec& spec, double* u_all, double omega,
                                bool& changed, ColumnScratch& sc) const {
  const int nl = NL > 0 ? NL : nl_;
  const int base = i * nl;
  double* u = u_all + base;
  const NodeType* type = spec.type + base;
  const double* value = spec.value + base;
  bool constrained = false;
  for (int j = 0; j < nl; ++j) {
    const double circ = (up ? up[j] : 0.0) + (un ? un[j] : 0.0);
    sc.b[j] = (spec.rhs ? spec.rhs[base + j] : 0.0) + s.k_c * circ;
    const int deg = (j > 0) + (j < nl - 1);
    sc.diag[j] = s.k_0 + 2.0 * s.k_c + s.k_l * deg;
    constrained |= type[j] != NodeType::free;
  }
  const double kl = s.k_l;
  sc.settled = false;  // until a relaxation proves its result a fixed point
  sc.differs = true;
  for (int j = 0; j < nl; ++j) {
    if (type[j] == NodeType::soil) return relax_soil_column(s, i, spec, u_all, sc);
  }
  // Thomas algorithm on the column; rows with sc.fixed[j] set read x_j = value_j.
  auto solve_line = [&](bool any_fixed) {
    double cprev = 0.0, dprev = 0.0;
    for (int j = 0; j < nl; ++j) {
      const bool fx = any_fixed && sc.fixed[j];
      const double a = (fx || j == 0) ? 0.0 : -kl;
      const double c = (fx || j == nl - 1) ? 0.0 : -kl;
      const double d = fx ? 1.0 : sc.diag[j];
      const double r = fx ? value[j] : sc.b[j];
      const double m = d - a * cprev;
      cprev = c / m;
      dprev = (r - a * dprev) / m;
      sc.cp[j] = cprev;
      sc.dp[j] = dprev;
    }
    sc.x[nl - 1] = sc.dp[nl - 1];
    for (int j = nl - 2; j >= 0; --j) sc.x[j] = sc.dp[j] - sc.cp[j] * sc.x[j + 1];
  };

  double change = 0.0;
  bool differs = false;  // any element's new bits differ from the old (NaN counts)
  if (!constrained) {
    // Over-relaxed: the result depends on the column's own u, so it never settles.
    solve_line(false);
    for (int j = 0; j < nl; ++j) {
      const double nu = u[j] + omega * (sc.x[j] - u[j]);
      change = std::max(change, std::abs(nu - u[j]));
      differs |= !(nu == u[j]);
      u[j] = nu;
    }
    sc.differs = differs;
    return change;
  }
  bool has_obstacle = false, all_held = true;
  for (int j = 0; j < nl; ++j) {
    sc.fixed[j] =
        type[j] == NodeType::fixed || (type[j] == NodeType::obstacle && spec.active[base + j]);
    has_obstacle |= type[j] == NodeType::obstacle;
    all_held &= sc.fixed[j] != 0;
  }
  if (all_held) {
    // Every node held (the inside of a contact patch): only check that the ground
    // pushes everywhere; release nodes it would pull and fall through to the line solve.
    bool release = false;
    for (int j = 0; j < nl; ++j) {
      if (type[j] != NodeType::obstacle) continue;
      double lat = 0.0;
      if (j > 0) lat += value[j - 1];
      if (j < nl - 1) lat += value[j + 1];
      if (sc.diag[j] * value[j] - kl * lat - sc.b[j] > 0.0) release = true;
    }
    if (!release) {
      for (int j = 0; j < nl; ++j) {
        change = std::max(change, std::abs(value[j] - u[j]));
        differs |= !(value[j] == u[j]);
        u[j] = value[j];
      }
      sc.settled = true;  // the same neighbours pass the same check
      sc.differs = differs;
      return change;
    }
  }
  // Primal-dual active set on the column's obstacle nodes (converges in a few passes
  // for this tridiagonal M-matrix; capped for safety, the outer sweeps finish the job).
  const int max_pass = has_obstacle ? 2 * nl + 4 : 1;
  bool settled = false;  // the last line solve's set passed its own check
  for (int pass = 0; pass < max_pass; ++pass) {
    solve_line(true);
    bool moved = false;
    for (int j = 0; j < nl; ++j) {
      if (type[j] != NodeType::obstacle) continue;
      if (sc.fixed[j]) {
        double lat = 0.0;
        if (j > 0) lat += sc.x[j - 1];
        if (j < nl - 1) lat += sc.x[j + 1];
        const double reaction = sc.diag[j] * sc.x[j] - kl * lat - sc.b[j];
        if (reaction > 0.0) {  // the ground would pull: release
          sc.fixed[j] = 0;
          moved = true;
        }
      } else if (sc.x[j] > value[j]) {  // passes through the ground: constrain
        sc.fixed[j] = 1;
        moved = true;
      }
    }
    if (!moved) {
      settled = true;
      break;
    }
  }
  for (int j = 0; j < nl; ++j) {
    change = std::max(change, std::abs(sc.x[j] - u[j]));
    differs |= !(sc.x[j] == u[j]);
    u[j] = sc.x[j];
    if (type[j] == NodeType::obstacle && spec.active[base + j] != sc.fixed[j]) {
      spec.active[base + j] = sc.fixed[j];
      changed = true;
    }
  }
  // Settled: a relaxation from this active set and the same neighbours solves the same
  // line (an all-held set takes the all-held check, which repeats the last pass's test).
  sc.settled = settled;
  sc.differs = differs;
  return change;
}

double TreadNet::relax_soil_column(const DirectionStiffness& s, int i, const NodeSpec& spec,
                                   double* u_all, ColumnScratch& sc) const {
  // sc.b and sc.diag hold the column's right-hand side (neighbour pull + on-site force) and
  // diagonal (set by relax_column). The residual R(x) = T x + g(x) - b is the gradient
  // of a convex energy; Newton's step solves (T + diag g') dx = -R, halved until the
  // residual's max norm decreases (g is only piecewise smooth).
  const int base = i * nl_;
  double* u = u_all + base;
  const NodeType* type = spec.type + base;
  const double* value = spec.value + base;
  const double kl = s.k_l;
  auto residual = [&](const double* x, bool with_slope) {
    double rmax = 0.0;
    for (int j = 0; j < nl_; ++j) {
      if (type[j] == NodeType::fixed) {
        sc.res[j] = 0.0;
        sc.dg[j] = 0.0;
        continue;
      }
      double lat = 0.0;
      if (j > 0) lat += x[j - 1];
      if (j < nl_ - 1) lat += x[j + 1];
      double g = 0.0, dg = 0.0;
      if (type[j] == NodeType::soil) g = spec.reaction->reaction(base + j, x[j], dg);
      sc.g[j] = g;
      if (with_slope) sc.dg[j] = dg;
      sc.res[j] = sc.diag[j] * x[j] - kl * lat - sc.b[j] + g;
      rmax = std::max(rmax, std::abs(sc.res[j]));
    }
    return rmax;
  };
  for (int j = 0; j < nl_; ++j) sc.x[j] = type[j] == NodeType::fixed ? value[j] : u[j];
  double r0 = residual(sc.x.data(), true);
  // Stop when a step would move no node by more than a small fraction of the solve's
  // tolerance scale: the residual over the smallest diagonal is that step's size.
  double dmin = sc.diag[0];
  for (int j = 1; j < nl_; ++j) dmin = std::min(dmin, sc.diag[j]);
  // Two Newton steps per visit: the outer sweeps revisit the column anyway, and near the
  // solution (warm start) one step is already quadratically accurate.
  for (int it = 0; it < 2 && r0 / dmin > 1e-16; ++it) {
    // Thomas on (T + diag dg) dx = -R, fixed rows dx = 0.
    double cprev = 0.0, dprev = 0.0;
    for (int j = 0; j < nl_; ++j) {
      const bool fx = type[j] == NodeType::fixed;
      const double a = (fx || j == 0) ? 0.0 : -kl;
      const double c = (fx || j == nl_ - 1) ? 0.0 : -kl;
      const double d = fx ? 1.0 : sc.diag[j] + sc.dg[j];
      const double r = fx ? 0.0 : -sc.res[j];
      const double m = d - a * cprev;
      cprev = c / m;
      dprev = (r - a * dprev) / m;
      sc.cp[j] = cprev;
      sc.dp[j] = dprev;
    }
    double* dx = sc.xt.data();  // reuse as the step, then as the trial point
    dx[nl_ - 1] = sc.dp[nl_ - 1];
    for (int j = nl_ - 2; j >= 0; --j) dx[j] = sc.dp[j] - sc.cp[j] * dx[j + 1];
    double step = 0.0;
    for (int j = 0; j < nl_; ++j) step = std::max(step, std::abs(dx[j]));
    std::vector<double>& trial = sc.trial;
    double lambda = 1.0, r1 = r0;
    for (int h = 0; h < 40; ++h) {
      for (int j = 0; j < nl_; ++j) trial[j] = sc.x[j] + lambda * dx[j];
      r1 = residual(trial.data(), true);
      if (r1 < r0 || lambda * step < 1e-18) break;
      lambda *= 0.5;
    }
    for (int j = 0; j < nl_; ++j) sc.x[j] = trial[j];
    r0 = r1;
    if (lambda * step < 1e-16 || r0 / dmin < 1e-16) break;
  }
  double change = 0.0;
  for (int j = 0; j < nl_; ++j) {
    change = std::max(change, std::abs(sc.x[j] - u[j]));
    u[j] = sc.x[j];
    // The soil's reaction is continuous in u (up to the viscous onset), so a flip of a
    // node's contact flag is no structural change: convergence is judged on |Δu| alone.
    if (type[j] == NodeType::soil) spec.active[base + j] = sc.g[j] > 0.0;
  }
  return change;
}

double TreadNet::sweep_lexicographic(const DirectionStiffness& s, const ColumnWindow& w,
                                     const NodeSpec& spec, double* u, double omega, bool forward,
                                     bool skip, bool& changed) {
  const bool ring = w.full_ring();
  // Each step one tick; a clean step (set_skip_clean) is skipped.
  auto column = [&](int k, int m, bool& moved) {
    const int len = w.length(k);
    const int i = w.wrap(w.start(k) + m);
    const int ip = (m > 0 || ring) ? w.wrap(i - 1) : -1;
    const int in = (m < len - 1 || ring) ? w.wrap(i + 1) : -1;
    if (skip && clean_column(ip, i, in)) {
      ++col_.skipped;
      return 0.0;
    }
    const double change =
        relax_column(s, i, ip < 0 ? nullptr : u + ip * nl_, in < 0 ? nullptr : u + in * nl_, spec,
                     u, omega, moved, col_);
    stamp_column(i, col_, ++tick_);
    return change;
  };
  // Columns m0 .. m1 (inclusive) of interval k form a free run.
  auto run = [&](int k, int m0, int m1, bool& moved) {
    const int len = w.length(k);
    const int i0 = w.wrap(w.start(k) + m0), i1 = w.wrap(w.start(k) + m1);
    const int il = (m0 > 0 || ring) ? w.wrap(i0 - 1) : -1;
    const int ir = (m1 < len - 1 || ring) ? w.wrap(i1 + 1) : -1;
    if (skip && clean_run(il, i0, ir)) {
      ++col_.skipped;
      return 0.0;
    }
    const double change = solve_free_run(s, i0, m1 - m0 + 1, il < 0 ? nullptr : u + il * nl_,
                                         ir < 0 ? nullptr : u + ir * nl_, spec, u, moved);
    stamp_run(i0, m1 - m0 + 1, ++tick_);
    return change;
  };
  double change = 0.0;
  for (int kk = 0; kk < w.intervals(); ++kk) {
    const int k = forward ? kk : w.intervals() - 1 - kk;
    const int len = w.length(k);
    const bool use_runs = interval_uses_runs(w, k, spec);
    int m = forward ? 0 : len - 1;
    const int step = forward ? 1 : -1;
    while (m >= 0 && m < len) {
      const int i = w.wrap(w.start(k) + m);
      if (use_runs && column_free(i, spec)) {
        int m_end = m;
        while (m_end + step >= 0 && m_end + step < len &&
               column_free(w.wrap(w.start(k) + m_end + step), spec))
          m_end += step;
        change = std::max(change, run(k, std::min(m, m_end), std::max(m, m_end), changed));
        m = m_end + step;
      } else {
        change = std::max(change, column(k, m, changed));
        m += step;
      }
    }
  }
  return change;
}

void TreadNet::reactions_share(const parallel::Team& t, const DirectionStiffness& s,
                               const ColumnWindow& w, const NodeSpec& spec, const double* u,
                               double* f) const {
  // On soil a reaction reads its circumferential neighbours' u and writes the pressure
  // cache of the two spans it shares with them, so over a team the columns go in the
  // coloured solve's colours (neighbours never share one), a barrier between colours.
  // The values do not depend on the order: each cache holds the column law at one s.
  const bool by_colour = spec.reaction != nullptr && t.size > 1;
  for (int c = 0; c < (by_colour ? 3 : 1); ++c) {
    reactions_pass(t, s, w, spec, u, f, by_colour ? c : -1);
    if (by_colour) t.barrier();
  }
}

void TreadNet::reactions_pass(const parallel::Team& t, const DirectionStiffness& s,
                              const ColumnWindow& w, const NodeSpec& spec, const double* u,
                              double* f, int colour) const {
  const bool ring = w.full_ring();
  const long n = w.columns();
  const long q1 = t.hi(n);
  long q = t.lo(n), before = 0;  // columns of the intervals before k
  for (int k = 0; k < w.intervals() && q < q1; before += w.length(k), ++k) {
    const int len = w.length(k);
    for (; q < q1 && q - before < len; ++q) {
      const int m = static_cast<int>(q - before);
      if (colour >= 0 && column_colour(ring, len, m) != colour) continue;
      const int i = w.wrap(w.start(k) + m);
      const double* up = (m > 0 || ring) ? u + w.wrap(i - 1) * nl_ : nullptr;
      const double* un = (m < len - 1 || ring) ? u + w.wrap(i + 1) * nl_ : nullptr;
      const int base = i * nl_;
      for (int j = 0; j < nl_; ++j) {
        const NodeType tp = spec.type[base + j];
        if (tp == NodeType::soil) {
          double dg = 0.0;
          f[base + j] = -spec.reaction->reaction(base + j, u[base + j], dg);
          continue;
        }
        const bool held =
            tp == NodeType::fixed || (tp == NodeType::obstacle && spec.active[base + j]);
        f[base + j] =
            held ? apply_row(s, u + base, up, un, j) - (spec.rhs ? spec.rhs[base + j] : 0.0) : 0.0;
      }
    }
  }
}

void TreadNet::set_held(int i, const NodeSpec& spec, double* u) const {
  const int base = i * nl_;
  for (int j = 0; j < nl_; ++j) {
    const NodeType t = spec.type[base + j];
    if (t == NodeType::fixed || (t == NodeType::obstacle && spec.active[base + j]))
      u[base + j] = spec.value[base + j];
  }
}

void TreadNet::reactions(const DirectionStiffness& s, const ColumnWindow& w, const NodeSpec& spec,
                         const double* u, double* f) const {
  // Per column independent (reads u, writes the column's f; on soil in colours, see
  // reactions_share): the window's columns in blocks over a team on large nets.
  const bool par = parallel::use_team(size() >= parallel_min_elements_, w.columns() / kColumnBlock);
  parallel::team(par, solve_region(spec),
                 [&](const parallel::Team& t) { reactions_share(t, s, w, spec, u, f); });
}

SolveStats TreadNet::solve(const DirectionStiffness& s, const ColumnWindow& w, const NodeSpec& spec,
                           double* u, double* f, double tol_m, int max_sweeps) {
  SolveStats st;
  if (w.empty()) {
    st.converged = true;
    return st;
  }
  // Optimal SOR factor for the lateral-mean mode, whose line-Jacobi spectral radius
  // is rho = 2 k_c / (k_0 + 2 k_c).
  const double rho = 2.0 * s.k_c / (s.k_0 + 2.0 * s.k_c);
  const double omega = 2.0 / (1.0 + std::sqrt(std::max(0.0, 1.0 - rho * rho)));
  // Soil nodes too: the parity colouring keeps circumferential neighbours apart, which
  // is what the soil's reactions need (TreadNet::colours_share).
  const bool coloured = size() >= kColouredMinElements;
  col_.skipped = 0;
  for (ColumnScratch& sc : team_col_) sc.skipped = 0;
  plans_ = 0;
  // Large coloured nets: the whole solve in one team stage (not one per sweep).
  if (coloured && parallel::use_team(size() >= parallel_min_elements_, w.columns() / kColumnBlock))
    return solve_in_team(s, w, spec, u, f, tol_m, max_sweeps, omega);
  // Held nodes take their values first, so that the free runs of the first sweep see
  // the right bounding columns.
  w.for_each_column([&](int i) { set_held(i, spec, u); });
  bool changed = true;  // the first sweep relaxes every column
  for (int sweep = 1; sweep <= max_sweeps; ++sweep) {
    const bool skip = skip_clean_ && !changed;
    const bool changed_before = changed;
    changed = false;
    const bool forward = sweep_forward(sweep, coloured, spec);
    double change = 0.0;
    if (coloured) {
      const Sweep sw{forward, skip, changed_before, tick_ + 1};
      tick_ += 4;
      change = sweep_coloured(s, w, spec, u, omega, sw, changed);
    } else {
      change = sweep_lexicographic(s, w, spec, u, omega, forward, skip, changed);
    }
    st.sweeps = sweep;
    st.last_change_m = change;
    if (!std::isfinite(change)) break;
    if (change <= tol_m && !changed) {
      st.converged = true;
      break;
    }
  }
  st.skipped = col_.skipped;
  for (const ColumnScratch& sc : team_col_) st.skipped += sc.skipped;
  st.plans = plans_;
  reactions(s, w, spec, u, f);
  return st;
}

}  // namespace bt::beamtire
