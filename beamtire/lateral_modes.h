// The lateral eigenbasis of the tread net's open chain (docs/beam-tyre.md, free runs):
// orthonormal DCT-II modes phi_m(j) = c_m cos(pi m (j + 1/2) / N_l), c_0 = sqrt(1/N_l),
// c_m = sqrt(2/N_l), with eigenvalues 2 - 2 cos(pi m / N_l) of the chain's Laplacian.
//
// Two back-ends compute the same transforms:
//  - dense: an N_l x N_l table, O(N_l^2) per column; the faster one for few layers, and
//    it skips zero entries of a sparse right-hand side;
//  - fftw:  FFTW's REDFT10 / REDFT01 (DCT-II / DCT-III), O(N_l log N_l) per column.
// FFTW plans are made once per size with FFTW_ESTIMATE and FFTW_UNALIGNED, so the plan,
// and with it every rounding, is the same on every run and for any array passed in; a
// transform is a pure function of its input, whichever thread calls it.
#pragma once

#include <memory>
#include <vector>

namespace bt::beamtire {

class LateralModes {
 public:
  enum class Method { dense, fftw };
  // Layers from which `automatic` takes FFTW (below it the dense table is faster;
  // docs/benchmarks.md, BM_LateralModes). Above kDenseMaxLayers the N_l^2 table is not
  // built at all.
  static constexpr int kFftwMinLayers = 32;
  static constexpr int kDenseMaxLayers = 1024;
  static Method automatic(int n_lat) {
    return n_lat >= kFftwMinLayers ? Method::fftw : Method::dense;
  }

  LateralModes(int n_lat, Method method);

  int size() const { return n_; }
  Method method() const { return method_; }
  double eigenvalue(int m) const { return lambda_[static_cast<std::size_t>(m)]; }

  // a = Phi r: the mode amplitudes of a column r (both N_l long, distinct arrays).
  void to_modes(const double* r, double* a) const;
  // v = Phi^T a: the column of the amplitudes a. a is used as scratch (overwritten).
  void from_modes(double* a, double* v) const;

 private:
  struct Plans;  // the two FFTW plans of one size, shared by copies
  int n_;
  Method method_;
  std::vector<double> lambda_;
  std::vector<double> phi_;    // dense: phi_[m * N_l + j]
  std::vector<double> scale_;  // fftw: c_m / 2 (to_modes), and c_m / 2, c_0 (from_modes)
  std::shared_ptr<const Plans> plans_;
};

}  // namespace bt::beamtire
