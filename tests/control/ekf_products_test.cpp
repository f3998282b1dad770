// The EKF's written-out 7×7 products against the definition and against Eigen.
#include "control/ekf_products.hpp"

#include <gtest/gtest.h>

#include <random>

namespace tiltops::control {
namespace {

Matrix7 RandomMatrix(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  Matrix7 m;
  // Entries over sixty decades, as in a covariance of angles, rates and momentum.
  for (int j = 0; j < 7; ++j) {
    for (int i = 0; i < 7; ++i) m(i, j) = std::ldexp(uni(rng), exponent(rng));
  }
  return m;
}

// The definition, summed over k in order with each product rounded.
double Entry(const Matrix7& a, const Matrix7& b, int i, int j, bool transposed) {
  double s = a(i, 0) * (transposed ? b(j, 0) : b(0, j));
  for (int k = 1; k < 7; ++k) s += a(i, k) * (transposed ? b(j, k) : b(k, j));
  return s;
}

TEST(EkfProducts, EveryEntryIsTheOrderedSumOfItsProducts) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Matrix7 a = RandomMatrix(rng), b = RandomMatrix(rng);
    Matrix7 ab, abt;
    MultiplyInto(a, b, ab);
    MultiplyTransposedInto(a, b, abt);
    for (int i = 0; i < 7; ++i) {
      for (int j = 0; j < 7; ++j) {
        ASSERT_EQ(ab(i, j), Entry(a, b, i, j, false)) << "(a b)(" << i << "," << j << ") trial " << trial;
        ASSERT_EQ(abt(i, j), Entry(a, b, i, j, true)) << "(a bᵀ)(" << i << "," << j << ") trial " << trial;
      }
    }
  }
}

TEST(EkfProducts, AgreeWithEigenToRounding) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 200; ++trial) {
    const Matrix7 a = RandomMatrix(rng), b = RandomMatrix(rng);
    const Matrix7 ab_eigen = a * b, abt_eigen = a * b.transpose();
    // |a| |b|: the size of the sum's terms, which bounds its rounding.
    const Matrix7 scale = a.cwiseAbs() * b.cwiseAbs(), scale_t = a.cwiseAbs() * b.cwiseAbs().transpose();
    Matrix7 ab, abt;
    MultiplyInto(a, b, ab);
    MultiplyTransposedInto(a, b, abt);
    for (int i = 0; i < 7; ++i) {
      for (int j = 0; j < 7; ++j) {
        ASSERT_NEAR(ab(i, j), ab_eigen(i, j), 8e-16 * scale(i, j)) << "trial " << trial;
        ASSERT_NEAR(abt(i, j), abt_eigen(i, j), 8e-16 * scale_t(i, j)) << "trial " << trial;
      }
    }
  }
}

TEST(EkfProducts, IdentityAndZeroAreExact) {
  std::mt19937_64 rng(13);
  const Matrix7 a = RandomMatrix(rng);
  Matrix7 c;
  MultiplyInto(a, Matrix7::Identity(), c);
  EXPECT_TRUE(c == a);
  MultiplyInto(Matrix7::Identity(), a, c);
  EXPECT_TRUE(c == a);
  MultiplyTransposedInto(a, Matrix7::Identity(), c);
  EXPECT_TRUE(c == a);
  MultiplyTransposedInto(Matrix7::Identity(), a, c);
  EXPECT_TRUE(c == a.transpose());
  MultiplyInto(a, Matrix7::Zero(), c);
  EXPECT_TRUE(c.isZero(0.0));
}

}  // namespace
}  // namespace tiltops::control
