// The linear system of the soil Jacobian over the contact patch (beam_tyre_jacobian.cpp),
// solved directly: for each contact element e = (i, j) of the N_c x N_l net,
//
//     d_e x_e - k_c (x_(i-1,j) + x_(i+1,j)) - k_l (x_(i,j-1) + x_(i,j+1)) = r_e,
//
// neighbour terms only where the neighbour is a contact element too (i periodic). The
// matrix is symmetric and diagonally dominant (d_e >= 2 k_c + k_l deg), so a banded
// Cholesky factorisation over the patch ordered (i, j) (half bandwidth N_l) solves it in
// O(n N_l^2), where Gauss-Seidel sweeps converge only linearly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bt::beamtire {

class SoilPatchSolve {
 public:
  // contact: the contact elements; diag and rhs (m per contact element, in contact's
  // order); X: m per element, written for the contact elements. Returns false (X untouched) when
  // the contact elements occupy every position around the ring (the system is then cyclic, not
  // banded).
  bool solve(int n_circ, int n_lat, const std::vector<int>& contact, const double* diag, double k_c,
             double k_l, const double* rhs, int m, double* X);

  std::size_t bytes() const {
    return occupied_.capacity() + slot_.capacity() * sizeof(int) +
           (band_.capacity() + y_.capacity()) * sizeof(double);
  }

 private:
  std::vector<std::uint8_t> occupied_;
  std::vector<int> slot_;     // per band row: index into contact, or -1 (identity row)
  std::vector<double> band_;  // lower band of the Cholesky factor, (N_l + 1) per row
  std::vector<double> y_;     // right-hand sides, then the solution, m per band row
};

}  // namespace bt::beamtire
