#include "control/ekf_products.hpp"

#include <cassert>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace tiltops::control {
namespace {

constexpr int kN = 7;

// The right factor's (k, j) entry: b is K×7 (column-major), or 7×K and used transposed.
template <int K, bool kTransposed>
double RightCoeff(const double* b, int k, int j) {
  return kTransposed ? b[kN * k + j] : b[K * j + k];
}

#if defined(__SSE2__)

// One column of the result: rows 0–5 in three packets of two, row 6 alone; rows above
// 2·kFrom are not computed (kFrom = 0: all; 3: row 6 only). The sum runs over k in order.
template <int kFrom>
struct ColumnSum {
  __m128d r01, r23, r45;
  double r6;

  void First(const double* ak, double bk) {
    const __m128d v = _mm_set1_pd(bk);
    if constexpr (kFrom <= 0) r01 = _mm_mul_pd(_mm_loadu_pd(ak), v);
    if constexpr (kFrom <= 1) r23 = _mm_mul_pd(_mm_loadu_pd(ak + 2), v);
    if constexpr (kFrom <= 2) r45 = _mm_mul_pd(_mm_loadu_pd(ak + 4), v);
    r6 = ak[6] * bk;
  }
  void Add(const double* ak, double bk) {
    const __m128d v = _mm_set1_pd(bk);
    if constexpr (kFrom <= 0) r01 = _mm_add_pd(r01, _mm_mul_pd(_mm_loadu_pd(ak), v));
    if constexpr (kFrom <= 1) r23 = _mm_add_pd(r23, _mm_mul_pd(_mm_loadu_pd(ak + 2), v));
    if constexpr (kFrom <= 2) r45 = _mm_add_pd(r45, _mm_mul_pd(_mm_loadu_pd(ak + 4), v));
    r6 += ak[6] * bk;
  }
  void Store(double* cj) const {
    if constexpr (kFrom <= 0) _mm_storeu_pd(cj, r01);
    if constexpr (kFrom <= 1) _mm_storeu_pd(cj + 2, r23);
    if constexpr (kFrom <= 2) _mm_storeu_pd(cj + 4, r45);
    cj[6] = r6;
  }
  void SubtractFrom(double* cj) const {
    static_assert(kFrom == 0);
    _mm_storeu_pd(cj, _mm_sub_pd(_mm_loadu_pd(cj), r01));
    _mm_storeu_pd(cj + 2, _mm_sub_pd(_mm_loadu_pd(cj + 2), r23));
    _mm_storeu_pd(cj + 4, _mm_sub_pd(_mm_loadu_pd(cj + 4), r45));
    cj[6] -= r6;
  }
};

// Columns j and j + 1 of c (j alone when kPair is false), sharing each loaded column of a.
template <int K, bool kTransposed, bool kSubtract, int kFrom, bool kPair>
void Columns(const double* a, const double* b, double* c, int j) {
  ColumnSum<kFrom> x, y;
  x.First(a, RightCoeff<K, kTransposed>(b, 0, j));
  if constexpr (kPair) y.First(a, RightCoeff<K, kTransposed>(b, 0, j + 1));
  for (int k = 1; k < K; ++k) {
    const double* ak = a + kN * k;
    x.Add(ak, RightCoeff<K, kTransposed>(b, k, j));
    if constexpr (kPair) y.Add(ak, RightCoeff<K, kTransposed>(b, k, j + 1));
  }
  if constexpr (kSubtract) {
    x.SubtractFrom(c + kN * j);
    if constexpr (kPair) y.SubtractFrom(c + kN * (j + 1));
  } else {
    x.Store(c + kN * j);
    if constexpr (kPair) y.Store(c + kN * (j + 1));
  }
}

// c = a op(b), or c −= a op(b); kLower: only what the lower triangle needs.
template <int K, bool kTransposed, bool kSubtract, bool kLower>
void Multiply(const double* a, const double* b, double* c) {
  Columns<K, kTransposed, kSubtract, 0, true>(a, b, c, 0);
  Columns<K, kTransposed, kSubtract, kLower ? 1 : 0, true>(a, b, c, 2);
  Columns<K, kTransposed, kSubtract, kLower ? 2 : 0, true>(a, b, c, 4);
  Columns<K, kTransposed, kSubtract, kLower ? 3 : 0, false>(a, b, c, 6);
}

#else

template <int K, bool kTransposed, bool kSubtract, bool kLower>
void Multiply(const double* a, const double* b, double* c) {
  for (int j = 0; j < kN; ++j) {
    for (int i = kLower ? j : 0; i < kN; ++i) {
      double s = a[i] * RightCoeff<K, kTransposed>(b, 0, j);
      for (int k = 1; k < K; ++k) s += a[kN * k + i] * RightCoeff<K, kTransposed>(b, k, j);
      if constexpr (kSubtract) {
        c[kN * j + i] -= s;
      } else {
        c[kN * j + i] = s;
      }
    }
  }
}

#endif

}  // namespace

void MultiplyInto(const Matrix7& a, const Matrix7& b, Matrix7& c) {
  assert(&c != &a && &c != &b);
  Multiply<kN, false, false, false>(a.data(), b.data(), c.data());
}

void MultiplyTransposedInto(const Matrix7& a, const Matrix7& b, Matrix7& c) {
  assert(&c != &a && &c != &b);
  Multiply<kN, true, false, false>(a.data(), b.data(), c.data());
}

void MultiplyTransposedSymmetricInto(const Matrix7& a, const Matrix7& b, Matrix7& c) {
  assert(&c != &a && &c != &b);
  Multiply<kN, true, false, true>(a.data(), b.data(), c.data());
  for (int j = 1; j < kN; ++j) {
    for (int i = 0; i < j; ++i) c(i, j) = c(j, i);
  }
}

void SubtractRank3(const Matrix7x3& a, const Matrix7x3& b, Matrix7& c) {
  Multiply<3, true, true, false>(a.data(), b.data(), c.data());
}

}  // namespace tiltops::control
