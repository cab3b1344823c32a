#include "balsim/physics/table.hpp"

#include <algorithm>

namespace balsim {

std::size_t segment_index(std::span<const double> x, double xq) noexcept {
  const std::size_t n = x.size();
  if (n < 2) return 0;
  // upper_bound: first element > xq; segment is the one before it.
  auto it = std::upper_bound(x.begin(), x.end(), xq);
  std::size_t i = static_cast<std::size_t>(it - x.begin());
  if (i == 0) return 0;
  return std::min(i - 1, n - 2);
}

double interpolate(std::span<const double> x, std::span<const double> y, double xq,
                   Extrapolation ex) noexcept {
  const std::size_t n = x.size();
  if (n == 0) return 0.0;
  if (n == 1) return y[0];
  if (ex == Extrapolation::Clamp) {
    if (xq <= x[0]) return y[0];
    if (xq >= x[n - 1]) return y[n - 1];
  }
  const std::size_t i = segment_index(x, xq);
  const double s = (xq - x[i]) / (x[i + 1] - x[i]);
  return y[i] + s * (y[i + 1] - y[i]);
}

double interpolate_slope(std::span<const double> x, std::span<const double> y, double xq,
                         Extrapolation ex) noexcept {
  const std::size_t n = x.size();
  if (n < 2) return 0.0;
  if (ex == Extrapolation::Clamp && (xq < x[0] || xq > x[n - 1])) return 0.0;
  const std::size_t i = segment_index(x, xq);
  return (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
}

}  // namespace balsim
