// balsim — one dispersed flight's outcomes (see include/balsim/studies/flight_engine.hpp).
#include "balsim/studies/flight_engine.hpp"

#include <cmath>
#include <numbers>

#include "balsim/error.hpp"

namespace balsim::studies {

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;
}

std::vector<std::string> outcome_columns(const std::vector<std::string>& stage_names) {
  std::vector<std::string> c = {"impact_x [m]",     "impact_y [m]",    "downrange [m]",  "crossrange [m]",
                                "ground_range [m]", "azimuth [deg]",   "apogee [m]",     "flight_time [s]",
                                "impact_speed [m/s]", "max_mach [-]",  "max_qbar [Pa]"};
  for (std::size_t i = 0; i < stage_names.size(); ++i)
    c.push_back("burnout_speed_" + std::to_string(i) + " [m/s]");
  return c;
}

std::vector<double> outcome_values(const Outcome& o) {
  std::vector<double> v = {o.impact_x_m,     o.impact_y_m,    o.downrange_m,      o.crossrange_m,
                           o.ground_range_m, o.azimuth_deg,   o.apogee_m,         o.flight_time_s,
                           o.impact_speed_mps, o.max_mach,    o.max_qbar_pa};
  v.insert(v.end(), o.burnout_speed_mps.begin(), o.burnout_speed_mps.end());
  return v;
}

void Outcome::clear() noexcept {
  status.clear();
  reason.clear();
  impact_x_m = impact_y_m = downrange_m = crossrange_m = ground_range_m = azimuth_deg = 0.0;
  apogee_m = flight_time_s = impact_speed_mps = max_mach = max_qbar_pa = 0.0;
  burnout_speed_mps.clear();
}

void FlightEngine::fly(const Vehicle& v, Outcome& o) const {
  o.clear();
  o.burnout_speed_mps.assign(v.stages.size(), std::numeric_limits<double>::quiet_NaN());
  try {
    if (sys_) sys_->assign(v);
    else sys_ = std::make_unique<SixDof>(v);
    simulate(*sys_, opt_, session_, workspace_, result_);
    const FlightSummary& s = result_.summary;
    o.status = s.status;
    if (s.status == "ok") o.reason.clear();
    else if (s.status == "time_limit") o.reason = "the time limit ended the flight before impact";
    else o.reason = s.message;
    o.impact_x_m = s.range_m;
    o.impact_y_m = s.cross_range_m;
    o.downrange_m = o.impact_x_m * std::cos(az_) + o.impact_y_m * std::sin(az_);
    o.crossrange_m = -o.impact_x_m * std::sin(az_) + o.impact_y_m * std::cos(az_);
    o.ground_range_m = std::hypot(o.impact_x_m, o.impact_y_m);
    o.azimuth_deg = std::atan2(o.impact_y_m, o.impact_x_m) * kDeg;
    o.apogee_m = s.apogee_m;
    o.flight_time_s = s.flight_time_s;
    o.impact_speed_mps = s.impact_speed_mps;
    o.max_mach = s.max_mach;
    o.max_qbar_pa = s.max_qbar_pa;
    for (std::size_t i = 0; i < s.stages.size() && i < o.burnout_speed_mps.size(); ++i)
      if (s.stages[i].burnout_speed_mps) o.burnout_speed_mps[i] = *s.stages[i].burnout_speed_mps;
  } catch (const InputError& e) {
    o.status = "invalid";
    o.reason = e.what();
  } catch (const std::exception& e) {
    o.status = "solver_failure";
    o.reason = e.what();
  }
}

Outcome FlightEngine::fly(const Vehicle& v) const {
  Outcome o;
  fly(v, o);
  return o;
}

}  // namespace balsim::studies
