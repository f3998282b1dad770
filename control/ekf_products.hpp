// The EKF's small matrix products: the covariance propagation Φ P Φᵀ with Φ = I + F + F²/2,
// and the Joseph update's two rank-3 corrections.
//
// Eigen evaluates a 7-row product by packets of two rows and the seventh row as a separate
// reduction for each entry; written out, two columns of the result at a time over each
// loaded column of the left factor, the same products cost ~40 % less (measured with the
// EkfStep benchmark). Each entry is the sum over k in order, a(i,0) b(0,j) first, with
// multiplications and additions rounded separately: the same numbers on every build of one
// architecture (the tests compare them with that definition bit for bit).
#pragma once

#include <Eigen/Dense>

namespace tiltops::control {

using Matrix7 = Eigen::Matrix<double, 7, 7>;
using Matrix7x3 = Eigen::Matrix<double, 7, 3>;

// c = a b. c must not be a or b.
void MultiplyInto(const Matrix7& a, const Matrix7& b, Matrix7& c);
// c = a bᵀ. c must not be a or b.
void MultiplyTransposedInto(const Matrix7& a, const Matrix7& b, Matrix7& c);
// c = a bᵀ for a product the caller knows is symmetric (Φ P Φᵀ as (Φ P) Φᵀ): the lower
// triangle as MultiplyTransposedInto computes it, mirrored into the upper, so that c is
// symmetric to the bit, for 5/8 of the work.
void MultiplyTransposedSymmetricInto(const Matrix7& a, const Matrix7& b, Matrix7& c);
// c −= a bᵀ for 7×3 a and b: a rank-3 correction, each entry c(i,j) − Σ_r a(i,r) b(j,r).
void SubtractRank3(const Matrix7x3& a, const Matrix7x3& b, Matrix7& c);

}  // namespace tiltops::control
