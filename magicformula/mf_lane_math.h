// Elementary functions over W lanes of doubles, for the staged evaluation
// (mf_eval_state.h). W = 1 is the scalar path and calls the C library, so it is exactly
// the one-point evaluation; W > 1 (a multiple of 4) is the batch path and calls SLEEF's
// 1.0-ULP vector functions. Both are within about one ULP of the exact value, so the
// two paths agree to rounding, not bit for bit.
#pragma once

#include <cmath>

namespace bt::mf::lanes {

// Vector elementary functions over n doubles (n a multiple of 4), chosen once per
// process: SLEEF's AVX2 variants where the CPU has AVX2 and FMA
// (mf_lane_math_avx2.cpp, the only file built with -mavx2), else its SSE2 ones
// (mf_lane_math.cpp). All are SLEEF's 1.0-ULP functions.
struct VectorFunctions {
  void (*atan)(const double* x, double* y, int n);
  void (*sin)(const double* x, double* y, int n);
  void (*cos)(const double* x, double* y, int n);
  void (*tan)(const double* x, double* y, int n);
  void (*exp)(const double* x, double* y, int n);
  void (*cbrt)(const double* x, double* y, int n);
  void (*pow)(const double* x, const double* e, double* y, int n);
  const char* name;  // "avx2" or "sse2"
};
const VectorFunctions& vector_functions();

template <int W>
inline void atan(const double* x, double* y) {
  if constexpr (W == 1) {
    y[0] = std::atan(x[0]);
  } else {
    vector_functions().atan(x, y, W);
  }
}
template <int W>
inline void sin(const double* x, double* y) {
  if constexpr (W == 1) {
    y[0] = std::sin(x[0]);
  } else {
    vector_functions().sin(x, y, W);
  }
}
template <int W>
inline void cos(const double* x, double* y) {
  if constexpr (W == 1) {
    y[0] = std::cos(x[0]);
  } else {
    vector_functions().cos(x, y, W);
  }
}
template <int W>
inline void tan(const double* x, double* y) {
  if constexpr (W == 1) {
    y[0] = std::tan(x[0]);
  } else {
    vector_functions().tan(x, y, W);
  }
}
template <int W>
inline void exp(const double* x, double* y) {
  if constexpr (W == 1) {
    y[0] = std::exp(x[0]);
  } else {
    vector_functions().exp(x, y, W);
  }
}
template <int W>
inline void cbrt(const double* x, double* y) {
  if constexpr (W == 1) {
    y[0] = std::cbrt(x[0]);
  } else {
    vector_functions().cbrt(x, y, W);
  }
}
template <int W>
inline void pow(const double* x, const double* e, double* y) {
  if constexpr (W == 1) {
    y[0] = std::pow(x[0], e[0]);
  } else {
    vector_functions().pow(x, e, y, W);
  }
}

// y = sin(C atan(B x - E (B x - atan(B x)))) and the same with cos: the Magic Formula
// without D and the shifts, in the scalar path's order of operations. C is one value
// for all lanes (a coefficient) or one per lane.
template <int W, bool kCos, bool kLaneC>
inline void magic(const double* B, const double* C, const double* E, const double* x, double* y) {
  double bx[W], t[W];
  for (int i = 0; i < W; ++i) bx[i] = B[i] * x[i];
  atan<W>(bx, t);
  for (int i = 0; i < W; ++i) t[i] = bx[i] - E[i] * (bx[i] - t[i]);
  atan<W>(t, t);
  for (int i = 0; i < W; ++i) t[i] = (kLaneC ? C[i] : C[0]) * t[i];
  if constexpr (kCos) {
    cos<W>(t, y);
  } else {
    sin<W>(t, y);
  }
}
template <int W>
inline void mf_sin(const double* B, double C, const double* E, const double* x, double* y) {
  magic<W, false, false>(B, &C, E, x, y);
}
template <int W>
inline void mf_cos(const double* B, double C, const double* E, const double* x, double* y) {
  magic<W, true, false>(B, &C, E, x, y);
}

}  // namespace bt::mf::lanes
