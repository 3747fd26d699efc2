#include "beamtire/lateral_modes.h"

#include <fftw3.h>

#include <cmath>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>

namespace bt::beamtire {

namespace {
// FFTW's planner is not thread-safe (fftw_execute_r2r is): every plan is made and
// destroyed under this lock, so nets can be built inside an enclosing parallel region.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}
}  // namespace

struct LateralModes::Plans {
  fftw_plan forward = nullptr;  // REDFT10 (DCT-II)
  fftw_plan inverse = nullptr;  // REDFT01 (DCT-III)
  explicit Plans(int n) {
    // FFTW_ESTIMATE does not touch the arrays; they only tell the planner the sizes.
    double* in = fftw_alloc_real(static_cast<std::size_t>(n));
    double* out = fftw_alloc_real(static_cast<std::size_t>(n));
    const unsigned flags = FFTW_ESTIMATE | FFTW_UNALIGNED;
    {
      const std::lock_guard<std::mutex> lock(planner_mutex());
      forward = fftw_plan_r2r_1d(n, in, out, FFTW_REDFT10, flags);
      inverse = fftw_plan_r2r_1d(n, in, out, FFTW_REDFT01, flags);
    }
    fftw_free(in);
    fftw_free(out);
    if (forward == nullptr || inverse == nullptr) {
      release();
      throw std::runtime_error("FFTW could not plan a DCT of " + std::to_string(n) + " points");
    }
  }
  ~Plans() { release(); }
  Plans(const Plans&) = delete;
  Plans& operator=(const Plans&) = delete;

 private:
  void release() {
    const std::lock_guard<std::mutex> lock(planner_mutex());
    if (forward != nullptr) fftw_destroy_plan(forward);
    if (inverse != nullptr) fftw_destroy_plan(inverse);
    forward = inverse = nullptr;
  }
};

LateralModes::LateralModes(int n_lat, Method method) : n_(n_lat), method_(method) {
  if (n_lat < 1) throw std::invalid_argument("lateral modes: need N_l >= 1");
  if (method == Method::dense && n_lat > kDenseMaxLayers) {
    throw std::invalid_argument("lateral modes: the dense table is limited to " +
                                std::to_string(kDenseMaxLayers) + " layers");
  }
  const auto n = static_cast<std::size_t>(n_lat);
  lambda_.resize(n);
  for (int m = 0; m < n_lat; ++m)
    lambda_[static_cast<std::size_t>(m)] = 2.0 - 2.0 * std::cos(std::numbers::pi * m / n_lat);
  const double c0 = std::sqrt(1.0 / n_lat), cm = std::sqrt(2.0 / n_lat);
  if (method == Method::dense) {
    phi_.resize(n * n);
    for (int m = 0; m < n_lat; ++m) {
      const double c = m == 0 ? c0 : cm;
      for (int j = 0; j < n_lat; ++j)
        phi_[static_cast<std::size_t>(m * n_lat + j)] =
            c * std::cos(std::numbers::pi * m * (j + 0.5) / n_lat);
    }
    return;
  }
  // REDFT10 gives Y_m = 2 sum_j r_j cos(pi m (j + 1/2) / N): a_m = (c_m / 2) Y_m.
  // REDFT01 gives v_j = X_0 + 2 sum_m X_m cos(...): X_0 = c_0 a_0, X_m = (c_m / 2) a_m.
  scale_.assign(n, 0.5 * cm);
  scale_[0] = 0.5 * c0;
  plans_ = std::make_shared<const Plans>(n_lat);
}

void LateralModes::to_modes(const double* r, double* a) const {
  const int n = n_;
  if (method_ == Method::dense) {
    std::fill_n(a, n, 0.0);
    for (int j = 0; j < n; ++j) {
      const double rj = r[j];
      if (rj == 0.0) continue;
      for (int m = 0; m < n; ++m) a[m] += phi_[static_cast<std::size_t>(m * n + j)] * rj;
    }
    return;
  }
  // FFTW does not write its input for an out-of-place r2r plan (FFTW_PRESERVE_INPUT is
  // the r2r default), so r may be const here.
  fftw_execute_r2r(plans_->forward, const_cast<double*>(r), a);
  for (int m = 0; m < n; ++m) a[m] *= scale_[static_cast<std::size_t>(m)];
}

void LateralModes::from_modes(double* a, double* v) const {
  const int n = n_;
  if (method_ == Method::dense) {
    // Row by row of phi, so the inner loop runs over contiguous j (vectorizes).
    std::fill_n(v, n, 0.0);
    for (int m = 0; m < n; ++m) {
      const double am = a[m];
      const double* pm = phi_.data() + static_cast<std::size_t>(m) * n;
      for (int j = 0; j < n; ++j) v[j] += pm[j] * am;
    }
    return;
  }
  a[0] *= 2.0 * scale_[0];
  for (int m = 1; m < n; ++m) a[m] *= scale_[static_cast<std::size_t>(m)];
  fftw_execute_r2r(plans_->inverse, a, v);
}

}  // namespace bt::beamtire
