// balsim — private: the extern "C" callbacks shared by the CVODE and ARKODE ERKStep
// steppers (same signatures: CVRhsFn = ARKRhsFn, CVRootFn = ARKRootFn, error handlers) and
// their user data. Every callback catches every exception: a recoverable OutOfModelRange
// from the rhs is reported to the run's ModelRangeGuard (model_range_guard.hpp), which says
// whether to return 1 (the solver retries a smaller step) or −1 (it cannot get past: the step
// fails and the driver ends the run, status model_range); anything else is kept and rethrown
// by the stepper after the solver returns (an OutOfModelRange from the root function then ends
// the run on the driver's last good state with status model_range: event_driver.cpp).
#pragma once

#include <algorithm>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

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
  /// Optional (ERKStep): the rhs through this, which keeps its evaluation; the root function
  /// takes the event values from it when its (t, y, branch) are bitwise those of the last rhs
  /// call that returned (`kept`). Null: rhs and root function evaluate on their own.
  SharedEvaluation* shared = nullptr;
  struct Kept {
    bool valid = false;
    double t = 0.0;
    Branch branch;
    std::vector<double> y;
  } kept;
  long shared_calls = 0;  ///< root-function calls served by `shared` (as g_calls)

  void attach(const Problem& p, const Branch& b, ModelRangeGuard& g, SharedEvaluation* s = nullptr) {
    sys = p.system;
    problem = &p;
    n = p.y0.size();
    branch = &b;
    guard = &g;
    g_calls = 0;
    shared = s;
    shared_calls = 0;
    kept.valid = false;
    kept.y.resize(n);
  }
  /// Is (t, y, b) bit for bit the point of the kept evaluation? (memcmp: −0.0 ≠ +0.0 and a NaN
  /// Branch::t equals itself, as bits.)
  bool at_kept(double t, const double* y, const Branch& b) const noexcept {
    return kept.valid && std::memcmp(&t, &kept.t, sizeof t) == 0 &&
           std::memcmp(&b.t, &kept.branch.t, sizeof b.t) == 0 && b.mode == kept.branch.mode &&
           std::memcmp(y, kept.y.data(), n * sizeof(double)) == 0;
  }
  /// Moves the root-function calls counted so far into `root_evals`.
  void take_root_calls(long& root_evals, long& shared_root_evals) noexcept {
    root_evals += g_calls;
    shared_root_evals += shared_calls;
    g_calls = 0;
    shared_calls = 0;
  }
  /// Why a step failed: the solver's message and `local` (the largest weighted local errors).
  std::string failure_reason(const std::string& local) const {
    std::string why = message;
    if (!local.empty()) why += "; " + local;
    return why;
  }
};

/// The data of a callback's vector: every vector the steppers hand to CVODE and ARKODE is serial
/// (N_VNew_Serial and its clones), so NV_DATA_S reads it without N_VGetArrayPointer's call
/// through the ops table (two per rhs call: ≈ 1 % of an ERK flight).
inline double* serial_data(N_Vector v) noexcept { return NV_DATA_S(v); }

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
    const double* yp = serial_data(y);
    if (cb->shared != nullptr) {
      cb->kept.valid = false;
      cb->shared->rhs(t, ConstVec(yp, cb->n), Vec(serial_data(ydot), cb->n), *cb->branch);
      cb->kept.t = t;
      cb->kept.branch = *cb->branch;
      std::copy(yp, yp + cb->n, cb->kept.y.begin());
      cb->kept.valid = true;
      return 0;
    }
    cb->sys->rhs(t, ConstVec(yp, cb->n), Vec(serial_data(ydot), cb->n), *cb->branch);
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
    const ConstVec yv(serial_data(y), cb->n);
    const Vec out(gout, p.state_events.size());
    if (cb->at_kept(t, yv.data(), *cb->branch)) {  // the rhs was just evaluated here: exact reuse
      ++cb->shared_calls;
      cb->shared->events(t, yv, *cb->branch, out);
      return 0;
    }
    event_values(p, t, yv, *cb->branch, out);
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
