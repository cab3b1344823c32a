// balsim — fixed-step classic RK4. Behaviour (see also rk4_integrator.hpp):
//  * Step length dt_burn if Problem::burning(t_start) else dt_coast; the last step is
//    shortened to end on t_end. A step that would end within 1e-6·dt of its target
//    (t_end or, aligned, the next TimeEvent) is stretched to end exactly there.
//  * align = true: steps end exactly on each TimeEvent and the rhs gets Branch::t = step
//    midpoint (one-sided pieces). align = false: Branch::t = NaN, steps straddle events;
//    a TimeEvent inside a step is recorded with the RK4 state at its time (partial step
//    from the step start) and its handler is applied at the END of that step.
//  * Every output state inside a step — samples, time events, located state events — is
//    the RK4 solution of a partial step of the right length from the step start (not an
//    interpolant), projected like a step end. OdeSystem::project runs after every step.
//  * State events: a sign change of g between step ends in the event's direction is
//    located by Illinois regula falsi (bisection after 30 iterations) on
//    τ ↦ g(rk4_step(t_n, τ)) until the bracket is ≤ 1e-12 s; the reported time is the
//    bracket end on the crossed side. If none of the events found in a step has a handler
//    or is terminal, they are recorded and the step is kept (the step grid is unchanged).
//    Otherwise the step is cut at the earliest such event: everything up to it is emitted,
//    pending time-event handlers then state-event handlers run, the state is projected and
//    stepping restarts from there (stats.restarts). Terminal events end the run after
//    their handler. Ties at one time are emitted sample, state event, time event.
#include "balsim/integrators/rk4_integrator.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "balsim/error.hpp"
#include "integration_common.hpp"
#include "rk4_driver.hpp"

namespace balsim {

void rk4_step(const OdeSystem& sys, double t, double h, ConstVec y, Vec y_out,
              const Branch& branch, long* rhs_evals) {
  const std::size_t n = y.size();
  constexpr std::size_t kStack = 32;  // covers the 6-DOF state without heap allocation
  std::array<double, 5 * kStack> stack_buf;
  std::vector<double> heap_buf;
  double* w = stack_buf.data();
  if (n > kStack) {
    heap_buf.resize(5 * n);
    w = heap_buf.data();
  }
  const Vec k1(w, n), k2(w + n, n), k3(w + 2 * n, n), k4(w + 3 * n, n), tmp(w + 4 * n, n);
  const double h2 = 0.5 * h;
  sys.rhs(t, y, k1, branch);
  for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + h2 * k1[i];
  sys.rhs(t + h2, tmp, k2, branch);
  for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + h2 * k2[i];
  sys.rhs(t + h2, tmp, k3, branch);
  for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + h * k3[i];
  sys.rhs(t + h, tmp, k4, branch);
  const double h6 = h / 6.0;
  // y_out may alias y: each component is read before it is written.
  for (std::size_t i = 0; i < n; ++i)
    y_out[i] = y[i] + h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  if (rhs_evals != nullptr) *rhs_evals += 4;
}

IntegrationResult integrate_rk4(const Problem& p, const Rk4Settings& s, const Recorder& rec) {
  detail::validate_problem(p);
  if (!(s.dt_burn > 0.0) || !std::isfinite(s.dt_burn))
    throw InputError("rk4.dt_burn", "must be a finite step > 0");
  if (!(s.dt_coast > 0.0) || !std::isfinite(s.dt_coast))
    throw InputError("rk4.dt_coast", "must be a finite step > 0");
  detail::Rk4Driver d(p, s, rec);
  return d.run();
}

}  // namespace balsim
