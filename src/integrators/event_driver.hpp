// balsim — private: THE event driver. Every integrator over a balsim::Problem (CVODE, ARKODE
// ERK, RK4) is a Stepper (stepper.hpp) run by this one loop; docs/integrators.md describes
// the rules, which are the same for every stepper:
//  * Segments: the run is cut at every TimeEvent time; in a segment [ta, tb] the rhs sees
//    Branch{t = (ta+tb)/2, mode} and the stepper never steps past tb (its stop time), so an
//    evaluation at tb uses the left piece. (Unaligned RK4 does not honour stop times: its
//    steps straddle the time events, whose handlers then act at the end of that step.)
//  * After each step [t_a, t_b]: state events are found — by the stepper (CVODE/ARKODE
//    rootfinding, directions honoured) or bracketed here between the step ends (a sign change
//    of g in the event's direction, located on the stepper's dense output to 1e-12 s). The
//    step is cut at the earliest event that acts (has a handler), is terminal or is a kink
//    (StateEvent::restart: the method restarts there, nothing else happens).
//  * Everything in (t_a, t_cut] is recorded in time order, ties as sample, state event, time
//    event, each with the state before any handler (samples come from dense output, never
//    from extra steps). Then the time events' handlers run, then the state events', in
//    input order. A terminal event ends the run there.
//  * A state changed by a handler is projected (OdeSystem::project) and the stepper restarts
//    there; multistep steppers also restart at every discontinuity, every stepper at a kink.
//    Events with an empty name record nothing.
//  * Events that start at zero: a g that is exactly 0 at a (re)start (or stays exactly 0 over
//    steps since then) and is strictly on its direction's side after the next step fires at
//    the time it was last 0: its handler runs there, the step is discarded, the integration
//    restarts from that state. A g that is identically 0 never fires; an event never fires
//    twice at one time.
//  * Re-arming after a state jump: an event that fired where a handler then changed the state
//    (not only the mode) has g at the restart at the root's round-off, on either side. For the
//    first step after that restart the side the state moved to is read from g at
//    ta + min(h/2, 1e-9 s·max(1, |t|)) on dense output; if the step end is strictly on the other
//    side, in the event's direction, the root between the two is located by the driver's
//    bracketing (intermediate values on the continuous dense output) even when the step ends
//    show no sign change (a step spanning the whole next arc). The argument: event_driver.cpp,
//    Driver::recross.
//  * A solver failure ends the run with Status::SolverFailure, the last good state and
//    everything recorded up to it. A model error in flight ends the run the same way, on the
//    latest state reached, with a step_left_model_range() message (status model_range), for
//    every stepper: an OutOfModelRange that reaches the driver (from a fixed step, from the
//    event functions), or an adaptive step that met one and could not get past it (the run's
//    ModelRangeGuard, model_range_guard.hpp); other exceptions from rhs/g propagate.
#pragma once

#include <cstddef>
#include <vector>

#include "balsim/integrators/ode_system.hpp"
#include "balsim/integrators/recycler.hpp"
#include "stepper.hpp"

namespace balsim::detail {

/// The driver's work buffers, kept between runs by IntegratorSession so that a run of the same
/// size reuses their storage (a run starts from the same values either way: each buffer is
/// re-filled at the start).
struct DriverWorkspace {
  struct Item {
    double t;
    int order;  ///< ties: 0 sample, 1 state event, 2 time event
    std::size_t index;
  };
  struct Crossing {
    std::size_t i;
    double t;
  };
  std::vector<double> y_good, g_lo, g_hi;
  std::vector<double> fired_t;  ///< time each event last fired (NaN: never)
  std::vector<double> y_ev, tau;
  std::vector<char> zero;       ///< g exactly 0 since the last (re)start
  std::vector<char> rearm;      ///< fired at the (re)start, whose state a handler changed
  std::vector<int> roots;
  std::vector<Crossing> crossings;
  std::vector<Item> items;
  std::vector<std::size_t> pending_time, zero_fire;
  std::vector<const TimeEvent*> time_events;
  std::vector<double> y0;          ///< the run's initial state (after the time events at t0)
  std::vector<double> last_y;      ///< the Emitter's latest state
  Recycler<EventHit> spare_hits;   ///< the result's EventHits of the run before
};

/// Validates p, binds and runs the stepper over p, sending records to rec; `ws` (optional)
/// lends its buffers to the run.
IntegrationResult drive(const Problem& p, Stepper& stepper, const Recorder& rec, DriverWorkspace* ws = nullptr);
/// The same into `out`, whose storage (message, y_final, the EventHits through ws's spares) is
/// reused: with a workspace, a run like the one before allocates nothing here.
void drive(const Problem& p, Stepper& stepper, const Recorder& rec, DriverWorkspace* ws, IntegrationResult& out);

}  // namespace balsim::detail
