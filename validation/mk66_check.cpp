// mk66_check — vehicles/mk66.yaml against the Mk 66 / M151 rocket's public performance figures
// (vehicles/data/mk66/README.md): "burnout speed roughly Mach 2 at sea level" and "maximum
// range about 7.5 km (fire-control range limit)".
//
//   mk66_check --vehicle vehicles/mk66.yaml --out DIR [--quiet]
//
// Flies the file as shipped (30°) and at the launch elevation that maximises the ground range
// (coarse scan 5°..85° every 5°, then golden-section search to 0.05° on the bracket around
// the best point), CVODE at the default tolerances. Compares:
//   * burnout Mach with "roughly Mach 2": a figure given to one significant digit says only
//     that the value rounds to 2, i.e. lies in [1.5, 2.5) — that interval is the tolerance;
//   * maximum range with "about 7.5 km": "about" with a two-significant-digit figure; we read
//     it as ±10 % → [6.75, 8.25] km (wider than the 0.7 % rounding of "7.5", close to the
//     uncertainty of the vehicle file's own assumptions: plume drag ±6 %, C_mq and C_lp
//     estimated). The figure is a fire-control range limit, which sits at or below the
//     ballistic maximum: a simulated maximum somewhat above 7.5 km is expected (README.md,
//     "Mk 66", also states the stricter reading [7.25, 7.75) km and what it would give).
// Exit 0 pass, 1 fail, 2 error.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/sim/simulation.hpp"
#include "check_report.hpp"

namespace fs = std::filesystem;
using namespace balsim;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Shot {
  double elevation_deg = 0, range_m = 0, burnout_mach = 0, burnout_speed = 0, burnout_time = 0;
  double apogee_m = 0, flight_time = 0, impact_speed = 0;
};

Shot fly(const Vehicle& base, double elevation_deg) {
  Vehicle v = base;
  v.launch.theta0_rad = deg_to_rad(elevation_deg);
  const SixDof sys(v);
  RunOptions opt;  // CVODE, default tolerances (rtol 1e-10): range error ≪ 1 m
  const FlightResult r = simulate(sys, opt);
  if (r.summary.status != "ok")
    throw std::runtime_error("flight at " + std::to_string(elevation_deg) + " deg ended with " + r.summary.status +
                             " " + r.summary.message);
  Shot s;
  s.elevation_deg = elevation_deg;
  s.range_m = std::hypot(r.summary.range_m, r.summary.cross_range_m);
  if (r.summary.stages.empty() || !r.summary.stages[0].burnout_mach) throw std::runtime_error("no burnout recorded");
  s.burnout_mach = *r.summary.stages[0].burnout_mach;
  s.burnout_speed = *r.summary.stages[0].burnout_speed_mps;
  s.burnout_time = *r.summary.stages[0].burnout_time_s;
  s.apogee_m = r.summary.apogee_above_launch_m;
  s.flight_time = r.summary.flight_time_s;
  s.impact_speed = r.summary.impact_speed_mps;
  return s;
}

std::string g(double x, int p = 5) { return balsim::validation::sig(x, p); }

int run(const fs::path& file, const fs::path& out, bool quiet) {
  const Vehicle v = load_vehicle_yaml(file.string());
  const double shipped_deg = v.launch.theta0_rad * 180.0 / kPi;
  const Shot shipped = fly(v, shipped_deg);

  std::vector<Shot> scan;
  for (double e = 5.0; e <= 85.0; e += 5.0) scan.push_back(fly(v, e));
  std::size_t ib = 0;
  for (std::size_t i = 1; i < scan.size(); ++i)
    if (scan[i].range_m > scan[ib].range_m) ib = i;
  if (ib == 0 || ib + 1 == scan.size()) throw std::runtime_error("range maximum at the end of the scan");
  // Golden section on [e_{ib−1}, e_{ib+1}] (range is unimodal in elevation there).
  const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = scan[ib - 1].elevation_deg, b = scan[ib + 1].elevation_deg;
  double c = b - phi * (b - a), d = a + phi * (b - a);
  Shot sc = fly(v, c), sd = fly(v, d);
  int evals = 2;
  while (b - a > 0.05) {
    if (sc.range_m > sd.range_m) { b = d; d = c; sd = sc; c = b - phi * (b - a); sc = fly(v, c); }
    else { a = c; c = d; sc = sd; d = a + phi * (b - a); sd = fly(v, d); }
    ++evals;
  }
  const Shot best = sc.range_m > sd.range_m ? sc : sd;

  // Public figures and the tolerances their wording allows (header comment, README.md).
  const double mach_lo = 1.5, mach_hi = 2.5;     // "roughly Mach 2": rounds to 2
  const double range_lo = 6750, range_hi = 8250;  // "about 7.5 km": ±10 %
  const bool mach_ok = best.burnout_mach >= mach_lo && best.burnout_mach < mach_hi &&
                       shipped.burnout_mach >= mach_lo && shipped.burnout_mach < mach_hi;
  const bool range_ok = best.range_m >= range_lo && best.range_m <= range_hi;
  const bool all = mach_ok && range_ok;

  std::ostringstream md;
  md << "### Mk 66 / M151 (`vehicles/" << file.filename().string() << "`)\n\n"
     << "CVODE, default tolerances. Range-maximising elevation: scan 5°–85° every 5°, then golden-section search "
        "to 0.05° (" << scan.size() + 1 + evals << " flights).\n\n"
     << "| quantity | balsim, shipped " << g(shipped_deg, 3) << "° | balsim, best elevation " << g(best.elevation_deg, 4)
     << "° | public figure | accepted | |\n|---|---|---|---|---|---|\n"
     << "| burnout Mach | " << g(shipped.burnout_mach, 4) << " | " << g(best.burnout_mach, 4)
     << " | roughly Mach 2 (sea level) | [1.5, 2.5) | " << (mach_ok ? "ok" : "**FAIL**") << " |\n"
     << "| burnout speed [m/s] | " << g(shipped.burnout_speed, 4) << " | " << g(best.burnout_speed, 4) << " | – | – | |\n"
     << "| burnout time [s] | " << g(shipped.burnout_time, 4) << " | " << g(best.burnout_time, 4) << " | 1.112 (motor data) | – | |\n"
     << "| ground range [km] | " << g(shipped.range_m / 1000, 4) << " | " << g(best.range_m / 1000, 4)
     << " | maximum about 7.5 (fire-control limit) | [6.75, 8.25] | " << (range_ok ? "ok" : "**FAIL**") << " |\n"
     << "| apogee above launch [km] | " << g(shipped.apogee_m / 1000, 4) << " | " << g(best.apogee_m / 1000, 4) << " | – | – | |\n"
     << "| flight time [s] | " << g(shipped.flight_time, 4) << " | " << g(best.flight_time, 4) << " | – | – | |\n"
     << "| impact speed [m/s] | " << g(shipped.impact_speed, 4) << " | " << g(best.impact_speed, 4) << " | – | – | |\n\n"
     << "Range against elevation (scan): ";
  for (std::size_t i = 0; i < scan.size(); ++i)
    md << (i ? ", " : "") << g(scan[i].elevation_deg, 3) << "°: " << g(scan[i].range_m / 1000, 4) << " km";
  md << ".\n\n";
  const double over = best.range_m / 7500.0 - 1.0;
  md << "The simulated maximum range is " << g(100.0 * over, 2) << " % " << (over >= 0 ? "above" : "below")
     << " the public \"about 7.5 km\", a fire-control range limit and so at or below the ballistic maximum. "
        "Read strictly as a figure rounded to 0.5 km, [7.25, 7.75) km, it would "
     << (best.range_m >= 7250 && best.range_m < 7750 ? "also pass" : "fail") << "; rounded to 0.1 km, [7.45, 7.55) km, it would "
     << (best.range_m >= 7450 && best.range_m < 7550 ? "also pass" : "fail") << ". Burnout Mach "
     << g(best.burnout_mach, 3) << " against \"roughly Mach 2\" (" << g(100.0 * (best.burnout_mach / 2.0 - 1.0), 2)
     << " %).\n\n";

  nlohmann::json j;
  j["pass"] = all;
  auto shot = [](const Shot& s) {
    return nlohmann::json{{"elevation_deg", s.elevation_deg}, {"range_m", s.range_m}, {"burnout_mach", s.burnout_mach},
                          {"burnout_speed_mps", s.burnout_speed}, {"burnout_time_s", s.burnout_time},
                          {"apogee_m", s.apogee_m}, {"flight_time_s", s.flight_time}};
  };
  j["shipped"] = shot(shipped);
  j["best"] = shot(best);
  for (const auto& s : scan) j["scan"].push_back(shot(s));
  j["accepted"] = {{"burnout_mach", {mach_lo, mach_hi}}, {"range_m", {range_lo, range_hi}}};
  return balsim::validation::write_check_report(out, "mk66", md.str(), j, all, quiet, "mk66");
}

}  // namespace

int main(int argc, char** argv) { return balsim::validation::vehicle_check_main(argc, argv, "mk66_check", run); }
