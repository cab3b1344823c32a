// balsim — sanity warnings on a vehicle that is valid but probably not what was meant
// (docs/vehicle-format.md, "Sanity warnings"). They never stop a run: `balsim run` prints them
// on stderr before anything flies, and they are in summary.json's "warnings".
//   * damping of the wrong sign: C_lp, C_mq or C_nr > 0 (SM 1081 (2.4,13a–c): the damping
//     moments are C_lp p_B, C_mq q_B, C_nr r_B times q_D S b²/(2V); a damping coefficient is
//     negative, and a positive one feeds the rate — the flight may diverge);
//   * a centre of pressure ahead of the centre of gravity (negative static margin) at a
//     tabulated Mach number, with the cg of the loaded vehicle (launch) or of the vehicle with
//     every stage burnt out: x_cp = x_ac(M) + DXCP (plume factors not applied, they act only
//     while a motor burns), x_cg from the mass model (physics/mass_properties.hpp), both F_R x
//     (rearward from the nose). The normal force's moment Z_ABnom (x_ac − x_cg) of (2.4,13b)
//     restores α only when x_ac > x_cg;
//   * an atmosphere deviation row beyond ±50 % in temperature or pressure (A1.2 items 78–79:
//     far outside any air measured on Earth; the first such row is named).
#pragma once

#include <string>
#include <vector>

#include "balsim/model/vehicle.hpp"

namespace balsim {

/// The vehicle's sanity warnings, each "KEY: what is odd (what it does)"; empty when none.
std::vector<std::string> sanity_warnings(const Vehicle& v);

/// Static margin (x_cp − x_cg) / b in calibres: positive when the centre of pressure is behind
/// the centre of gravity (statically stable).
inline double static_margin_calibres(double xcp_m, double xcg_m, double ref_diameter_m) {
  return (xcp_m - xcg_m) / ref_diameter_m;
}

}  // namespace balsim
