// Equilibrium of one decoupled direction of the tread net (docs/beam-tyre.md):
//
//     A u = rhs + f,   A = k_c L_c + k_l L_l + k_0 I
//
// on an N_c x N_l grid (i around, periodic; j across, open ends), element index
// e = i * N_l + j (a column i is contiguous). Each element carries a condition:
//  - free:      f_e = 0 (rhs_e may hold a prescribed external force),
//  - fixed:     u_e = value_e prescribed, f_e is the reaction,
//  - obstacle:  u_e <= value_e, f_e <= 0, (value_e - u_e) f_e = 0 (unilateral contact).
//  - soil:      f_e = -g_e(u_e) with g_e >= 0 nondecreasing (a compliant ground: the
//               deformable soil's reaction, NodeReaction); a column holding soil nodes
//               is solved by damped Newton along its tridiagonal system.
// A is constant, SPD and an M-matrix; its inverse decays like exp(-alpha |Δi|), so the
// solve is restricted to a ColumnWindow (whole columns near the loaded ones) with u = 0
// outside it. The truncation error is bounded by the Green's function at the halo
// distance (see halo_columns()).
//
// Method: block Gauss-Seidel over the columns, sweeps alternating forward/backward (on
// large nets in colours, tread_net_coloured.cpp; with soil nodes there every sweep forward).
//  - A column with fixed or active obstacle nodes is solved exactly along its lateral
//    tridiagonal system (Thomas), its obstacle nodes by a small primal-dual active set.
//  - A run of consecutive free columns (no fixed, no active node: the halo around the
//    patch, gaps between patches) is solved exactly in one go given the columns that
//    bound it: in the lateral eigenbasis of the open chain (orthonormal DCT-II modes
//    cos(pi n (j + 1/2) / N_l), eigenvalues 2 - 2 cos(pi n / N_l)) the strip splits into
//    N_l scalar tridiagonal systems along i. This removes the slow smooth modes that
//    make plain Gauss-Seidel's sweep count grow with the resolution: for a contact set
//    made of whole columns (a level or inclined plane without camber) the solve
//    converges in two sweeps, independent of the resolution. Cost per run: O(L N_l^2)
//    with the dense mode table, O(L N_l log N_l) with FFTW's DCTs (lateral_modes.h).
// The result is warm-started from whatever u holds on entry.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "beamtire/beam_params.h"
#include "beamtire/lateral_modes.h"
#include "beamtire/parallel.h"

namespace bt::beamtire {

enum class NodeType : std::uint8_t { free = 0, fixed = 1, obstacle = 2, soil = 3 };

// The reaction of a soil node: g(u) >= 0 (N) pushing the node toward smaller u, with its
// derivative dg/du >= 0. Called from the solver for NodeType::soil nodes only.
class NodeReaction {
 public:
  virtual ~NodeReaction() = default;
  virtual double reaction(int e, double u_m, double& dg_du) const = 0;
};

// A union of whole columns as disjoint ring intervals, each [start, start + len)
// (mod N_c); full_ring when it covers every column (then neighbours wrap around).
class ColumnWindow {
 public:
  void reset(int n_circ);
  // Builds from seed columns (any order, duplicates allowed; the vector is sorted in
  // place) extended by `halo` columns on both sides.
  void build(std::vector<int>& seeds, int halo);

  int intervals() const { return static_cast<int>(start_.size()); }
  int start(int k) const { return start_[k]; }
  int length(int k) const { return len_[k]; }
  bool full_ring() const { return full_; }
  int columns() const { return total_; }
  bool empty() const { return total_ == 0; }
  int n_circ() const { return n_circ_; }

  template <class F>
  void for_each_column(F&& f) const {
    for (int k = 0; k < intervals(); ++k)
      for (int m = 0; m < len_[k]; ++m) f(wrap(start_[k] + m));
  }
  // f(i0, count) for the window's columns as contiguous ranges i0 .. i0 + count - 1 of
  // [0, N_c) (an interval that wraps gives two), in for_each_column's order.
  template <class F>
  void for_each_range(F&& f) const {
    for (int k = 0; k < intervals(); ++k) {
      const int i0 = wrap(start_[k]), first = std::min(len_[k], n_circ_ - i0);
      f(i0, first);
      if (first < len_[k]) f(0, len_[k] - first);
    }
  }
  // f(i) for the window's columns q0 .. q1 - 1 of for_each_column's order (one thread's
  // share of the columns).
  template <class F>
  void for_columns(long q0, long q1, F&& f) const {
    long before = 0;  // columns of the intervals before k
    for (int k = 0; k < intervals() && q0 < q1; before += len_[k], ++k)
      for (; q0 < q1 && q0 - before < len_[k]; ++q0)
        f(wrap(start_[k] + static_cast<int>(q0 - before)));
  }
  int wrap(int i) const {
    i %= n_circ_;
    return i < 0 ? i + n_circ_ : i;
  }

 private:
  std::vector<int> start_, len_;
  int n_circ_ = 0;
  int total_ = 0;
  bool full_ = false;
};

// The node conditions and data of one direction; all arrays have N_c N_l entries.
struct NodeSpec {
  const NodeType* type = nullptr;          // per element
  const double* value = nullptr;           // fixed value or obstacle bound (m)
  const double* rhs = nullptr;             // extra on-site force (N); null = 0
  std::uint8_t* active = nullptr;          // obstacle and soil nodes: in contact (in/out)
  const NodeReaction* reaction = nullptr;  // soil nodes' law (required if any NodeType::soil)
};

struct SolveStats {
  int sweeps = 0;
  bool converged = false;
  double last_change_m = 0.0;  // largest |Δu| of the last sweep
  long skipped = 0;            // column relaxations and free runs skipped as clean
  long plans = 0;              // coloured sweep plans built
};

class TreadNet {
 public:
  // The lateral transforms of free runs use LateralModes::automatic(n_lat) unless a
  // method is given (both give the same solution to rounding; tests compare them).
  TreadNet(int n_circ, int n_lat);
  TreadNet(int n_circ, int n_lat, LateralModes::Method lateral);
  LateralModes::Method lateral_method() const { return modes_.method(); }

  int n_circ() const { return nc_; }
  int n_lat() const { return nl_; }
  int size() const { return nc_ * nl_; }

  // Solves on the window; u (in: warm start, out: solution) and f (out: reaction at
  // fixed and active obstacle nodes, 0 elsewhere) are written only on window columns.
  SolveStats solve(const DirectionStiffness& s, const ColumnWindow& w, const NodeSpec& spec,
                   double* u, double* f, double tol_m, int max_sweeps);

  // (A u)_e for one element, with u = 0 outside the window (prev/next column pointers
  // may be null).
  double apply_row(const DirectionStiffness& s, const double* u_col, const double* u_prev_col,
                   const double* u_next_col, int j) const;

  // Free runs (see above) of at least this many elements are solved in parallel
  // (solve_free_run_parallel): the run's mode transforms split over its columns, its
  // tridiagonal solves over its modes. Every number is computed by the same operations
  // as in the serial run and the run's largest change is a max, so the result does not
  // depend on the thread count nor on this threshold.
  void set_parallel_min_elements(long n) { parallel_min_elements_ = n; }
  // Nets of at least this many elements sweep in colours (tread_net_coloured.cpp): the
  // held columns of one colour relaxed at once, in parallel when the net is also at
  // least parallel_min_elements large. A property of the net, not of the thread count.
  // Compliant (soil) nodes sweep in colours too: a soil node's reaction reads only its
  // circumferential neighbours' u and writes only the caches of the two spans it shares
  // with them, and neighbours never share a colour (column_colour).
  static constexpr long kColouredMinElements = 16384;
  long parallel_min_elements() const { return parallel_min_elements_; }
  // A sweep that follows one which moved no active set skips every column and free run
  // whose inputs have not changed since its last relaxation: a settled relaxation (an exact
  // line solve whose active set passed its own check; not soil, not over-relaxed) of the
  // same neighbours gives the same bits, so the skipped step would change nothing (change
  // 0, no active-set move) and the solution, sweep count and convergence test are those
  // of the full sweeps. On by default; tests switch it off to compare.
  void set_skip_clean(bool on) { skip_clean_ = on; }

 private:
  // Column k (of L, ring index i) of a free run's right-hand side in the lateral modes.
  // rcol: N_l scratch.
  void strip_rhs(const DirectionStiffness& s, int k, int L, int i, const double* left,
                 const double* right, const NodeSpec& spec, double* rcol, double* a) const;
  // Column i of a solved run back from the modes a (used as scratch) to the elements
  // (vcol: N_l scratch); returns the largest |Δu|, sets changed when an obstacle node
  // joins the active set.
  double strip_back(int i, double* a, double* vcol, const NodeSpec& spec, double* u,
                    bool& changed) const;
  // The parallel form of solve_free_run (tread_net_team.cpp), same arguments.
  double solve_free_run_parallel(const DirectionStiffness& s, int i0, int L, const double* left,
                                 const double* right, const NodeSpec& spec, double* u,
                                 bool& changed);
  // This thread's share of a free run's solve inside a team (every thread calls it; barriers
  // between the column, mode and column phases and at the end). vcol: N_l scratch of
  // this thread. Returns this thread's largest |Δu|.
  double run_share(const parallel::Team& t, const DirectionStiffness& s, int i0, int L,
                   const double* left, const double* right, const NodeSpec& spec, double* u,
                   double* vcol, bool& changed);
  std::vector<double> strip_c_;      // N: Thomas factors per mode of a parallel run
  std::vector<double> col_scratch_;  // threads x N_l: one column per thread
  long parallel_min_elements_ = 1L << 62;

  // Scratch of one column relaxation (N_l each).
  struct ColumnScratch {
    std::vector<double> b, diag, cp, dp, x, g, dg, res, xt, trial;
    std::vector<std::uint8_t> fixed;
    bool settled = false;  // the last relaxation is a fixed point of its inputs
    bool differs = true;   // the last relaxation changed some bits of the column
    long skipped = 0;      // clean columns skipped by the thread using this scratch
    void resize(std::size_t n) {
      for (auto* v : {&b, &diag, &cp, &dp, &x, &g, &dg, &res, &xt, &trial}) v->resize(n);
      fixed.resize(n);
    }
  };
  // Returns the largest |Δu| in the column; sets changed when the active set moved. Writes
  // column i and its scratch only (the coloured sweep runs it on several columns at once).
  double relax_column(const DirectionStiffness& s, int i, const double* up, const double* un,
                      const NodeSpec& spec, double* u, double omega, bool& changed,
                      ColumnScratch& sc) const;
  // relax_column for NL layers (0: n_lat at run time).
  template <int NL>
  double relax_column_n(const DirectionStiffness& s, int i, const double* up, const double* un,
                        const NodeSpec& spec, double* u, double omega, bool& changed,
                        ColumnScratch& sc) const;
  // Exact solve of the free columns wrap(i0) .. wrap(i0 + L - 1) with the given
  // bounding columns (null = 0). Returns the largest |Δu|.
  double solve_free_run(const DirectionStiffness& s, int i0, int L, const double* left,
                        const double* right, const NodeSpec& spec, double* u, bool& changed);
  // Scratch of one serial free run: L N_l mode amplitudes, L Thomas factors, one column.
  struct RunScratch {
    double *strip, *tri_c, *tri_d, *x;
  };
  // The serial form of solve_free_run on the given scratch (writes the run's columns and
  // the scratch only: runs with disjoint scratch may be solved at once).
  double free_run_serial(const DirectionStiffness& s, int i0, int L, const double* left,
                         const double* right, const NodeSpec& spec, double* u, bool& changed,
                         const RunScratch& sc) const;
  // A column holding soil nodes: damped Newton on T x + g(x) = b. Returns max |Δu|.
  double relax_soil_column(const DirectionStiffness& s, int i, const NodeSpec& spec, double* u_all,
                           ColumnScratch& sc) const;
  bool column_free(int i, const NodeSpec& spec) const;
  // Whether interval k of the window is solved with free runs (false: a whole periodic
  // ring without held nodes, relaxed column by column).
  bool interval_uses_runs(const ColumnWindow& w, int k, const NodeSpec& spec) const;
  // Column i's fixed and active obstacle nodes take their prescribed values.
  void set_held(int i, const NodeSpec& spec, double* u) const;
  // Reactions f at the fixed, active obstacle and soil nodes of the window (0 elsewhere).
  void reactions(const DirectionStiffness& s, const ColumnWindow& w, const NodeSpec& spec,
                 const double* u, double* f) const;
  // This thread's share of reactions (columns split over the team).
  void reactions_share(const parallel::Team& t, const DirectionStiffness& s, const ColumnWindow& w,
                       const NodeSpec& spec, const double* u, double* f) const;
  // The columns of colour `colour` (all columns: -1) of this thread's share.
  void reactions_pass(const parallel::Team& t, const DirectionStiffness& s, const ColumnWindow& w,
                      const NodeSpec& spec, const double* u, double* f, int colour) const;
  // The colour of column m of an interval of len columns: parity, and on an odd full ring
  // the last column a third colour (it neighbours column 0), so that circumferential
  // neighbours never share a colour.
  static int column_colour(bool ring, int len, int m) {
    return ring && len % 2 == 1 && m == len - 1 ? 2 : m % 2;
  }
  // The coloured solve of a large net in one team (tread_net_team.cpp): every sweep's
  // colours and free runs and the reactions, separated by barriers, the sweep's plan and
  // convergence test on the leader. The same arithmetic as the sweeps one by one.
  SolveStats solve_in_team(const DirectionStiffness& s, const ColumnWindow& w, const NodeSpec& spec,
                           double* u, double* f, double tol_m, int max_sweeps, double omega);
  static constexpr long kColumnBlock = 16;  // columns per block of the parallel loops
  // Inside the coloured solve's team a free run of at least this many columns is split
  // over the team whatever its element count (the team is there already: three barriers
  // instead of a fork), so a patch's halo runs do not leave the other threads waiting.
  static constexpr int kTeamRunMinColumns = 32;
  static constexpr long kSoilChunk = 12;  // soil columns of a colour per chunk of a thread
  // Whether sweep number `sweep` (from 1) runs forward. Sweeps alternate, except coloured
  // sweeps over soil nodes, which all run forward (colours, then runs): the backward order
  // would start with runs whose bounding columns have not moved since the forward sweep's
  // runs and end with a colour the next sweep repeats.
  static bool sweep_forward(int sweep, bool coloured, const NodeSpec& spec) {
    return (coloured && spec.reaction) || sweep % 2 == 1;
  }
  // The kind of parallel region of a solve: the radial solve on soil counts as its own.
  static parallel::Region solve_region(const NodeSpec& spec) {
    return spec.reaction ? parallel::Region::soil_solve : parallel::Region::net_solve;
  }
  // One sweep's order and clean-step state (set_skip_clean): whether clean steps may be
  // skipped, and the tick of its first phase. A coloured sweep has four phases (three
  // colours and the runs), each one tick: the steps of a phase are independent, so the
  // stamps do not depend on which thread took which step.
  struct Sweep {
    bool forward = true;
    bool skip = false;
    bool replan = true;  // the last sweep moved an active set (or there was none)
    std::uint64_t tick0 = 0;
    std::uint64_t colour_tick(int c) const { return tick0 + (forward ? c : 1 + (2 - c)); }
    std::uint64_t run_tick() const { return tick0 + (forward ? 3 : 0); }
  };
  // One sweep in window order (forward or backward; ticks from tick_); returns the largest |Δu|.
  double sweep_lexicographic(const DirectionStiffness& s, const ColumnWindow& w,
                             const NodeSpec& spec, double* u, double omega, bool forward, bool skip,
                             bool& changed);
  // One coloured sweep (tread_net_coloured.cpp); returns the largest |Δu|.
  double sweep_coloured(const DirectionStiffness& s, const ColumnWindow& w, const NodeSpec& spec,
                        double* u, double omega, const Sweep& sw, bool& changed);
  // The held columns of the three colours, each colour's at once (backward: the colours
  // in reverse); returns the largest |Δu|.
  double relax_colours(const DirectionStiffness& s, const ColumnWindow& w, const NodeSpec& spec,
                       double* u, double omega, const Sweep& sw, bool& changed);
  // This thread's share of the three colours (a barrier after each); returns its largest |Δu|.
  // Counts skipped columns in sc.skipped.
  double colours_share(const parallel::Team& t, const DirectionStiffness& s, const ColumnWindow& w,
                       const NodeSpec& spec, double* u, double omega, const Sweep& sw,
                       ColumnScratch& sc, bool& moved);
  // This thread's share of the coloured sweep's free runs, in sweep order: runs of at least
  // parallel_min_elements by the whole team; the smaller ones dealt out to the threads in turn,
  // each on the strip and Thomas scratch at its window position (the runs are independent: each
  // reads only the held columns that bound it). Barrier at the end.
  double runs_share(const parallel::Team& t, const DirectionStiffness& s, const ColumnWindow& w,
                    const NodeSpec& spec, double* u, const Sweep& sw, double* vcol, bool& moved,
                    long& skipped);
  // colour_ and runs_ of one coloured sweep from the node conditions at its start.
  void plan_coloured(const ColumnWindow& w, const NodeSpec& spec);
  // Scratch for a team of `threads` (column scratch, Thomas factors, per-thread results).
  void reserve_team(int threads);

  // The clean-step bookkeeping (set_skip_clean): per column the tick of its last
  // relaxation, of its last change and whether that relaxation settled. Ticks grow over
  // the net's life (one per step of a lexicographic sweep, one per phase of a coloured one),
  // so stamps of earlier solves are older than any of this solve's.
  bool skip_clean_ = true;
  std::uint64_t tick_ = 0;
  long plans_ = 0;  // coloured sweep plans of this solve
  std::vector<std::uint64_t> relaxed_at_, changed_at_;
  std::vector<std::uint8_t> settled_;
  // Whether the column i (neighbours ip, in; -1: none) may skip its relaxation.
  bool clean_column(int ip, int i, int in) const {
    const std::uint64_t t = relaxed_at_[static_cast<std::size_t>(i)];
    return settled_[static_cast<std::size_t>(i)] &&
           (ip < 0 || changed_at_[static_cast<std::size_t>(ip)] < t) &&
           (in < 0 || changed_at_[static_cast<std::size_t>(in)] < t);
  }
  // Column i relaxed at tick t with the scratch's outcome.
  void stamp_column(int i, const ColumnScratch& sc, std::uint64_t t) {
    relaxed_at_[static_cast<std::size_t>(i)] = t;
    settled_[static_cast<std::size_t>(i)] = sc.settled;
    if (sc.differs) changed_at_[static_cast<std::size_t>(i)] = t;
  }
  // Whether the free run from ring column i0 over L columns, bounded by il and ir (-1: none),
  // may skip its solve (a run's solve depends on its bounding columns only).
  bool clean_run(int il, int i0, int ir) const {
    const std::uint64_t t = relaxed_at_[static_cast<std::size_t>(i0)];
    return (il < 0 || changed_at_[static_cast<std::size_t>(il)] < t) &&
           (ir < 0 || changed_at_[static_cast<std::size_t>(ir)] < t);
  }
  // The run's columns solved at tick t (counted as changed: its ends' neighbours re-relax).
  void stamp_run(int i0, int L, std::uint64_t t) {
    for (int k = 0; k < L; ++k) {
      const auto i = static_cast<std::size_t>((i0 + k) % nc_);
      relaxed_at_[i] = t;
      changed_at_[i] = t;
      settled_[i] = 0;
    }
  }

  int nc_, nl_;
  LateralModes modes_;                         // the open chain's lateral eigenbasis
  std::vector<double> strip_;                  // N: mode amplitudes of a run, strip_[k * N_l + n]
  std::vector<double> tri_c_, tri_d_, tri_r_;  // N_c: Thomas scratch along a run
  ColumnScratch col_;                          // the serial sweeps' column scratch
  std::vector<ColumnScratch> team_col_;        // one per thread of a colour (coloured sweep)
  std::vector<double> team_change_;            // per thread of a colour: largest |Δu|, moved
  std::vector<std::uint8_t> team_changed_;
  struct FreeRun {
    int k, m0, m1;  // interval, first and last position
    int at;         // position of its first column in the window (its scratch slot)
  };
  std::vector<std::pair<int, int>> colour_[3];  // (interval, position) of each colour
  std::vector<FreeRun> runs_;                   // the free runs of a coloured sweep
  std::vector<std::uint8_t> run_clean_;         // per run: skipped as clean (runs_share)
  std::array<long, 3> soil_next_{};             // per colour: the next soil chunk's first column
};

}  // namespace bt::beamtire
