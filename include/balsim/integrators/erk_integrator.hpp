// balsim — SUNDIALS ARKODE ERKStep (explicit embedded Runge–Kutta, SUNDIALS 6.4) over a
// balsim::Problem, on the one event driver (same stop times, root directions, samples from
// dense output and failure handling as CVODE; docs/integrators.md). Only
// erk_integrator.cpp includes SUNDIALS headers.
#pragma once

#include <string>
#include <vector>

#include "balsim/integrators/ode_system.hpp"
#include "balsim/integrators/settings.hpp"

namespace balsim {

/// Integrates `p` with ERKStep: stop times at every TimeEvent (ERKStepSetStopTime, then
/// ERKStepReset there), state events by ARKODE's rootfinding (ERKStepSetRootDirection),
/// samples by ERKStepGetDky. Failures: Status::SolverFailure with the last good state.
IntegrationResult integrate_erk(const Problem& p, const ErkSettings& s, const Recorder& rec);

/// The embedded tables of SUNDIALS 6.4 that ErkSettings::table accepts.
const std::vector<std::string>& erk_table_names();

/// Throws InputError unless s is usable (tolerances, table name, limits).
void validate_erk_settings(const ErkSettings& s);

}  // namespace balsim
