#include "control/ekf_products.hpp"

#include <cassert>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace tiltops::control {
namespace {

constexpr int kN = 7;

// b(k, j) of the right factor, or b(j, k) for a transposed one (column-major storage).
template <bool kTransposed>
double RightCoeff(const double* b, int k, int j) {
  return kTransposed ? b[kN * k + j] : b[kN * j + k];
}

#if defined(__SSE2__)

// Column j of c: rows 0–5 in three packets, row 6 alone; the sum runs over k in order.
struct ColumnSum {
  __m128d r01, r23, r45;
  double r6;

  void First(const double* ak, double bk) {
    const __m128d v = _mm_set1_pd(bk);
    r01 = _mm_mul_pd(_mm_loadu_pd(ak), v);
    r23 = _mm_mul_pd(_mm_loadu_pd(ak + 2), v);
    r45 = _mm_mul_pd(_mm_loadu_pd(ak + 4), v);
    r6 = ak[6] * bk;
  }
  void Add(__m128d a01, __m128d a23, __m128d a45, double a6, double bk) {
    const __m128d v = _mm_set1_pd(bk);
    r01 = _mm_add_pd(r01, _mm_mul_pd(a01, v));
    r23 = _mm_add_pd(r23, _mm_mul_pd(a23, v));
    r45 = _mm_add_pd(r45, _mm_mul_pd(a45, v));
    r6 += a6 * bk;
  }
  void Store(double* cj) const {
    _mm_storeu_pd(cj, r01);
    _mm_storeu_pd(cj + 2, r23);
    _mm_storeu_pd(cj + 4, r45);
    cj[6] = r6;
  }
};

template <bool kTransposed>
void Multiply(const double* a, const double* b, double* c) {
  // Two columns of c share each column of a as it is loaded (j = 6 alone).
  for (int j = 0; j < kN; j += 2) {
    const bool pair = j + 1 < kN;
    ColumnSum x, y;
    x.First(a, RightCoeff<kTransposed>(b, 0, j));
    if (pair) y.First(a, RightCoeff<kTransposed>(b, 0, j + 1));
    for (int k = 1; k < kN; ++k) {
      const double* ak = a + kN * k;
      const __m128d a01 = _mm_loadu_pd(ak), a23 = _mm_loadu_pd(ak + 2), a45 = _mm_loadu_pd(ak + 4);
      x.Add(a01, a23, a45, ak[6], RightCoeff<kTransposed>(b, k, j));
      if (pair) y.Add(a01, a23, a45, ak[6], RightCoeff<kTransposed>(b, k, j + 1));
    }
    x.Store(c + kN * j);
    if (pair) y.Store(c + kN * (j + 1));
  }
}

#else

template <bool kTransposed>
void Multiply(const double* a, const double* b, double* c) {
  for (int j = 0; j < kN; ++j) {
    for (int i = 0; i < kN; ++i) {
      double s = a[i] * RightCoeff<kTransposed>(b, 0, j);
      for (int k = 1; k < kN; ++k) s += a[kN * k + i] * RightCoeff<kTransposed>(b, k, j);
      c[kN * j + i] = s;
    }
  }
}

#endif

}  // namespace

void MultiplyInto(const Matrix7& a, const Matrix7& b, Matrix7& c) {
  assert(&c != &a && &c != &b);
  Multiply<false>(a.data(), b.data(), c.data());
}

void MultiplyTransposedInto(const Matrix7& a, const Matrix7& b, Matrix7& c) {
  assert(&c != &a && &c != &b);
  Multiply<true>(a.data(), b.data(), c.data());
}

}  // namespace tiltops::control
