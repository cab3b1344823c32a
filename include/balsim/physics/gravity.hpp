// balsim — gravity model (DRES SM 1081 §2.9, equations (2.9,5–6)).
//
// Input: geometric altitude above sea level h_ASL [m]. Output: magnitude of the
// acceleration due to gravity g [m/s²], acting along +z_I (down) in F_I (flat Earth,
// §2.2). GravitySpec (vehicle.hpp) selects
//   InverseSquare: g = g0·R²,  R = rE/(rE + h)                        (2.9,5), (2.9,6)
//   Constant:      g = g0
// with g0 and rE from GravitySpec (defaults 9.80665 m/s² and 6 356 766 m, the US 1976
// values; the report prints g0 = 9.80667 m/s² (32.1741 ft/s²) and rE = 6.3567658e6 m,
// which a vehicle file may set explicitly).
//
// Valid for h > −rE (InverseSquare); at() throws OutOfModelRange (a std::domain_error) for h ≤ −rE or a
// non-finite h (both models). Immutable after construction; at() is a pure function.
#pragma once

#include "balsim/model/vehicle.hpp"

namespace balsim {

class Gravity {
 public:
  /// Throws InputError unless g0 and rE are finite and > 0.
  explicit Gravity(const GravitySpec& spec);

  /// g [m/s²] at geometric altitude h_asl_m [m].
  double at(double h_asl_m) const;

  GravityModel model() const { return model_; }
  double g0_mps2() const { return g0_; }
  double r_earth_m() const { return re_; }

 private:
  GravityModel model_;
  double g0_, re_;
};

}  // namespace balsim
