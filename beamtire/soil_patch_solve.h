// The linear system of the soil Jacobian over the contact patch (beam_tyre_jacobian.cpp),
// solved directly: for each contact element e = (i, j) of the N_c x N_l net,
//
//     d_e x_e + a_e^- x_(i-1,j) + a_e^+ x_(i+1,j) - k_l (x_(i,j-1) + x_(i,j+1)) = r_e,
//
// neighbour terms only where the neighbour is a contact element too (i periodic). The
// circumferential coefficients a^-, a^+ are -k_c plus the soil's coupling of neighbouring
// elements through the columns they share (soil_contact.h), so the matrix is close to,
// not exactly, symmetric; it is an M-matrix-like, diagonally dominant band. A banded LU
// factorisation without pivoting over the patch ordered (i, j) (half bandwidth N_l)
// solves it in O(n N_l^2), where Gauss-Seidel sweeps converge only linearly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "beamtire/parallel.h"

namespace bt::beamtire {

class SoilPatchSolve {
 public:
  // contact: the contact elements; diag, rhs (m per contact element), a_prev and a_next
  // (the coefficients of x_(i-1,j) and x_(i+1,j); null: -k_c) in contact's order; X: m per
  // element, written for the contact elements. Returns false (X untouched) when the
  // contact elements occupy every position around the ring (the system is then cyclic, not
  // banded).
  bool solve(int n_circ, int n_lat, const std::vector<int>& contact, const double* diag, double k_c,
             double k_l, const double* rhs, int m, double* X, const double* a_prev = nullptr,
             const double* a_next = nullptr) {
    return solve(parallel::Team{}, n_circ, n_lat, contact, diag, k_c, k_l, rhs, m, X, a_prev,
                 a_next);
  }
  // The same inside a team (every thread calls it, barriers inside, same result on every
  // thread): the band's LU factorisation on the leader, then the m right-hand sides split
  // over the team (each substituted on its own, by the same operations as serially).
  bool solve(const parallel::Team& t, int n_circ, int n_lat, const std::vector<int>& contact,
             const double* diag, double k_c, double k_l, const double* rhs, int m, double* X,
             const double* a_prev, const double* a_next);

  std::size_t bytes() const {
    return occupied_.capacity() + slot_.capacity() * sizeof(int) +
           (band_.capacity() + y_.capacity()) * sizeof(double);
  }

 private:
  std::vector<std::uint8_t> occupied_;
  std::vector<int> slot_;     // per band row: index into contact, or -1 (identity row)
  std::vector<double> band_;  // the band, then its LU factors, (2 N_l + 1) per row
  std::vector<double> y_;     // right-hand sides, then the solutions, n band rows per column
  int i0_ = 0, n_ = 0;        // the patch's first ring position, band rows
  bool banded_ = false;       // the leader's verdict, for the team
  // Orders the patch, assembles and factorises the band (false: cyclic).
  bool factor(int n_circ, int n_lat, const std::vector<int>& contact, const double* diag,
              double k_c, double k_l, const double* rhs, int m, const double* a_prev,
              const double* a_next);
  // Right-hand sides q0 .. q1 - 1: both substitutions, then into X.
  void substitute(int n_circ, int n_lat, const std::vector<int>& contact, int m, int q0, int q1,
                  double* X);
};

}  // namespace bt::beamtire
