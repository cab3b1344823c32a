// balsim — wind model (DRES SM 1081 §2.8, equations (2.8,1), (2.4,4–5); A1.2 items 71–75).
//
// The wind W is tabulated against geometric altitude above sea level h_ASL [m] as its
// components (W1, W2, W3) in F_I [m/s] (x downrange, z down: W3 > 0 blows downward).
// Between rows: linear interpolation of each component; beyond the first and last rows
// the end values are held (a single row: a uniform wind). No rows: still air.
// The uniform-gust approximation of §2.8: W is evaluated at the centre of mass only.
//
// The airspeed in F_B follows from V_E = V + W (2.4,5) and (2.8,1):
//   (u_Bg, v_Bg, w_Bg)ᵀ = L_BI·(W1, W2, W3)ᵀ                       (2.8,1)
//   V_B = V_E,B − L_BI·W_I,  i.e. u_B = u_BE − u_Bg, …               (2.4,4a–c)
// where L_BI (2.2,2a) maps F_I components to F_B components and V_E,B is the ground
// velocity in F_B.
//
// Listing differences: the 1983 WIND/INTEQ extrapolates linearly beyond the table ends;
// balsim holds the end values (the report does not say; holding cannot run away).
// Immutable after construction; all queries are pure const functions.
#pragma once

#include "balsim/model/vehicle.hpp"
#include "balsim/physics/table.hpp"

#include <Eigen/Core>
#include <vector>

namespace balsim {

class Wind {
 public:
  /// Validates the table (equal lengths, strictly increasing finite altitudes, finite
  /// components); throws InputError naming the offending field.
  /// listing.table_extrapolation: the table is extrapolated linearly beyond its ends (INTEQ).
  explicit Wind(const WindSpec& spec, const ListingPhysics& listing = {});
  /// The same model rebuilt in place (SixDof::assign): the tables' storage is reused, so a
  /// table no longer than the one it replaces allocates nothing. Throws as the constructor.
  void assign(const WindSpec& spec, const ListingPhysics& listing = {});

  /// (W1, W2, W3) in F_I [m/s] at geometric altitude h_asl_m [m]. Throws
  /// OutOfModelRange (a std::domain_error) for a non-finite altitude.
  Eigen::Vector3d at_I(double h_asl_m) const;

  /// dW/dh in F_I [1/s]: the slope of the table segment above h_asl_m (0 below the first and
  /// from the last row up, where the wind is held). Same domain as at_I().
  Eigen::Vector3d slope_I(double h_asl_m) const;

  /// True if the wind is zero at every altitude (no rows, or every component 0).
  bool calm() const { return calm_; }

 private:
  std::vector<double> alt_m_, w1_, w2_, w3_;
  bool calm_ = true;
  Extrapolation ex_ = Extrapolation::Clamp;
};

/// Airspeed components in F_B, (2.8,1) + (2.4,4): V_B = V_E,B − L_BI·W_I.
/// L_BI: F_I → F_B rotation (2.2,2a); v_ground_B: ground velocity in F_B [m/s];
/// wind_I: wind in F_I [m/s].
inline Eigen::Vector3d airspeed_B(const Eigen::Matrix3d& L_BI, const Eigen::Vector3d& v_ground_B,
                                  const Eigen::Vector3d& wind_I) {
  return v_ground_B - L_BI * wind_I;  // (2.4,4) with (u_Bg, v_Bg, w_Bg) = L_BI·W (2.8,1)
}

}  // namespace balsim
