// balsim — the one ODE-system interface every integrator (CVODE, RK4, legacy) serves.
//
// A problem is y' = f(t, y; branch) on [t0, t_end] with
//   * known-time discontinuities (`TimeEvent`): ignition, burnout, thrust-table
//     breakpoints. Integrators that honour them stop exactly there and restart
//     (CVODE: CVodeSetStopTime + CVodeReInit; RK4 with alignment: shortened steps).
//   * state events (`StateEvent`): named, directional zero crossings g(t, y) = 0
//     (rail clearance, apogee, termination altitude), located by root finding, each
//     with a handler that maps the state (and discrete mode) before to after.
//
// `Branch` makes one-sided evaluation exact: between two consecutive discontinuity
// times every time-tabulated input is one smooth piece; the integrator passes the
// midpoint of the current segment as `Branch::t` so that an evaluation at the segment's
// end uses that segment's piece (the left limit), never the next one. `Branch::mode` is
// the discrete mode (e.g. "on the launcher") that only event handlers change.
// With Branch::t = NaN the function is evaluated at t itself (straddling steps).
#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "balsim/integrators/settings.hpp"

namespace balsim {

using ConstVec = std::span<const double>;
using Vec = std::span<double>;

struct Branch {
  double t = std::numeric_limits<double>::quiet_NaN();  ///< selects piecewise branches; NaN → t
  int mode = 0;                                          ///< discrete mode set by event handlers
  double select(double t_eval) const noexcept { return std::isnan(t) ? t_eval : t; }
};

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual std::size_t size() const = 0;
  /// ydot = f(t, y; branch). Must be a pure function: no hidden state, may throw.
  virtual void rhs(double t, ConstVec y, Vec ydot, const Branch& branch) const = 0;
  /// Projection back onto the constraint manifold (e.g. normalise the attitude
  /// quaternion). Called by integrators after accepted steps / at restarts, never inside rhs.
  virtual void project(Vec /*y*/) const {}
};

enum class Direction : int { Rising = 1, Falling = -1, Either = 0 };

/// Maps the state (and discrete mode) just before an event to the state just after.
using EventHandler = std::function<void(double t, Vec y, int& mode)>;

struct StateEvent {
  std::string name;
  Direction direction = Direction::Either;     ///< Rising: g goes from < 0 to ≥ 0
  /// g(t, y; branch): evaluated on the same branch as the rhs (one-sided at discontinuities).
  std::function<double(double t, ConstVec y, const Branch& branch)> g;
  bool terminal = false;                       ///< stop the integration when it fires
  EventHandler handler;                        ///< optional
  /// A kink of the rhs (a slope jump, e.g. a Mach-table breakpoint): the step ends at the
  /// crossing and the method restarts there, although no handler changes anything, so that
  /// steps integrate smooth pieces (docs/integrators.md, "Mach-table kinks"). With an empty
  /// name the crossing records nothing (a silent breakpoint, as TimeEvent's).
  bool restart = false;
};

struct TimeEvent {
  double t = 0.0;
  std::string name;          ///< empty → a silent breakpoint (no row in the output)
  bool terminal = false;
  EventHandler handler;      ///< optional
};

/// One thing the integrator reports to the recorder.
enum class RecordKind { Initial, Sample, Event, Final };

struct SuppliedTerms;  // balsim/dynamics/six_dof.hpp

struct Record {
  RecordKind kind;
  double t;
  ConstVec y;
  int mode;
  const std::string* event_name;  ///< non-null for RecordKind::Event
  /// Non-null: terms the integrator holds at this point, which the row is evaluated with (the
  /// legacy loop under the listing's multi-motor switch: OUTPU prints the block's mass
  /// properties, which carry FSMOT from pass to pass). Null: the row is evaluated at (t, y).
  const SuppliedTerms* held = nullptr;
};

using Recorder = std::function<void(const Record&)>;

/// Bounds on the work of one run (0: no bound), against a run that diverges (a damping
/// coefficient of the wrong sign spins the vehicle up: the step shrinks without end, and event
/// rows such as max_mach pile up). Reaching one ends the run as a failure (Status::SolverFailure)
/// on the last good state, everything recorded so far kept, with a message that starts with
/// kRunLimitMessage. The CLI's defaults: balsim/io/run_limits.hpp.
struct RunBudget {
  long max_steps = 0;          ///< steps of the whole run (adaptive and fixed-step steppers)
  std::size_t max_events = 0;  ///< state and time events recorded (each is one trajectory row)
  double max_wall_s = 0.0;     ///< wall-clock seconds of the run
};
inline constexpr const char* kRunLimitMessage = "run limit: ";

/// Optional, per run: the rhs and the state events at one point from one evaluation. ARKODE's
/// ERKStep evaluates f(t_{n+1}, y_{n+1}) at each step's end (the next step's first stage, the
/// Hermite interpolant's end slope) and then the root functions at that same point; an object
/// of this kind computes the rhs and keeps the evaluation, so that the event values there need
/// no second one (docs/integrators.md, "One evaluation at the step end"). Stateful: the
/// integrator gets one per run (Problem::shared_evaluation) and decides, by bitwise equality
/// of (t, y, branch) with the last successful rhs(), when events() may stand in for g_all.
class SharedEvaluation {
 public:
  virtual ~SharedEvaluation() = default;
  /// ydot = system->rhs(t, y, ydot, branch) bit for bit, with the same exceptions; keeps the
  /// evaluation (valid only when it returns).
  virtual void rhs(double t, ConstVec y, Vec ydot, const Branch& branch) = 0;
  /// out = event_values(t, y, branch) bit for bit, where (t, y, branch) are bitwise those of the
  /// last rhs() that returned.
  virtual void events(double t, ConstVec y, const Branch& branch, Vec out) const = 0;
};

struct Problem {
  const OdeSystem* system = nullptr;
  std::vector<double> y0;
  int mode0 = 0;
  double t0 = 0.0;
  double t_end = 0.0;                   ///< final time (time limit); reaching it is not an error
  std::vector<TimeEvent> time_events;   ///< any order; integrators sort them
  std::vector<StateEvent> state_events;
  /// Optional: every state event's g at one (t, y; branch) in one call, out[i] =
  /// state_events[i].g(t, y, branch) bit for bit (out.size() == state_events.size()). For events
  /// that share costly work — balsim's flight events share one 6-DOF flight-point evaluation —
  /// so that integrators, which always need all of them at once, do that work once. Integrators
  /// call `event_values`; `validate_problem` checks the identity at (t0, y0).
  std::function<void(double t, ConstVec y, const Branch& branch, Vec out)> g_all;
  /// Optional: puts the SharedEvaluation of one run in `slot` (ERKStep uses it unless
  /// ErkSettings::share_step_end is false; the other integrators do not). A slot that already
  /// holds one of the problem's own kind (a stepper kept between runs by an IntegratorSession)
  /// is re-pointed instead of replaced, so that a kept stepper's runs allocate nothing; each
  /// stepper has its own slot, so runs of one Problem on several threads share no state.
  std::function<void(std::unique_ptr<SharedEvaluation>& slot)> shared_evaluation;
  double sample_dt = 0.0;               ///< output grid t0 + k·sample_dt (0 → no samples)
  /// For fixed-step methods: is any motor burning on the step that starts at t
  /// (picks dt_burn vs dt_coast). Empty → always the coast step.
  std::function<bool(double t)> burning;
  /// Optional names of the state components (failure messages name the components with the
  /// largest weighted local errors); empty → y[i].
  std::vector<std::string> state_names;
  /// Optional physical group of each state component (size y0.size()), for per-group absolute
  /// tolerances (CvodeSettings::atol_groups); empty → only a uniform atol can be used.
  std::vector<StateGroup> state_groups;
  RunBudget budget;  ///< limits on the run's work (none by default)
};

/// All state-event values at (t, y; branch): Problem::g_all if set, else each g in turn.
inline void event_values(const Problem& p, double t, ConstVec y, const Branch& branch, Vec out) {
  if (p.g_all) {
    p.g_all(t, y, branch, out);
    return;
  }
  for (std::size_t i = 0; i < p.state_events.size(); ++i) out[i] = p.state_events[i].g(t, y, branch);
}

struct SolverStats {
  long steps = 0;
  long rhs_evals = 0;
  long error_test_failures = 0;
  long nonlinear_iterations = 0;
  long nonlinear_convergence_failures = 0;
  long root_evals = 0;    ///< evaluations of the state events at one (t, y) (CVODE's nge)
  /// Of root_evals: those served by the rhs evaluation at the same point (SharedEvaluation)
  long shared_root_evals = 0;
  long restarts = 0;      ///< stops at discontinuities / events followed by re-initialisation
  double wall_time_s = 0.0;
  double max_projection = 0.0;  ///< largest correction applied by OdeSystem::project
};

enum class Status { Ok, TerminalEvent, SolverFailure };

struct EventHit {
  std::string name;
  double t;
  std::vector<double> y;
};

struct IntegrationResult {
  Status status = Status::Ok;
  std::string message;           ///< failure reason, or the terminal event's name
  double t_final = 0.0;
  std::vector<double> y_final;
  int mode_final = 0;
  std::vector<EventHit> events;  ///< in time order
  SolverStats stats;
};

}  // namespace balsim
