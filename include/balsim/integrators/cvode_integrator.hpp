// balsim — CVODE (SUNDIALS 6.4) integration of a balsim::Problem.
// Only cvode_integrator.cpp includes SUNDIALS headers. RAII owners for SUNContext,
// N_Vector and the CVODE memory live there; callbacks catch every exception and the
// wrapper rethrows it after CVode returns; every return code goes through one checker
// that throws SolverError(call, flag, t).
#pragma once

#include "balsim/integrators/ode_system.hpp"
#include "balsim/integrators/settings.hpp"

namespace balsim {

/// Integrates `p` from p.t0 to p.t_end or a terminal event. Stops exactly at every
/// TimeEvent (CVodeSetStopTime) and re-initialises there; locates StateEvents with
/// CVODE's rootfinding (direction honoured via CVodeSetRootDirection), applies their
/// handlers, re-initialises. Samples on the p.sample_dt grid come from CVodeGetDky
/// (dense output) in the step that passes them, never from extra steps; CVODE steps towards
/// the next discontinuity (CV_ONE_STEP), so the trajectory does not depend on sample_dt.
/// A solver failure does not throw: the result has Status::SolverFailure, the message
/// (call, flag, t, reason), and everything recorded up to the failure. Exceptions
/// thrown by the system's rhs or event functions propagate (after clean-up).
IntegrationResult integrate_cvode(const Problem& p, const CvodeSettings& s, const Recorder& rec);

}  // namespace balsim
