// balsim — piecewise-linear table interpolation (the listing's INTEQ / INTPL, A1.1 items 6–7).
// Linear between points; beyond the ends the end value is held (Clamp) — the listing's
// linear extrapolation is a legacy behaviour selected explicitly where needed.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace balsim {

enum class Extrapolation { Clamp, Linear };

/// Index i of the segment [x[i], x[i+1]] containing xq (clamped to [0, n−2]).
/// Requires x.size() ≥ 2 and x strictly increasing. Binary search: O(log n), no hint state.
std::size_t segment_index(std::span<const double> x, double xq) noexcept;

/// Linear interpolation of y(x) at xq. x.size() == y.size() ≥ 1.
double interpolate(std::span<const double> x, std::span<const double> y, double xq,
                   Extrapolation ex = Extrapolation::Clamp) noexcept;

/// Slope dy/dx of the interpolant at xq (0 beyond the ends with Clamp).
double interpolate_slope(std::span<const double> x, std::span<const double> y, double xq,
                         Extrapolation ex = Extrapolation::Clamp) noexcept;

}  // namespace balsim
