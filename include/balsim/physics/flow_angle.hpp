// balsim — the arctangent of the flow angles (SM 1081 (2.4,6a–b), (2.4,12)) with one atan.
//
// α = atan2(w, |u|), β = atan2(v, √(u² + w²)) and α_fin = atan2(w_fin, |u|) (aerodynamics.hpp)
// all have a second argument b ≥ 0. For b > 0 and a finite quotient a/b, atan2(a, b) =
// atan(a/b) in real arithmetic, and the C library's atan costs well under half its atan2
// (glibc 2.36, x86-64: about 66 against 155 instructions a call, callgrind); everything else
// (b = 0, a/b overflowing, infinities, NaN) is left to atan2 itself.
//
// Round-off (docs/performance.md §1d): with r̂ = fl(a/b) = r(1 + δ), |δ| ≤ 2⁻⁵³,
// atan(r̂) = atan(r)(1 + κδ) to first order with κ = r/((1 + r²) atan r) ∈ (0, 1] (since
// |atan r| ≥ |r|/(1 + r²)), so the quotient adds at most half an ulp of relative error; with
// atan and atan2 each within 1 ulp of the exact value, the two forms differ by at most
// 2.5 ulp — results move by round-off only (tests/test_rhs_kernels.cpp: ≤ 3 ulp over the
// whole range of quotients; the measured maximum is printed there).
#pragma once

#include <cmath>

namespace balsim {

/// atan2(a, b) for b ≥ 0 (or NaN), as atan(a/b) where that is the same angle; radians in [−π/2, π/2].
inline double flow_angle(double a, double b) noexcept {
  const double r = a / b;
  return b > 0.0 && std::isfinite(r) ? std::atan(r) : std::atan2(a, b);
}

}  // namespace balsim
