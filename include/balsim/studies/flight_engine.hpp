// balsim — one dispersed flight as a study needs it: the outcomes only.
//
// A FlightEngine belongs to one thread. It builds the SixDof system for each vehicle and calls
// simulate() with RunOptions::record_rows = false (no trajectory rows: only the start, the
// events and the end are evaluated) on its own IntegratorSession: after the first flight on a
// thread no SUNDIALS object is created — each flight re-initialises the same ones
// (balsim/integrators/session.hpp), with results bit-identical to a fresh flight's.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "balsim/integrators/session.hpp"
#include "balsim/model/vehicle.hpp"
#include "balsim/sim/simulation.hpp"

namespace balsim::studies {

/// What a study records of one flight (SI; angles in degrees as in every output file).
struct Outcome {
  std::string status;  ///< "ok" (reached the termination height), "time_limit", "solver_failure", "invalid"
  std::string reason;  ///< empty for "ok"
  double impact_x_m = 0.0, impact_y_m = 0.0;  ///< F_I position at the end, relative to the launcher
  double downrange_m = 0.0, crossrange_m = 0.0;  ///< along / right of the NOMINAL launch azimuth
  double ground_range_m = 0.0;  ///< √(x² + y²)
  double azimuth_deg = 0.0;     ///< atan2(y, x), from x_I towards y_I
  double apogee_m = 0.0;        ///< above sea level
  double flight_time_s = 0.0, impact_speed_mps = 0.0, max_mach = 0.0, max_qbar_pa = 0.0;
  std::vector<double> burnout_speed_mps;  ///< per stage; NaN when the stage did not burn out
  bool ok() const { return status == "ok"; }
};

/// Column names and units of Outcome in samples.csv (after the status columns), for `stages`.
std::vector<std::string> outcome_columns(const std::vector<std::string>& stage_names);
/// The numbers of an Outcome in outcome_columns() order.
std::vector<double> outcome_values(const Outcome& o);

class FlightEngine {
 public:
  /// `nominal_azimuth_rad` defines downrange / cross range for every sample.
  FlightEngine(RunOptions opt, double nominal_azimuth_rad) : opt_(std::move(opt)), az_(nominal_azimuth_rad) {
    opt_.record_rows = false;
  }
  /// Flies `v`. Never throws for a bad vehicle or a solver failure: those are outcomes.
  /// const: the session is a cache of integrator objects that changes no result (one engine
  /// per thread: fly() is not thread-safe).
  Outcome fly(const Vehicle& v) const;
  const RunOptions& options() const { return opt_; }
  const IntegratorSession& session() const { return session_; }

 private:
  RunOptions opt_;
  double az_;
  mutable IntegratorSession session_;
};

}  // namespace balsim::studies
