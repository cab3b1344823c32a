// balsim — trajectory.csv's columns and one flight point's row (see
// include/balsim/sim/simulation.hpp).
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "balsim/sim/simulation.hpp"

namespace balsim {

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;
double speed(const FlightPoint& fp) { return fp.v_I.norm(); }
}  // namespace

const std::vector<Column>& trajectory_columns() {
  static const std::vector<Column> cols = {
      {"t", "s"},          {"x", "m"},           {"y", "m"},          {"z", "m"},
      {"altitude", "m"},   {"height", "m"},      {"speed", "m/s"},    {"airspeed", "m/s"},
      {"vx", "m/s"},       {"vy", "m/s"},        {"vz", "m/s"},       {"u", "m/s"},
      {"v", "m/s"},        {"w", "m/s"},         {"p", "deg/s"},      {"q", "deg/s"},
      {"r", "deg/s"},      {"phi", "deg"},       {"theta", "deg"},    {"psi", "deg"},
      {"alpha", "deg"},    {"beta", "deg"},      {"mach", "-"},       {"qbar", "Pa"},
      {"mass", "kg"},      {"thrust", "N"},      {"drag", "N"},       {"xcg", "m"},
      {"ycg", "m"},        {"zcg", "m"},         {"ixx", "kg*m^2"},   {"iyy", "kg*m^2"},
      {"izz", "kg*m^2"},   {"density", "kg/m^3"}, {"sound_speed", "m/s"}, {"wind_x", "m/s"},
      {"wind_y", "m/s"},   {"wind_z", "m/s"},    {"rail_s", "m"},     {"aspect_azimuth", "deg"},
      {"aspect_elevation", "deg"}, {"launch_mode", "-"}};
  return cols;
}

std::size_t trajectory_column(const std::string& name) {
  const auto& cols = trajectory_columns();
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i].name == name) return i;
  throw std::logic_error("trajectory column '" + name + "' missing");
}

void trajectory_row(const FlightPoint& fp, const Vehicle& v, std::vector<double>& row) {
  // Aspect angles (2.10,3): observer frame F_T rotated ψ_T about z_I. Azimuth atan2(y_T, x_T);
  // elevation atan2(−z_T, √(x_T² + y_T²)) (the report's arctan(−z_T/x_T) is the same for a
  // target in front of the observer and x_T ≫ y_T; ours is valid in every quadrant).
  const auto& o = v.observer;
  const double dx = fp.r_I.x() - o.x_m, dy = fp.r_I.y() - o.y_m, dz = fp.r_I.z() - o.z_m;
  const double xT = dx * std::cos(o.psi_rad) + dy * std::sin(o.psi_rad);
  const double yT = -dx * std::sin(o.psi_rad) + dy * std::cos(o.psi_rad);
  const double aspect_az = std::atan2(yT, xT), aspect_el = std::atan2(-dz, std::hypot(xT, yT));
  const auto& m = fp.mass;
  // physics listing1983: thrust is |F_T| — what OUTPU's table 4 prints as FX-, FY-, FZ-THR (for a
  // stage of 2 or 3 motors FX-THR alone, its axial sum); balsim's Σ|T| over the motors the
  // listing does not print (docs/legacy.md §7).
  const double thrust = v.listing.any() ? fp.thrust.force_B.norm() : fp.thrust.thrust_N;
  row = {fp.t, fp.r_I.x(), fp.r_I.y(), fp.r_I.z(), fp.altitude_m, fp.height_m, speed(fp), fp.aero.V,
         fp.v_I.x(), fp.v_I.y(), fp.v_I.z(), fp.v_B.x(), fp.v_B.y(), fp.v_B.z(),
         fp.w_B.x() * kDeg, fp.w_B.y() * kDeg, fp.w_B.z() * kDeg,
         fp.euler.phi * kDeg, fp.euler.theta * kDeg, fp.euler.psi * kDeg,
         fp.aero.alpha * kDeg, fp.aero.beta * kDeg, fp.aero.mach, fp.aero.qbar,
         m.mass_kg, thrust, fp.aero.drag_N, m.cg_R.x(), m.cg_R.y(), m.cg_R.z(),
         m.inertia_B(0, 0), m.inertia_B(1, 1), m.inertia_B(2, 2),
         fp.atm.density_kgpm3, fp.atm.sound_speed_mps, fp.wind_I.x(), fp.wind_I.y(), fp.wind_I.z(),
         fp.rail_s_m, aspect_az * kDeg, aspect_el * kDeg, static_cast<double>(static_cast<int>(fp.mode))};
  if (v.earth.model == EarthModel::Wgs84) {  // geodetic_columns(), after the common ones
    const Vec3 v_N = fp.earth.L_IN.transpose() * fp.v_I;
    row.insert(row.end(), {fp.earth.latitude_rad * kDeg, fp.earth.longitude_rad * kDeg, v_N.x(), v_N.y(), v_N.z()});
  }
}

const std::vector<Column>& geodetic_columns() {
  static const std::vector<Column> cols = {{"latitude", "deg"}, {"longitude", "deg"},
                                           {"v_north", "m/s"},  {"v_east", "m/s"},
                                           {"v_down", "m/s"}};
  return cols;
}

std::vector<Column> row_columns(const Vehicle& v) {
  std::vector<Column> cols = trajectory_columns();
  if (v.earth.model == EarthModel::Wgs84) cols.insert(cols.end(), geodetic_columns().begin(), geodetic_columns().end());
  return cols;
}

std::size_t row_column(const Vehicle& v, const std::string& name) {
  const std::vector<Column> cols = row_columns(v);
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i].name == name) return i;
  throw std::logic_error("trajectory column '" + name + "' missing");
}

}  // namespace balsim
