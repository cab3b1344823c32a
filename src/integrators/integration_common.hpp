// balsim — private helpers shared by the CVODE and RK4 integrators (no SUNDIALS here):
// problem validation, the sorted time-event list, the sample grid, the record/event
// emitter and the measured projection.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "balsim/integrators/ode_system.hpp"
#include "balsim/integrators/recycler.hpp"

namespace balsim::detail {

/// Throws std::invalid_argument if the problem is malformed (null system, y0 size,
/// non-finite or reversed times, negative sample_dt, an event without g).
void validate_problem(const Problem& p);
/// A run's SharedEvaluation (Problem::shared_evaluation) must be the rhs and g_all bit for bit:
/// checked once at (t0, y0) on mode0, as validate_problem checks g_all (std::invalid_argument).
/// `scratch`: the caller's buffer (grown once, so that a reused stepper allocates nothing).
void validate_shared_evaluation(const Problem& p, SharedEvaluation& s, std::vector<double>& scratch);

/// The absolute tolerances of a run: `uniform` when one number serves every component (no
/// groups, or groups that are all equal: then exactly that value), else one per component in
/// `per_component` from Problem::state_groups (std::invalid_argument if the problem has none).
struct AbsTolerance {
  double uniform = 0.0;
  std::vector<double> per_component;  ///< empty → uniform
};
void absolute_tolerance(const Problem& p, double atol, const std::optional<AbsTolGroups>& groups,
                        AbsTolerance& out);
/// InputError (key `<prefix>.atol.<group>`) unless every group's atol is finite and >= 0.
void validate_atol_groups(const std::optional<AbsTolGroups>& groups, const char* prefix);

/// Time events with t0 <= t <= t_end, stably sorted by time (input order kept for ties).
std::vector<const TimeEvent*> sorted_time_events(const Problem& p);
/// The same into `out` (its storage reused).
void sorted_time_events(const Problem& p, std::vector<const TimeEvent*>& out);

/// Two times closer than this are the same instant (a few ulps of the larger one).
double same_time_tolerance(double a, double b) noexcept;

/// The output grid t0 + k·dt, k = 1 … k_max, with k_max·dt <= t_end − t0 up to a
/// relative 1e-9 of dt (so 0.1·100 lands on 10); a grid time beyond t_end by such a
/// rounding excess is clamped to t_end. dt <= 0 → empty grid.
class SampleGrid {
 public:
  SampleGrid(double t0, double t_end, double dt);
  bool done() const noexcept { return k_ > k_max_; }
  double next() const noexcept;  ///< time of the next sample (requires !done())
  void advance() noexcept { ++k_; }
  long count() const noexcept { return k_max_; }

 private:
  double t0_, t_end_, dt_;
  long k_ = 1, k_max_ = 0;
};

/// Sends records to the (possibly empty) recorder and collects the EventHits. Remembers the
/// latest time sent and its state, so that a run that fails inside a step can end on the
/// latest state it recorded.
class Emitter {
 public:
  Emitter(const Recorder& rec, std::vector<EventHit>& hits) : rec_(rec), hits_(hits) {}
  /// The same on storage kept between runs (IntegratorSession): `spare_hits` recycles the
  /// EventHits (their names and states), `last_y` is the latest state's buffer.
  Emitter(const Recorder& rec, std::vector<EventHit>& hits, Recycler<EventHit>& spare_hits,
          std::vector<double>& last_y)
      : rec_(rec), hits_(hits), spare_(&spare_hits), last_y_(&last_y) {}
  void record(RecordKind kind, double t, ConstVec y, int mode, const SuppliedTerms* held = nullptr);
  void event(const std::string& name, double t, ConstVec y, int mode);
  /// Time of the latest record or event sent (−∞ before the first).
  double last_t() const noexcept { return last_t_; }
  const std::vector<double>& last_y() const noexcept { return *last_y_; }
  int last_mode() const noexcept { return last_mode_; }

 private:
  void remember(double t, ConstVec y, int mode);
  const Recorder& rec_;
  std::vector<EventHit>& hits_;
  Recycler<EventHit>* spare_ = nullptr;
  double last_t_ = -std::numeric_limits<double>::infinity();
  std::vector<double> own_last_y_;
  std::vector<double>* last_y_ = &own_last_y_;
  int last_mode_ = 0;
};

/// Applies sys.project to y and returns the Euclidean norm of the correction;
/// `scratch` (size of y) receives the state before projection.
double project_measured(const OdeSystem& sys, Vec y, Vec scratch);

/// Does the event's sign change g_lo → g_hi count as a crossing in its direction?
/// Rising: g_lo < 0 and g_hi >= 0; Falling: g_lo > 0 and g_hi <= 0; Either: one of them.
/// g_lo == 0 never starts a crossing (an event whose g is identically 0 never fires).
bool crosses(Direction d, double g_lo, double g_hi) noexcept;

/// "largest weighted local errors: NAME e·w = … (e = …), …" for the (up to) three components
/// with the largest |e_i·w_i| (the solver's estimated local error times its error weight
/// 1/(rtol·|y_i| + atol); > 1 fails the error test), named from Problem::state_names.
std::string largest_weighted_errors(const Problem& p, ConstVec local_error, ConstVec weight);

}  // namespace balsim::detail
