// balsim — the safety envelope (`balsim envelope`, docs/dispersion.md "Safety envelope"):
//   * the maximum ground range over launch elevation (golden-section search on [lo, hi], to a
//     stated tolerance in elevation), and over azimuth too when the vehicle has wind (a 15°
//     scan, then golden section within ±15° of the best, then elevation again);
//   * every failure mode alone at the nominal launch: each stage not igniting, and each stage
//     burning out at 0 %, 25 %, 50 %, 75 % of its burn (0 %: no thrust at all, the same flight
//     as not igniting; the unburnt propellant stays aboard).
// Ground range is flat at its maximum, so an elevation tolerance δ gives a range within
// about ½ R'' δ² of the maximum; the search reports the bracket it ended with.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "balsim/studies/flight_engine.hpp"
#include "balsim/model/vehicle.hpp"

namespace balsim::studies {

struct EnvelopeOptions {
  double elevation_lo_deg = 5.0, elevation_hi_deg = 89.0;
  double tolerance_deg = 0.02;  ///< final bracket width in elevation (and azimuth)
  /// Called after every flight with the number flown so far (may be empty): progress lines.
  std::function<void(int flights)> on_flight;
};

/// The number of flights find_envelope() flies for `nominal` (for a progress line's total).
int envelope_flights(const Vehicle& nominal, const EnvelopeOptions& o);

struct EnvelopeCase {
  std::string name;  ///< "max_range", "stages[1] no ignition", "stages[0] burnout at 25 %", ...
  double elevation_deg = 0.0, azimuth_deg = 0.0;
  Outcome outcome;
};

struct Envelope {
  EnvelopeCase nominal, max_range;
  double bracket_lo_deg = 0.0, bracket_hi_deg = 0.0;  ///< elevation bracket of the maximum
  int flights = 0;
  std::vector<EnvelopeCase> failures;
};

Envelope find_envelope(const Vehicle& nominal, const FlightEngine& engine, const EnvelopeOptions& o);

}  // namespace balsim::studies
