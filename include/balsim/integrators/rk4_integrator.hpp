// balsim — classic fixed-step fourth-order Runge–Kutta over a balsim::Problem.
// Step = dt_burn while Problem::burning(t at the start of the step), else dt_coast.
// With alignment, steps are shortened to end exactly on every TimeEvent and the rhs is
// evaluated one-sided (Branch::t = segment midpoint); without, steps straddle them.
// State events are located inside the step that brackets them by secant/bisection on
// the RK4 step length itself (the located state is the RK4 solution at that time).
#pragma once

#include "balsim/integrators/ode_system.hpp"
#include "balsim/integrators/settings.hpp"

namespace balsim {

IntegrationResult integrate_rk4(const Problem& p, const Rk4Settings& s, const Recorder& rec);

/// One classic RK4 step of length h from (t, y) on the given branch; returns y(t+h).
/// Exposed for tests and for the legacy loop's comparison.
void rk4_step(const OdeSystem& sys, double t, double h, ConstVec y, Vec y_out,
              const Branch& branch, long* rhs_evals = nullptr);

}  // namespace balsim
