// balsim — a reusable integrator session: many runs in turn on one set of integrator objects.
//
// integrate() creates its SUNDIALS context, vectors and solver memory for every run. A session
// keeps the stepper of its last run (the CVODE or ARKODE memory and vectors, RK4's buffers) and
// the event driver's buffers; the next run with the same settings on a problem of the same size
// and event count re-initialises them (CVodeReInit / ERKStepReInit) instead of creating any.
// Results are bit-identical to integrate()'s (tests/test_integrator_session.cpp). Not
// thread-safe: one session per thread (studies::FlightEngine owns one).
#pragma once

#include <memory>

#include "balsim/integrators/integrator.hpp"

namespace balsim {

class IntegratorSession {
 public:
  IntegratorSession();
  ~IntegratorSession();
  IntegratorSession(IntegratorSession&&) noexcept;
  IntegratorSession& operator=(IntegratorSession&&) noexcept;

  /// As balsim::integrate(p, s, rec), on the session's objects.
  IntegrationResult integrate(const Problem& p, const IntegratorSettings& s, const Recorder& rec);
  /// The same into `out`, reusing its storage (message, y_final, the event hits): a run like
  /// the one before — same settings, problem size, event count, no more events recorded —
  /// allocates nothing in the session, the driver or the stepper (tests/test_flight_allocations.cpp).
  void integrate(const Problem& p, const IntegratorSettings& s, const Recorder& rec, IntegrationResult& out);
  /// Steppers created so far (1 after any number of runs with unchanged settings).
  long steppers_created() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace balsim
