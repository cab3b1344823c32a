// balsim — a flight's Problem from its SixDof (private to src/sim/; the public entry points are
// make_problem() and simulate(), include/balsim/sim/simulation.hpp).
//
// The time events (ignitions, propellant exhaustion, burnouts; every other thrust-table
// breakpoint as a silent stop time), the state events of FlightEvents (liftoff, rail exit,
// apogee, max q̄, max Mach, termination, rail hold, the atmosphere's ceiling and floor, the Mach
// kinks) with the batched g_all, and ERK's shared step-end evaluation (SharedFlightPoint,
// docs/integrators.md "One evaluation at the step end"). build_problem() works in place on a
// kept ProblemStore, so that a flight on a FlightWorkspace allocates nothing after the first
// (docs/dispersion.md).
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/integrators/ode_system.hpp"
#include "balsim/integrators/recycler.hpp"
#include "balsim/sim/simulation.hpp"

namespace balsim::sim_detail {

class FlightEvents;  // src/sim/flight_problem.cpp

/// What build_problem() keeps of a flight's Problem for the next one (FlightWorkspace).
struct ProblemStore {
  /// Kept for further flights (a FlightWorkspace): room is made for what later flights may
  /// need (event names); false for one flight (make_problem(), simulate() without a workspace).
  bool keep = true;
  std::shared_ptr<FlightEvents> events;  ///< shared with the state events' closures
  std::optional<StateLayout> layout;     ///< that of state_names / state_groups
  std::vector<double> named, discontinuities;
  Recycler<TimeEvent> spare_time_events;
};

/// The Problem of a flight of `sys`, built into `p` (and `st`) in place: the vectors keep their
/// storage, the state events' closures are made once and re-pointed through st.events (a
/// Problem built on a fresh store is make_problem()'s). p.budget is left to the caller.
void build_problem(const SixDof& sys, double sample_dt, const KinkSettings& kinks, Problem& p, ProblemStore& st);

}  // namespace balsim::sim_detail
