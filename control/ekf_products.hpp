// The EKF's 7×7 matrix products (covariance propagation Φ P Φᵀ and Φ = I + F + F²/2).
//
// Eigen evaluates a 7×7 product by packets of two rows and the seventh row as a
// separate reduction for each entry; written out, two columns of the result at a time
// over one column of the left factor, the same products cost ~40 % less (measured
// with the EkfStep benchmark). Each entry is the sum over k in order, a(i,0) b(0,j)
// first, multiplications and additions rounded separately: the same numbers on every
// build of one architecture.
#pragma once

#include <Eigen/Dense>

namespace tiltops::control {

using Matrix7 = Eigen::Matrix<double, 7, 7>;

// c = a b. c must not be a or b.
void MultiplyInto(const Matrix7& a, const Matrix7& b, Matrix7& c);
// c = a bᵀ. c must not be a or b.
void MultiplyTransposedInto(const Matrix7& a, const Matrix7& b, Matrix7& c);

}  // namespace tiltops::control
