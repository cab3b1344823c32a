// balsim — private: the extern "C" callbacks shared by the CVODE and ARKODE ERKStep
// steppers (same signatures: CVRhsFn = ARKRhsFn, CVRootFn = ARKRootFn, error handlers) and
// their user data. Every callback catches every exception: a recoverable OutOfModelRange
// from the rhs returns 1 (the solver retries a smaller step), anything else is kept and
// rethrown by the stepper after the solver returns (an OutOfModelRange from the root
// function, or the creep guard below, then ends the run on the driver's last good state with
// status model_range: event_driver.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>

#include <nvector/nvector_serial.h>

#include "balsim/error.hpp"
#include "balsim/integrators/ode_system.hpp"

namespace balsim::detail {

/// CVODE / ARKODE user data: everything the callbacks need, nothing they own.
struct CallbackData {
  const OdeSystem* sys = nullptr;
  const Problem* problem = nullptr;  ///< its state events are the root functions
  std::size_t n = 0;
  const Branch* branch = nullptr;  ///< the driver's: current segment's branch (t) and discrete mode
  std::exception_ptr error;      ///< first exception thrown by a callback
  std::string message;           ///< last CVODE error message (for SolverError)
  std::string range_message;     ///< last recoverable OutOfModelRange message from the rhs
  double range_t = 0.0;          ///< time of the first recoverable failure of the current cluster
  long range_count = 0;          ///< recoverable failures within kCreepWindow of range_t

  /// The creep guard. A model's range that ends at a wall the flight runs into (a force that
  /// overflows beyond some altitude) is not an event: CVODE retries ever smaller steps, each
  /// stopping just short of the wall, and creeps towards it until max_steps (2 million steps
  /// and about a minute before this guard). kCreepFailures recoverable failures at trial
  /// times all within kCreepWindow·max(1, |t|) s of each other mean the solver cannot get
  /// past the wall: the failure becomes unrecoverable. No flight that leaves the wall
  /// behind fails that often in so short a time (a normal flight has no recoverable failure
  /// at all: the atmosphere is held at its limits and the limits are terminal events).
  static constexpr long kCreepFailures = 100;
  static constexpr double kCreepWindow = 1e-6;
  bool creeping(double t) {
    if (range_count == 0 || std::abs(t - range_t) > kCreepWindow * std::max(1.0, std::abs(t))) {
      range_t = t;
      range_count = 0;
    }
    return ++range_count >= kCreepFailures;
  }

  void attach(const Problem& p, const Branch& b) {
    sys = p.system;
    problem = &p;
    n = p.y0.size();
    branch = &b;
    range_count = 0;  // a reused stepper (IntegratorSession) starts each flight without a cluster
  }
  /// Why a step failed: the solver's message, the last recoverable rhs failure, `local` (the
  /// largest weighted local errors).
  std::string failure_reason(const std::string& local) const {
    std::string why = message;
    if (!range_message.empty()) why += " (last recoverable rhs failure: " + range_message + ")";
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
    // Recoverable: a trial state outside a model's range; CVODE retries with a smaller step.
    // Kept so that a final failure can say why.
    try {
      cb->range_message = e.what();
      if (cb->creeping(t)) {
        cb->error = std::make_exception_ptr(OutOfModelRange(
            std::to_string(CallbackData::kCreepFailures) + " trial steps failed within " +
            message_number(CallbackData::kCreepWindow * std::max(1.0, std::abs(t))) + " s of t = " +
            message_number(t, 17) + " s and the solver cannot step past it: " + e.what()));
        return -1;
      }
    } catch (...) {
    }
    return 1;
  } catch (...) {
    if (!cb->error) cb->error = std::current_exception();
    return -1;  // unrecoverable
  }
}

static int sundials_roots(sunrealtype t, N_Vector y, sunrealtype* gout, void* user) {
  auto* cb = static_cast<CallbackData*>(user);
  if (cb->error) return -1;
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
