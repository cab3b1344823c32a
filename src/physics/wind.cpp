// balsim — tabulated wind in F_I and the airspeed relation (2.8,1) + (2.4,4). See wind.hpp.
#include "balsim/physics/wind.hpp"

#include "balsim/error.hpp"
#include "balsim/physics/table.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace balsim {

namespace {

void check(const WindSpec& s) {
  const std::size_t n = s.alt_m.size();
  if (s.w1_mps.size() != n || s.w2_mps.size() != n || s.w3_mps.size() != n)
    throw InputError("environment.wind", "altitude and W1, W2, W3 tables differ in length (" +
                                 std::to_string(n) + ", " + std::to_string(s.w1_mps.size()) +
                                 ", " + std::to_string(s.w2_mps.size()) + ", " +
                                 std::to_string(s.w3_mps.size()) + ")");
  for (std::size_t i = 0; i < n; ++i) {
    const auto row = [i] { return indexed_key("environment.wind", i); };  // built only to throw
    if (!std::isfinite(s.alt_m[i]))
      throw InputError(row(), "altitude is not a finite number");
    if (i > 0 && !(s.alt_m[i] > s.alt_m[i - 1]))
      throw InputError(row(), "altitudes must be strictly increasing (got " +
                                               message_number(s.alt_m[i]) + " after " +
                                               message_number(s.alt_m[i - 1]) + ")");
    if (!std::isfinite(s.w1_mps[i]))
      throw InputError(row(), "w1_mps is not a finite number");
    if (!std::isfinite(s.w2_mps[i]))
      throw InputError(row(), "w2_mps is not a finite number");
    if (!std::isfinite(s.w3_mps[i]))
      throw InputError(row(), "w3_mps is not a finite number");
  }
}

bool all_zero(const WindSpec& s) {
  for (std::size_t i = 0; i < s.alt_m.size(); ++i)
    if (s.w1_mps[i] != 0.0 || s.w2_mps[i] != 0.0 || s.w3_mps[i] != 0.0) return false;
  return true;
}

}  // namespace

Wind::Wind(const WindSpec& spec, const ListingPhysics& listing) { assign(spec, listing); }

void Wind::assign(const WindSpec& spec, const ListingPhysics& listing) {
  check(spec);
  alt_m_ = spec.alt_m;  // copy-assignment: the vectors' storage is reused
  w1_ = spec.w1_mps;
  w2_ = spec.w2_mps;
  w3_ = spec.w3_mps;
  calm_ = all_zero(spec);
  ex_ = listing.table_extrapolation ? Extrapolation::Linear : Extrapolation::Clamp;
}

Eigen::Vector3d Wind::at_I(double h) const {
  if (!std::isfinite(h))
    throw OutOfModelRange("wind: altitude " + message_number(h) + " m is not a finite number");
  if (calm_) return Eigen::Vector3d::Zero();  // also the empty table
  // §2.8: linear in altitude, ends held (Extrapolation::Clamp). interpolate()'s arithmetic for
  // each column, with the one segment search and fraction that all three share.
  const std::size_t n = alt_m_.size();
  if (n == 1) return {w1_[0], w2_[0], w3_[0]};
  if (ex_ == Extrapolation::Clamp) {
    if (h <= alt_m_[0]) return {w1_[0], w2_[0], w3_[0]};
    if (h >= alt_m_[n - 1]) return {w1_[n - 1], w2_[n - 1], w3_[n - 1]};
  }
  const std::size_t i = segment_index(alt_m_, h);
  const double s = (h - alt_m_[i]) / (alt_m_[i + 1] - alt_m_[i]);
  const auto lerp = [&](const std::vector<double>& w) { return w[i] + s * (w[i + 1] - w[i]); };
  return {lerp(w1_), lerp(w2_), lerp(w3_)};
}

Eigen::Vector3d Wind::slope_I(double h) const {
  if (!std::isfinite(h))
    throw OutOfModelRange("wind: altitude " + message_number(h) + " m is not a finite number");
  if (calm_ || alt_m_.size() < 2) return Eigen::Vector3d::Zero();
  if (ex_ == Extrapolation::Clamp && (h < alt_m_.front() || h >= alt_m_.back())) return Eigen::Vector3d::Zero();
  return {interpolate_slope(alt_m_, w1_, h, ex_), interpolate_slope(alt_m_, w2_, h, ex_),
          interpolate_slope(alt_m_, w3_, h, ex_)};
}

}  // namespace balsim
