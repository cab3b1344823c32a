// balsim — the safety envelope (see include/balsim/studies/envelope.hpp).
#include "balsim/studies/envelope.hpp"

#include <cmath>
#include <functional>
#include <numbers>

#include "balsim/error.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/studies/dispersion.hpp"

namespace balsim::studies {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

/// Golden-section maximisation of f on [a, b] until b − a ≤ tol; returns the best point.
double golden_max(const std::function<double(double)>& f, double& a, double& b, double tol) {
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  while (b - a > tol) {
    if (fc >= fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = f(d);
    }
  }
  return fc >= fd ? c : d;
}

/// Evaluations of f by golden_max on an interval of width w until it is at most tol.
int golden_evaluations(double w, double tol) {
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  int n = 2;
  for (; w > tol; w *= g) ++n;
  return n;
}

}  // namespace

int envelope_flights(const Vehicle& nominal, const EnvelopeOptions& o) {
  const double span = o.elevation_hi_deg - o.elevation_lo_deg;
  int n = 1 + golden_evaluations(span, o.tolerance_deg) + 1;  // nominal, elevation search, max_range
  if (!nominal.wind.alt_m.empty()) n += 24 + golden_evaluations(30.0, o.tolerance_deg) + golden_evaluations(span, o.tolerance_deg);
  return n + 5 * static_cast<int>(nominal.stages.size());
}

Envelope find_envelope(const Vehicle& nominal, const FlightEngine& engine, const EnvelopeOptions& o) {
  Envelope env;
  Vehicle v = nominal;  // every search flight's vehicle: the nominal at another launch angle
  const auto fly_at = [&](double el_deg, double az_deg) {
    v.launch.theta0_rad = deg_to_rad(el_deg);
    v.launch.psi0_rad = deg_to_rad(az_deg);
    Outcome out = engine.fly(v);
    ++env.flights;
    if (o.on_flight) o.on_flight(env.flights + 1);  // + the nominal
    return out;
  };
  const auto range = [](const Outcome& r) { return r.ok() ? r.ground_range_m : -1.0; };
  env.nominal = {"nominal", nominal.launch.theta0_rad * kDeg, nominal.launch.psi0_rad * kDeg, engine.fly(nominal)};
  if (o.on_flight) o.on_flight(1);
  double az = nominal.launch.psi0_rad * kDeg;
  double lo = o.elevation_lo_deg, hi = o.elevation_hi_deg;
  double el = golden_max([&](double e) { return range(fly_at(e, az)); }, lo, hi, o.tolerance_deg);
  if (!nominal.wind.alt_m.empty()) {  // wind breaks the azimuth symmetry
    double best = -1.0, best_az = az;
    for (int k = 0; k < 24; ++k) {
      const double r = range(fly_at(el, 15.0 * k));
      if (r > best) { best = r; best_az = 15.0 * k; }
    }
    double a = best_az - 15.0, b = best_az + 15.0;
    az = golden_max([&](double z) { return range(fly_at(el, z)); }, a, b, o.tolerance_deg);
    lo = o.elevation_lo_deg;
    hi = o.elevation_hi_deg;
    el = golden_max([&](double e) { return range(fly_at(e, az)); }, lo, hi, o.tolerance_deg);
  }
  env.bracket_lo_deg = lo;
  env.bracket_hi_deg = hi;
  env.max_range = {"max_range", el, az, fly_at(el, az)};

  // Every failure mode alone, at the nominal launch.
  DispersionSpec spec;
  for (std::size_t i = 0; i < nominal.stages.size(); ++i) spec.failures.push_back({i, 0.0, 0.0});
  SampleWorkspace ws(nominal);
  for (std::size_t i = 0; i < nominal.stages.size(); ++i) {
    for (int mode = -1; mode < 4; ++mode) {
      Draw& d = ws.draw;
      d = nominal_draw(spec, nominal);
      const std::string key = indexed_key("stages", i) + " (" + nominal.stages[i].name + ")";
      std::string name;
      if (mode < 0) {
        d.values[2 * i] = 1.0;
        name = key + " no ignition";
      } else {
        d.values[2 * i + 1] = 0.25 * mode;
        name = key + " burnout at " + std::to_string(25 * mode) + " %";
      }
      EnvelopeCase c{name, env.nominal.elevation_deg, env.nominal.azimuth_deg, {}};
      try {
        c.outcome = engine.fly(ws.apply(spec, nominal));
      } catch (const InputError& e) {
        c.outcome.status = "invalid";
        c.outcome.reason = e.what();
      }
      ++env.flights;
      if (o.on_flight) o.on_flight(env.flights + 1);
      env.failures.push_back(std::move(c));
    }
  }
  return env;
}

}  // namespace balsim::studies
