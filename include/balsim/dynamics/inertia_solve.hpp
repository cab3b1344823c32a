// balsim — ω̇ = I⁻¹ (M − İ ω − ω × I ω) of (2.3,15)/(2.3,17): the 3×3 solve of the general
// formulation, written out.
//
// inverse_times(I, b) performs exactly the operations of Eigen 3.4's `I.inverse() * b` for a
// fixed 3×3 matrix (Eigen/src/LU/InverseImpl.h: the cofactors c_ij of cofactor_3x3, the
// determinant (c00·m00 + c10·m10) + c20·m20, one division 1/det, the inverse's entries
// (I⁻¹)_ij = c_ji·(1/det); then the product's rows 0 and 1 as one packet, (x_i0·b0 + x_i1·b1) +
// x_i2·b2, and row 2 by Eigen's unrolled scalar reduction, x_20·b0 + (x_21·b1 + x_22·b2)), in the
// same order, so the result is the same bit for bit in the project's build (-ffp-contract=off: no
// fused multiply-adds; generic x86-64, i.e. SSE2 packets of two doubles — a build with wider
// packets may order Eigen's sums differently, and the test would say so).
// What it leaves out is the 3×3 temporary that Eigen stores entry by entry and reads back as
// packets: measured, that saves 8 % of robot9's rhs time for 15 fewer instructions, while the
// solve's arithmetic itself (precomputing I⁻¹ in coast) saves nothing (docs/performance.md §1f;
// probably a 16-byte load that spans two 8-byte stores waiting for them to commit).
// tests/test_inertia_solve.cpp compares it with Eigen's form with == over random, ill-conditioned,
// singular and special matrices and over robot9's inertia tensors.
#pragma once

#include "balsim/physics/frames.hpp"

namespace balsim {

inline Vec3 inverse_times(const Mat3& m, const Vec3& b) noexcept {
  // Cofactors c_ij = m(i1,j1)·m(i2,j2) − m(i1,j2)·m(i2,j1), i1 = (i+1) mod 3, i2 = (i+2) mod 3.
  const double c00 = m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
  const double c10 = m(2, 1) * m(0, 2) - m(2, 2) * m(0, 1);
  const double c20 = m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1);
  const double det = (c00 * m(0, 0) + c10 * m(1, 0)) + c20 * m(2, 0);
  const double invdet = 1.0 / det;
  const double c01 = m(1, 2) * m(2, 0) - m(1, 0) * m(2, 2);
  const double c11 = m(2, 2) * m(0, 0) - m(2, 0) * m(0, 2);
  const double c21 = m(0, 2) * m(1, 0) - m(0, 0) * m(1, 2);
  const double c02 = m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0);
  const double c12 = m(2, 0) * m(0, 1) - m(2, 1) * m(0, 0);
  const double c22 = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
  const double x00 = c00 * invdet, x01 = c10 * invdet, x02 = c20 * invdet;
  const double x10 = c01 * invdet, x11 = c11 * invdet, x12 = c21 * invdet;
  const double x20 = c02 * invdet, x21 = c12 * invdet, x22 = c22 * invdet;
  return {(x00 * b.x() + x01 * b.y()) + x02 * b.z(),
          (x10 * b.x() + x11 * b.y()) + x12 * b.z(),
          x20 * b.x() + (x21 * b.y() + x22 * b.z())};
}

}  // namespace balsim
