// balsim — gravity, inverse square (2.9,5–6) or constant. See gravity.hpp.
#include "balsim/physics/gravity.hpp"

#include "balsim/error.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace balsim {

Gravity::Gravity(const GravitySpec& spec)
    : model_(spec.model), g0_(spec.g0_mps2), re_(spec.r_earth_m) {
  if (model_ != GravityModel::InverseSquare && model_ != GravityModel::Constant)
    throw InputError("environment.gravity", "unknown gravity model");
  if (!std::isfinite(g0_) || !(g0_ > 0.0))
    throw InputError("environment.g0_mps2", "must be a finite number > 0 (got " + message_number(g0_) + ")");
  if (!std::isfinite(re_) || !(re_ > 0.0))
    throw InputError("environment.earth_radius_m",
                     "must be a finite number > 0 (got " + message_number(re_) + ")");
}

double Gravity::at(double h) const {
  if (!std::isfinite(h) || !(h > -re_))
    throw OutOfModelRange("gravity: altitude " + message_number(h) +
                            " m is not finite or not above the Earth's centre (h > -" +
                            message_number(re_) + " m)");
  if (model_ == GravityModel::Constant) return g0_;
  const double R = re_ / (re_ + h);  // (2.9,5)
  return g0_ * R * R;                // (2.9,6)
}

}  // namespace balsim
