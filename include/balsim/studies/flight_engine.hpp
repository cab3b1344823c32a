// balsim — one dispersed flight as a study needs it: the outcomes only.
//
// A FlightEngine belongs to one thread and keeps everything one flight needs, re-used from
// flight to flight: the SixDof system (re-pointed at each vehicle by SixDof::assign, its models
// rebuilt into their own storage), the Problem with its event closures and the recorder's
// buffers (FlightWorkspace), the FlightResult, and the IntegratorSession — after the first
// flight on a thread no SUNDIALS object is created, each flight re-initialises the same ones
// (balsim/integrators/session.hpp). It calls simulate() with RunOptions::record_rows = false
// (no trajectory rows: only the start, the events and the end are evaluated).
//
// "Allocates nothing after the first": fly(v, out) makes no heap allocation when `v` has the
// shape of a vehicle flown before on this engine (stage count, table lengths, names no longer)
// and the flight records no more events than before — any dispersed scalar, wind or
// atmosphere values, a stage's failure mode (tests/test_flight_allocations.cpp counts them).
// What may allocate: a vehicle of a new shape; an invalid vehicle or a failed flight (the error
// message); kink events (KinkSettings::mach); the listing physics' thrust_angles_swapped. No
// cache changes a result: every outcome is bit-identical to a fresh SixDof(v) + simulate().
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "balsim/dynamics/six_dof.hpp"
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
  /// Every member as a default Outcome's, the strings' and the vector's storage kept.
  void clear() noexcept;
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
  /// Flies `v` into `out` (every member overwritten; its strings and burnout vector keep their
  /// storage). Never throws for a bad vehicle or a solver failure: those are outcomes.
  /// const: the engine's system, workspace, result and session are storage that changes no
  /// result (one engine per thread: fly() is not thread-safe).
  void fly(const Vehicle& v, Outcome& out) const;
  /// The same, returning a new Outcome.
  Outcome fly(const Vehicle& v) const;
  const RunOptions& options() const { return opt_; }
  const IntegratorSession& session() const { return session_; }

 private:
  RunOptions opt_;
  double az_;
  mutable std::unique_ptr<SixDof> sys_;  ///< assigned each vehicle in turn (null before the first)
  mutable FlightWorkspace workspace_;
  mutable FlightResult result_;
  mutable IntegratorSession session_;
};

}  // namespace balsim::studies
