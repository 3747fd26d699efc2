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
// Method: block Gauss-Seidel over the columns, sweeps alternating forward/backward.
//  - A column with fixed or active obstacle nodes is solved exactly along its lateral
//    tridiagonal system (Thomas), its obstacle nodes by a small primal-dual active set.
//  - A run of consecutive free columns (no fixed, no active node: the halo around the
//    patch, gaps between patches) is solved exactly in one go given the columns that
//    bound it: in the lateral eigenbasis of the open chain (orthonormal DCT-II modes
//    cos(pi n (j + 1/2) / N_l), eigenvalues 2 - 2 cos(pi n / N_l)) the strip splits into
//    N_l scalar tridiagonal systems along i. This removes the slow smooth modes that
//    make plain Gauss-Seidel's sweep count grow with the resolution: for a contact set
//    made of whole columns (a level or inclined plane without camber) the solve
//    converges in two sweeps, independent of the resolution. Cost per run: O(L N_l^2).
// The result is warm-started from whatever u holds on entry.
#pragma once

#include <cstdint>
#include <vector>

#include "beamtire/beam_params.h"

namespace bt::beamtire {

// Layers up to which the free-strip solver keeps its dense N_l x N_l mode table.
inline constexpr int kMaxModeLayers = 1024;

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
};

class TreadNet {
 public:
  TreadNet(int n_circ, int n_lat);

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
  long parallel_min_elements() const { return parallel_min_elements_; }

 private:
  // Column k (of L, ring index i) of a free run's right-hand side in the lateral modes.
  void strip_rhs(const DirectionStiffness& s, int k, int L, int i, const double* left,
                 const double* right, const NodeSpec& spec, double* a) const;
  // Column i of a solved run back from the modes a to the elements (vcol: N_l scratch);
  // returns the largest |Δu|, sets changed when an obstacle node joins the active set.
  double strip_back(int i, const double* a, double* vcol, const NodeSpec& spec, double* u,
                    bool& changed) const;
  // The parallel form of solve_free_run (tread_net_parallel.cpp), same arguments.
  double solve_free_run_parallel(const DirectionStiffness& s, int i0, int L, const double* left,
                                 const double* right, const NodeSpec& spec, double* u,
                                 bool& changed);
  std::vector<double> strip_c_;      // N: Thomas factors per mode of a parallel run
  std::vector<double> col_scratch_;  // threads x N_l: one column per thread
  long parallel_min_elements_ = 1L << 62;

  // Returns the largest |Δu| in the column; sets changed when the active set moved.
  double relax_column(const DirectionStiffness& s, int i, const double* up, const double* un,
                      const NodeSpec& spec, double* u, double omega, bool& changed);
  // Exact solve of the free columns wrap(i0) .. wrap(i0 + L - 1) with the given
  // bounding columns (null = 0). Returns the largest |Δu|.
  double solve_free_run(const DirectionStiffness& s, int i0, int L, const double* left,
                        const double* right, const NodeSpec& spec, double* u, bool& changed);
  // A column holding soil nodes: damped Newton on T x + g(x) = b. Returns max |Δu|.
  double relax_soil_column(const DirectionStiffness& s, int i, const NodeSpec& spec, double* u_all);
  bool column_free(int i, const NodeSpec& spec) const;

  int nc_, nl_;
  bool modes_ = false;                         // strip solver available (N_l small enough)
  std::vector<double> phi_;                    // N_l x N_l: phi_[n * N_l + j], orthonormal modes
  std::vector<double> lambda_;                 // N_l: eigenvalues of the open-chain Laplacian
  std::vector<double> strip_;                  // N: mode amplitudes of a run, strip_[k * N_l + n]
  std::vector<double> tri_c_, tri_d_, tri_r_;  // N_c: Thomas scratch along a run
  // Column scratch (size N_l).
  std::vector<double> b_, diag_, cp_, dp_, x_, g_, dg_, res_, xt_, trial_;
  std::vector<std::uint8_t> fixed_;
};

}  // namespace bt::beamtire
