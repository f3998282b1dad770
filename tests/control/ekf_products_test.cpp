// The EKF's written-out products against their definition and against Eigen.
#include "control/ekf_products.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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
    Matrix7 ab, abt, sym;
    MultiplyInto(a, b, ab);
    MultiplyTransposedInto(a, b, abt);
    MultiplyTransposedSymmetricInto(a, b, sym);
    for (int i = 0; i < 7; ++i) {
      for (int j = 0; j < 7; ++j) {
        ASSERT_EQ(ab(i, j), Entry(a, b, i, j, false)) << "(a b)(" << i << "," << j << ") trial " << trial;
        ASSERT_EQ(abt(i, j), Entry(a, b, i, j, true)) << "(a bᵀ)(" << i << "," << j << ") trial " << trial;
        // The symmetric product: the lower triangle as computed, the upper its mirror.
        ASSERT_EQ(sym(i, j), Entry(a, b, std::max(i, j), std::min(i, j), true)) << "sym trial " << trial;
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

TEST(EkfProducts, ForPhiPPhiTransposedTheMirrorIsWithinRoundingOfTheUpperTriangle) {
  // (Φ P) Φᵀ with P symmetric: the upper triangle it computes and the mirrored lower one
  // differ by rounding only.
  std::mt19937_64 rng(15);
  for (int trial = 0; trial < 100; ++trial) {
    const Matrix7 g = RandomMatrix(rng);
    const Matrix7 P = g * g.transpose();
    const Matrix7 phi = Matrix7::Identity() + 0.05 * Matrix7::Random();
    Matrix7 phiP, full, sym;
    MultiplyInto(phi, P, phiP);
    MultiplyTransposedInto(phiP, phi, full);
    MultiplyTransposedSymmetricInto(phiP, phi, sym);
    const Matrix7 scale = (phi.cwiseAbs() * P.cwiseAbs()) * phi.cwiseAbs().transpose();
    for (int j = 0; j < 7; ++j) {
      for (int i = 0; i < 7; ++i) ASSERT_NEAR(sym(i, j), full(i, j), 4e-15 * scale(i, j)) << "trial " << trial;
    }
  }
}

TEST(EkfProducts, Rank3CorrectionSubtractsTheOrderedSum) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Matrix7x3 a, b;
    for (int r = 0; r < 3; ++r) {
      for (int i = 0; i < 7; ++i) {
        a(i, r) = std::ldexp(uni(rng), trial % 40 - 20);
        b(i, r) = uni(rng);
      }
    }
    const Matrix7 c0 = RandomMatrix(rng);
    Matrix7 c = c0;
    SubtractRank3(a, b, c);
    for (int i = 0; i < 7; ++i) {
      for (int j = 0; j < 7; ++j) {
        double s = a(i, 0) * b(j, 0);
        s += a(i, 1) * b(j, 1);
        s += a(i, 2) * b(j, 2);
        ASSERT_EQ(c(i, j), c0(i, j) - s) << "(" << i << "," << j << ") trial " << trial;
      }
    }
  }
}

}  // namespace
}  // namespace tiltops::control
