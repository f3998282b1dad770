// Shared GoogleTest helpers.
//   EXPECT_EIGEN_NEAR(a, b, tol) / ASSERT_EIGEN_NEAR(a, b, tol): same shape and
//   max |a_ij − b_ij| <= tol; on failure prints both matrices, their difference and the
//   worst element. Works with any Eigen dense expression (vectors, matrices, products).
#pragma once

#include <cmath>
#include <iomanip>
#include <sstream>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace tiltops::testing {

template <typename DerivedA, typename DerivedB>
::testing::AssertionResult EigenNear(const char* a_expr, const char* b_expr, const char* tol_expr,
                                     const Eigen::MatrixBase<DerivedA>& a_in,
                                     const Eigen::MatrixBase<DerivedB>& b_in, double tol) {
  const Eigen::MatrixXd a = a_in.template cast<double>();
  const Eigen::MatrixXd b = b_in.template cast<double>();
  const Eigen::IOFormat fmt(Eigen::FullPrecision, 0, ", ", "\n", "  [", "]");
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure()
           << "Shapes differ: " << a_expr << " is " << a.rows() << "x" << a.cols() << ", "
           << b_expr << " is " << b.rows() << "x" << b.cols();
  }
  const Eigen::MatrixXd diff = a - b;
  Eigen::Index wr = 0, wc = 0;
  double worst = 0.0;
  bool finite = true;
  for (Eigen::Index c = 0; c < diff.cols(); ++c) {
    for (Eigen::Index r = 0; r < diff.rows(); ++r) {
      const double d = std::abs(diff(r, c));
      if (!std::isfinite(d)) finite = false;
      if (!std::isfinite(d) || d > worst) {
        worst = d;
        wr = r;
        wc = c;
      }
    }
  }
  if (finite && worst <= tol) return ::testing::AssertionSuccess();
  std::ostringstream os;
  os << std::setprecision(17);
  os << "Matrices differ by more than " << tol_expr << " = " << tol << ":\n"
     << a_expr << " =\n" << a.format(fmt) << "\n"
     << b_expr << " =\n" << b.format(fmt) << "\n"
     << "difference (a - b) =\n" << diff.format(fmt) << "\n"
     << "worst |a - b| = " << worst << " at (" << wr << ", " << wc << ")";
  return ::testing::AssertionFailure() << os.str();
}

}  // namespace tiltops::testing

#define EXPECT_EIGEN_NEAR(a, b, tol) \
  EXPECT_PRED_FORMAT3(::tiltops::testing::EigenNear, a, b, tol)
#define ASSERT_EIGEN_NEAR(a, b, tol) \
  ASSERT_PRED_FORMAT3(::tiltops::testing::EigenNear, a, b, tol)
