// The AVX2 vector functions (SLEEF's avx2 variants, four lanes at a time). This file
// alone is built with -mavx2 -mfma and holds nothing but these loops (no inline code
// shared with other files, so no AVX2 instruction can leak into the portable code);
// mf_lane_math.cpp calls them only on a CPU with AVX2 and FMA.
#include <immintrin.h>
#include <sleef.h>

#include "magicformula/mf_lane_math.h"

namespace bt::mf::lanes {
namespace {

void atan_avx2(const double* x, double* y, int n) {
  for (int i = 0; i < n; i += 4)
    _mm256_storeu_pd(y + i, Sleef_atand4_u10avx2(_mm256_loadu_pd(x + i)));
}
void sin_avx2(const double* x, double* y, int n) {
  for (int i = 0; i < n; i += 4)
    _mm256_storeu_pd(y + i, Sleef_sind4_u10avx2(_mm256_loadu_pd(x + i)));
}
void cos_avx2(const double* x, double* y, int n) {
  for (int i = 0; i < n; i += 4)
    _mm256_storeu_pd(y + i, Sleef_cosd4_u10avx2(_mm256_loadu_pd(x + i)));
}
void tan_avx2(const double* x, double* y, int n) {
  for (int i = 0; i < n; i += 4)
    _mm256_storeu_pd(y + i, Sleef_tand4_u10avx2(_mm256_loadu_pd(x + i)));
}
void exp_avx2(const double* x, double* y, int n) {
  for (int i = 0; i < n; i += 4)
    _mm256_storeu_pd(y + i, Sleef_expd4_u10avx2(_mm256_loadu_pd(x + i)));
}
void cbrt_avx2(const double* x, double* y, int n) {
  for (int i = 0; i < n; i += 4)
    _mm256_storeu_pd(y + i, Sleef_cbrtd4_u10avx2(_mm256_loadu_pd(x + i)));
}
void pow_avx2(const double* x, const double* e, double* y, int n) {
  for (int i = 0; i < n; i += 4)
    _mm256_storeu_pd(y + i, Sleef_powd4_u10avx2(_mm256_loadu_pd(x + i), _mm256_loadu_pd(e + i)));
}

const VectorFunctions kAvx2 = {atan_avx2, sin_avx2,  cos_avx2, tan_avx2,
                               exp_avx2,  cbrt_avx2, pow_avx2, "avx2"};

}  // namespace

const VectorFunctions* avx2_functions() {
  return &kAvx2;
}

}  // namespace bt::mf::lanes
