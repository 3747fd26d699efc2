// The SSE2 vector functions (every x86-64 CPU has SSE2) and the choice between them
// and the AVX2 ones.
#include "magicformula/mf_lane_math.h"

#include <emmintrin.h>
#include <sleef.h>

namespace bt::mf::lanes {

const VectorFunctions* avx2_functions();  // mf_lane_math_avx2.cpp

namespace {

void atan_sse2(const double* x, double* y, int n) {
  for (int i = 0; i < n; i += 2) _mm_storeu_pd(y + i, Sleef_atand2_u10sse2(_mm_loadu_pd(x + i)));
}
void sin_sse2(const double* x, double* y, int n) {
  for (int i = 0; i < n; i += 2) _mm_storeu_pd(y + i, Sleef_sind2_u10sse2(_mm_loadu_pd(x + i)));
}
void cos_sse2(const double* x, double* y, int n) {
  for (int i = 0; i < n; i += 2) _mm_storeu_pd(y + i, Sleef_cosd2_u10sse2(_mm_loadu_pd(x + i)));
}
void tan_sse2(const double* x, double* y, int n) {
  for (int i = 0; i < n; i += 2) _mm_storeu_pd(y + i, Sleef_tand2_u10sse2(_mm_loadu_pd(x + i)));
}
void exp_sse2(const double* x, double* y, int n) {
  for (int i = 0; i < n; i += 2) _mm_storeu_pd(y + i, Sleef_expd2_u10sse2(_mm_loadu_pd(x + i)));
}
void cbrt_sse2(const double* x, double* y, int n) {
  for (int i = 0; i < n; i += 2) _mm_storeu_pd(y + i, Sleef_cbrtd2_u10sse2(_mm_loadu_pd(x + i)));
}
void pow_sse2(const double* x, const double* e, double* y, int n) {
  for (int i = 0; i < n; i += 2)
    _mm_storeu_pd(y + i, Sleef_powd2_u10sse2(_mm_loadu_pd(x + i), _mm_loadu_pd(e + i)));
}

const VectorFunctions kSse2 = {atan_sse2, sin_sse2,  cos_sse2, tan_sse2,
                               exp_sse2,  cbrt_sse2, pow_sse2, "sse2"};

}  // namespace

const VectorFunctions& vector_functions() {
  static const VectorFunctions* chosen = [] {
    __builtin_cpu_init();
    const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    return avx2 ? avx2_functions() : &kSse2;
  }();
  return *chosen;
}

}  // namespace bt::mf::lanes
