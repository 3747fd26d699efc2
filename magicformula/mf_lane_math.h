// Elementary functions over W lanes of doubles, for the staged evaluation
// (mf_eval_state.h). W = 1 is the scalar path and calls the C library, so it is exactly
// the one-point evaluation; W > 1 (even) is the batch path and calls SLEEF's 1.0-ULP
// vector functions two lanes at a time (SSE2 vectors; SLEEF picks the best 128-bit
// variant of the machine at run time). Both are within about one ULP of the exact
// value, so the two paths agree to rounding, not bit for bit.
#pragma once

#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#include <sleef.h>
#define BT_MF_HAVE_SLEEF 1
#else
#define BT_MF_HAVE_SLEEF 0
#endif

namespace bt::mf::lanes {

#if BT_MF_HAVE_SLEEF
template <int W, class Vector, class Scalar>
inline void apply(const double* x, double* y, Vector vf, Scalar sf) {
  if constexpr (W == 1) {
    y[0] = sf(x[0]);
  } else {
    static_assert(W % 2 == 0, "batch width must be even");
    for (int i = 0; i < W; i += 2) _mm_storeu_pd(y + i, vf(_mm_loadu_pd(x + i)));
  }
}
template <int W>
inline void atan(const double* x, double* y) {
  apply<W>(
      x, y, [](__m128d v) { return Sleef_atand2_u10(v); }, [](double v) { return std::atan(v); });
}
template <int W>
inline void sin(const double* x, double* y) {
  apply<W>(
      x, y, [](__m128d v) { return Sleef_sind2_u10(v); }, [](double v) { return std::sin(v); });
}
template <int W>
inline void cos(const double* x, double* y) {
  apply<W>(
      x, y, [](__m128d v) { return Sleef_cosd2_u10(v); }, [](double v) { return std::cos(v); });
}
template <int W>
inline void tan(const double* x, double* y) {
  apply<W>(
      x, y, [](__m128d v) { return Sleef_tand2_u10(v); }, [](double v) { return std::tan(v); });
}
template <int W>
inline void exp(const double* x, double* y) {
  apply<W>(
      x, y, [](__m128d v) { return Sleef_expd2_u10(v); }, [](double v) { return std::exp(v); });
}
template <int W>
inline void cbrt(const double* x, double* y) {
  apply<W>(
      x, y, [](__m128d v) { return Sleef_cbrtd2_u10(v); }, [](double v) { return std::cbrt(v); });
}
template <int W>
inline void pow(const double* x, const double* e, double* y) {
  if constexpr (W == 1) {
    y[0] = std::pow(x[0], e[0]);
  } else {
    for (int i = 0; i < W; i += 2)
      _mm_storeu_pd(y + i, Sleef_powd2_u10(_mm_loadu_pd(x + i), _mm_loadu_pd(e + i)));
  }
}
#else
// Without SSE2 the batch path uses the C library too (same results as W = 1).
#define BT_MF_LANE_FN(name)                             \
  template <int W>                                      \
  inline void name(const double* x, double* y) {        \
    for (int i = 0; i < W; ++i) y[i] = std::name(x[i]); \
  }
BT_MF_LANE_FN(atan)
BT_MF_LANE_FN(sin)
BT_MF_LANE_FN(cos)
BT_MF_LANE_FN(tan)
BT_MF_LANE_FN(exp)
BT_MF_LANE_FN(cbrt)
#undef BT_MF_LANE_FN
template <int W>
inline void pow(const double* x, const double* e, double* y) {
  for (int i = 0; i < W; ++i) y[i] = std::pow(x[i], e[i]);
}
#endif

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
