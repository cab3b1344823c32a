// balsim — one flight: builds the Problem (events, discontinuities) for a SixDof system,
// runs the chosen integrator, and collects the trajectory table, the event log and the
// summary quantities.
//
// Known-time discontinuities (TimeEvents, stop times): every stage ignition
// ("ignition:<stage>"), burnout ("burnout:<stage>"), propellant exhaustion
// ("propellant_exhausted:<stage>", handler sets the stage's propellant to exactly 0) and
// every thrust-table breakpoint (silent).
// State events (root finding, directional): "liftoff" (Held → Sliding on the rail, free u̇
// rises through 0), "rail_hold" (Sliding → Held, free u̇ falls through 0: u̇ = max(0, free u̇),
// (2.7,1b)), "rail_exit" (s − s_G rises through 0, (2.7,3)), "apogee" (ż_I rises through
// 0: climbing → descending), "termination" (height above launch falls through ALTST; terminal),
// "model_ceiling" / "model_floor" (the altitude reaches the atmosphere's flight range; terminal,
// status "model_range"; docs/models/flight-limits.md).
// The time limit TSTOP ends the run with status "time_limit".
#pragma once

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/integrators/ode_system.hpp"
#include "balsim/integrators/settings.hpp"

namespace balsim {

/// Default bounds on one flight's work (RunOptions::budget; docs/vehicle-format.md, "Run
/// limits"): 10 million CVODE/ERK steps (about 20 s of CPU; a normal flight takes 1e3–1e5) and
/// 100 000 event rows (about 220 MB in memory; a normal flight records tens, a diverging one
/// hundreds of max_mach/max_qbar rows per second of flight).
inline constexpr long kDefaultStepBudget = 10000000;
inline constexpr std::size_t kDefaultEventRows = 100000;

struct RunOptions {
  IntegratorKind integrator = IntegratorKind::Cvode;
  CvodeSettings cvode;
  ErkSettings erk;                  ///< --integrator erk
  Rk4Settings rk4{0.0, 0.0, true};  ///< dt_burn/dt_coast ≤ 0 → the vehicle file's DEL2/DEL1
  KinkSettings kinks;               ///< table-kink events (cvode, erk; off by default)
  double sample_dt = 0.0;   ///< 0 → the vehicle file's sample_dt_s
  LegacySettings legacy;    ///< --integrator legacy; output_dt ≤ 0 → sample_dt
  /// false → summary only: sample rows are neither evaluated nor kept (events, start and end
  /// still are), for studies that need only FlightSummary. CVODE's steps do not depend on it.
  bool record_rows = true;
  /// Bounds on the run's work; reaching one ends it with status "run_limit" (a failure, exit 3).
  /// max_steps 0 → kDefaultStepBudget for cvode/erk and none for the fixed-step methods (whose
  /// steps the run limits bound before the run: t_stop / dt ≤ kMaxFixedSteps).
  RunBudget budget{0, kDefaultEventRows, 0.0};
};

/// One column of the trajectory table.
struct Column {
  std::string name;
  std::string unit;
};

/// The trajectory table's columns (names and units), in order.
const std::vector<Column>& trajectory_columns();
/// Index of the column `name` in trajectory_columns() (std::logic_error if there is none).
std::size_t trajectory_column(const std::string& name);
/// Is a trajectory row with this event label (FlightResult::row_event) a row of the output
/// grid — a sample, the first ("start") or the last ("end") — rather than an event row?
inline bool is_grid_row(const std::string& row_event) {
  return row_event.empty() || row_event == "start" || row_event == "end";
}

/// Fills one trajectory row from a flight point (same order as trajectory_columns(); on the
/// WGS-84 Earth followed by geodetic_columns()).
void trajectory_row(const FlightPoint& fp, const Vehicle& v, std::vector<double>& row);
/// The columns a WGS-84 flight's rows add after trajectory_columns(): geodetic latitude and
/// longitude, NED ground velocity (docs/earth.md).
const std::vector<Column>& geodetic_columns();
/// The columns of the rows trajectory_row() writes for vehicle `v`: trajectory_columns(), then
/// on the WGS-84 Earth geodetic_columns().
std::vector<Column> row_columns(const Vehicle& v);
/// Index of the column `name` in row_columns(v) (std::logic_error if there is none, e.g.
/// "latitude" on the flat Earth).
std::size_t row_column(const Vehicle& v, const std::string& name);

struct EventRecord {
  std::string name;
  double t_s = 0.0;
  double altitude_m = 0.0;   ///< above sea level
  double speed_mps = 0.0;    ///< ground speed
  double mach = 0.0;
};

struct StageSummary {
  std::string name;
  bool failed = false;
  double ignition_time_s = 0.0;
  std::optional<double> burnout_time_s, burnout_speed_mps, burnout_altitude_m, burnout_mach;
  /// (x_cp − x_cg)/b [calibres] just after burnout (sim/sanity.hpp; + = cp behind the cg).
  std::optional<double> burnout_static_margin_cal;
};

/// Names of the terminal state events at the atmosphere's flight range (status "model_range").
inline constexpr const char* kModelCeilingEvent = "model_ceiling";
inline constexpr const char* kModelFloorEvent = "model_floor";

struct FlightSummary {
  /// "ok" (termination altitude reached), "time_limit" (TSTOP), "model_range" (the flight reached
  /// the end of a model's range: the atmosphere's ceiling or floor, or a fixed step left a model's
  /// range), "run_limit" (RunOptions::budget reached: the flight is probably diverging),
  /// "solver_failure". The last three are failures (failed(): exit 3, rows kept).
  std::string status;
  std::string message;
  double range_m = 0.0, cross_range_m = 0.0;
  double apogee_m = 0.0, apogee_above_launch_m = 0.0, apogee_time_s = 0.0;
  bool apogee_from_event = false;  ///< false → no apogee event; the maximum over recorded rows
  double flight_time_s = 0.0;
  double impact_speed_mps = 0.0;
  double max_mach = 0.0, max_mach_time_s = 0.0;
  double max_qbar_pa = 0.0, max_qbar_time_s = 0.0;
  std::optional<double> rail_exit_time_s, rail_exit_speed_mps;
  std::optional<double> liftoff_time_s;
  double initial_mass_kg = 0.0, final_mass_kg = 0.0, propellant_loaded_kg = 0.0;
  /// (x_cp − x_cg)/b [calibres] at t = 0 (the cp at the launch Mach, with the factors of the
  /// motors burning then): + = the cp behind the cg, statically stable.
  double launch_static_margin_cal = 0.0;
  std::vector<StageSummary> stages;
  /// Rotating WGS-84 Earth only (physics/earth.hpp): the end point on the ellipsoid and the
  /// geodesic from the launch site to it (GeographicLib::Geodesic). SI, radians.
  struct Geodetic {
    double latitude_rad = 0.0, longitude_rad = 0.0, height_m = 0.0;
    double geodesic_range_m = 0.0, geodesic_azimuth_rad = 0.0;
  };
  std::optional<Geodetic> geodetic;
  /// Legacy loop: range_m (= final XI, XIO included), flight_time_s, apogee_m/_time_s (largest
  /// ALT at full steps), max_mach, max_qbar_pa (full steps) are the listing's own (OUTAB) values.
  bool listing_values = false;
  /// Ground range [m]: the horizontal distance from the launch point, hypot(range_m, cross_range_m).
  double ground_range_m() const { return std::hypot(range_m, cross_range_m); }
  /// The flight did not end normally ("model_range", "run_limit" or "solver_failure"): exit 3.
  bool failed() const { return status == "model_range" || status == "solver_failure" || status == "run_limit"; }
};

struct FlightResult {
  std::vector<std::vector<double>> rows;  ///< trajectory table (trajectory_columns())
  std::vector<std::string> row_event;     ///< per row: the event's name, empty for samples
  /// Per row: the state vector (SixDof::layout()) and the launch mode it was recorded with, so
  /// that any derived quantity can be re-evaluated (legacy/tables.hpp: the OUTPU tables).
  std::vector<std::vector<double>> row_state;
  std::vector<int> row_mode;
  std::vector<EventRecord> events;
  FlightSummary summary;
  IntegrationResult integration;
  std::vector<std::string> warnings;
  std::vector<double> y_final;
};

/// Builds the integration problem (exposed for tests, benchmarks and other studies). With
/// kinks.mach, one unnamed StateEvent (restart, Direction::Either) g = M − M_k per
/// Aerodynamics::mach_kinks() breakpoint follows the flight's named events.
Problem make_problem(const SixDof& sys, double sample_dt, const KinkSettings& kinks = {});

class IntegratorSession;

/// What simulate() builds for a flight besides its result — the Problem (initial state, time
/// events, the state events' closures), the integrator settings, the recorder's buffers —
/// kept for the next flight on the same thread (studies::FlightEngine). Opaque; it holds no
/// result, and changes none: a flight on a workspace is bit-identical to a fresh simulate().
class FlightWorkspace {
 public:
  FlightWorkspace();
  ~FlightWorkspace();
  FlightWorkspace(FlightWorkspace&&) noexcept;
  FlightWorkspace& operator=(FlightWorkspace&&) noexcept;
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  friend void simulate(const SixDof&, const RunOptions&, IntegratorSession&, FlightWorkspace&, FlightResult&);
};

/// Runs one flight. Never throws for a solver failure (status "solver_failure", rows kept);
/// throws InputError for an invalid vehicle and propagates exceptions from the model.
/// `session` (optional; cvode, erk, rk4): the integrator objects of earlier flights are
/// re-initialised instead of created (balsim/integrators/session.hpp); same results.
FlightResult simulate(const SixDof& sys, const RunOptions& opt, IntegratorSession* session = nullptr);
/// The same flight into `out` on the workspace's, the session's and `out`'s own storage: the
/// same results bit for bit. With opt.record_rows false and a flight like the one before (same
/// settings, vehicle shape, no more events, stages, warnings), it allocates nothing — only a
/// failure's message, kink events (KinkSettings::mach: the kink list) and rows (record_rows)
/// do (tests/test_flight_allocations.cpp).
void simulate(const SixDof& sys, const RunOptions& opt, IntegratorSession& session, FlightWorkspace& ws,
              FlightResult& out);

const char* integrator_name(IntegratorKind k);

}  // namespace balsim
