// balsim — private: the extern "C" callbacks shared by the CVODE and ARKODE ERKStep
// steppers (same signatures: CVRhsFn = ARKRhsFn, CVRootFn = ARKRootFn, error handlers) and
// their user data. Every callback catches every exception: a recoverable OutOfModelRange
// from the rhs is reported to the run's ModelRangeGuard (model_range_guard.hpp), which says
// whether to return 1 (the solver retries a smaller step) or −1 (it cannot get past: the step
// fails and the driver ends the run, status model_range); anything else is kept and rethrown
// by the stepper after the solver returns (an OutOfModelRange from the root function then ends
// the run on the driver's last good state with status model_range: event_driver.cpp).
#pragma once

#include <exception>
#include <string>

#include <nvector/nvector_serial.h>

#include "balsim/error.hpp"
#include "balsim/integrators/ode_system.hpp"
#include "model_range_guard.hpp"

namespace balsim::detail {

/// CVODE / ARKODE user data: everything the callbacks need, nothing they own.
struct CallbackData {
  const OdeSystem* sys = nullptr;
  const Problem* problem = nullptr;  ///< its state events are the root functions
  std::size_t n = 0;
  const Branch* branch = nullptr;  ///< the driver's: current segment's branch (t) and discrete mode
  std::exception_ptr error;      ///< first exception thrown by a callback
  std::string message;           ///< last CVODE error message (for SolverError)
  ModelRangeGuard* guard = nullptr;  ///< the driver's: recoverable model errors of the run
  /// The solver's calls of the root functions (sundials_roots) since the stepper last added
  /// them to SolverStats::root_evals. Counted here, not read from CVodeGetNumGEvals /
  /// ERKStepGetNumGEvals: ARKODE's count restarts from zero at the first ERKStepEvolve after
  /// each ERKStepReset (measured on robot9: 5, 24, 3, 2 at successive resets), so a flight
  /// with restarts reported only the calls since its last one (707 of 1,301).
  long g_calls = 0;

  void attach(const Problem& p, const Branch& b, ModelRangeGuard& g) {
    sys = p.system;
    problem = &p;
    n = p.y0.size();
    branch = &b;
    guard = &g;
    g_calls = 0;
  }
  /// Moves the root-function calls counted so far into `root_evals`.
  void take_root_calls(long& root_evals) noexcept {
    root_evals += g_calls;
    g_calls = 0;
  }
  /// Why a step failed: the solver's message and `local` (the largest weighted local errors).
  std::string failure_reason(const std::string& local) const {
    std::string why = message;
    if (!local.empty()) why += "; " + local;
    return why;
  }
};

extern "C" {
// After a callback has thrown, every later call fails at once without calling user code.
// This "sticky" failure matters: CVODE 6.4 treats an rhs failure inside the nonlinear
// solver as a convergence failure and retries with smaller steps; failing every retry
// makes it give up after its maxncf (10) attempts at one step instead of
// creeping up to the throwing time until max_steps.
static int sundials_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* cb = static_cast<CallbackData*>(user);
  if (cb->error) return -1;
  try {
    cb->sys->rhs(t, ConstVec(N_VGetArrayPointer(y), cb->n), Vec(N_VGetArrayPointer(ydot), cb->n),
                 *cb->branch);
    return 0;
  } catch (const OutOfModelRange& e) {
    // A trial state outside a model's range: the guard decides whether the solver retries.
    return cb->guard->retry(t, e.what()) ? 1 : -1;
  } catch (...) {
    if (!cb->error) cb->error = std::current_exception();
    return -1;  // unrecoverable
  }
}

static int sundials_roots(sunrealtype t, N_Vector y, sunrealtype* gout, void* user) {
  auto* cb = static_cast<CallbackData*>(user);
  if (cb->error) return -1;
  ++cb->g_calls;
  try {
    const auto& p = *cb->problem;
    event_values(p, t, ConstVec(N_VGetArrayPointer(y), cb->n), *cb->branch,
                 Vec(gout, p.state_events.size()));
    return 0;
  } catch (...) {
    if (!cb->error) cb->error = std::current_exception();
    return -1;
  }
}

static void sundials_error_handler(int code, const char* /*module*/, const char* /*function*/,
                                char* msg, void* user) {
  // Warnings (code > 0) are dropped; errors are kept for the SolverError text.
  if (code >= 0 || msg == nullptr) return;
  try {
    static_cast<CallbackData*>(user)->message = msg;
  } catch (...) {  // out of memory: the flag name alone will have to do
  }
}
}  // extern "C"

}  // namespace balsim::detail
