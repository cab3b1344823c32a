// balsim — the one event driver over a Stepper (rules in event_driver.hpp and
// docs/integrators.md).
#include "event_driver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "balsim/error.hpp"
#include "integration_common.hpp"

namespace balsim::detail {

void Stepper::project(Vec y) {
  scratch_.resize(y.size());
  stats_->max_projection =
      std::max(stats_->max_projection, project_measured(*problem_->system, y, scratch_));
}

namespace {

constexpr double kEventTimeTol = 1e-12;  ///< bracket width for driver-located events [s]
constexpr int kIllinoisIterations = 30;  ///< then plain bisection (guaranteed to finish)
constexpr int kMaxLocateIterations = 200;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Two reports of one event closer than this in time are the same report.
double duplicate_window(double t) noexcept { return 1e-12 * std::max(1.0, std::abs(t)); }

/// Is g strictly on the side that the direction leads to (the zero-start rule)?
bool strictly_beyond(Direction d, double g) noexcept {
  switch (d) {
    case Direction::Rising: return g > 0.0;
    case Direction::Falling: return g < 0.0;
    case Direction::Either: return g != 0.0;
  }
  return false;
}

/// What the run functions return once the result is complete (in Driver::res_).
struct Finished {};

class Driver {
 public:
  Driver(const Problem& p, Stepper& st, const Recorder& rec, DriverWorkspace* ws, IntegrationResult& out)
      : p_(p), st_(st), n_(p.y0.size()), m_(p.state_events.size()), res_(out),
        out_(rec, res_.events, buf_.spare_hits, buf_.last_y), grid_(p.t0, p.t_end, p.sample_dt), ws_(ws) {
    lend();  // the workspace's storage (if any), then every buffer filled as for a fresh run
    // The result starts as a fresh one, on the storage `out` brings (message, y_final, hits).
    res_.status = Status::Ok;
    res_.message.clear();
    res_.t_final = 0.0;
    res_.y_final.clear();
    res_.mode_final = 0;
    buf_.spare_hits.recycle(res_.events);
    if (ws_ != nullptr)  // storage kept between runs (IntegratorSession): room made once
      buf_.spare_hits.top_up(res_.events, kPreparedEvents, [this](EventHit& h) {
        h.name.reserve(kEventNameRoom);
        h.y.reserve(n_);
      });
    res_.stats = SolverStats{};
    sorted_time_events(p, buf_.time_events);
    buf_.y_good.assign(n_, 0.0);
    buf_.g_lo.assign(m_, 0.0);
    buf_.g_hi.assign(m_, 0.0);
    buf_.zero.assign(m_, 0);
    buf_.rearm.assign(m_, 0);
    buf_.fired_t.assign(m_, kNaN);
    buf_.roots.assign(m_, 0);
    buf_.y_ev.assign(n_ * m_, 0.0);
    buf_.tau.assign(m_, 0.0);
    buf_.crossings.clear();
    buf_.items.clear();
    buf_.pending_time.clear();
    buf_.zero_fire.clear();
    // Their most per step (samples aside): each state event once, each time event once — so
    // that a run on a workspace does not grow them step by step (no allocation mid-run).
    buf_.crossings.reserve(m_);
    buf_.zero_fire.reserve(m_);
    reserve_with_headroom(buf_.pending_time, buf_.time_events.size());
    reserve_with_headroom(buf_.items, m_ + buf_.time_events.size());
    branch_.mode = p.mode0;
    st_.bind(p, branch_, res_.stats, guard_);
  }
  ~Driver() { lend(); }  // swaps the buffers back
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;
  Finished run();

 private:
  enum class Next { Continue, SegmentEnd, Terminal, Done };
  using Item = DriverWorkspace::Item;
  using Crossing = DriverWorkspace::Crossing;
  /// Exchanges every buffer with the workspace's (no-op without one): called at construction
  /// and destruction, so the workspace gets its (grown) storage back.
  void lend() {
    if (ws_) std::swap(buf_, *ws_);
  }

  Next after_step(const StepResult& r, bool null_step);
  Next fire_at_step_start(const std::vector<std::size_t>& fire, bool& discarded);
  void locate(std::size_t i, double t_a, double a, double g_a, double h, double g_b);
  void rearm_after_jump(std::size_t i, ConstVec y_before);
  void recross(std::size_t i, double t_a, double h);
  void restart();
  void eval_g(double t, ConstVec y, std::vector<double>& g) {
    event_values(p_, t, y, branch_, g);
    ++res_.stats.root_evals;
  }
  void set_zero_flags(const std::vector<double>& g) {
    for (std::size_t i = 0; i < m_; ++i) buf_.zero[i] = g[i] == 0.0 && !fired_near(i, t_);
  }
  bool fired_near(std::size_t i, double t) const {
    return std::abs(t - buf_.fired_t[i]) <= duplicate_window(t);
  }
  void project(Vec y) { st_.project(y); }
  void save_good() {
    t_good_ = t_;
    const ConstVec y = st_.y();
    std::copy(y.begin(), y.end(), buf_.y_good.begin());
  }
  void act(const EventHandler& h, bool terminal, const std::string& name, bool& handled, bool& term) {
    if (h) {
      h(t_, st_.y(), branch_.mode);
      handled = true;
    }
    if (terminal && !term) {
      term = true;
      terminal_name_ = name;
    }
  }
  Vec event_state(std::size_t i) { return Vec(buf_.y_ev.data() + i * n_, n_); }
  Finished finish(Status s, std::string message, ConstVec y);
  /// The one ending of a run whose step from t_step left a model's range, for every stepper:
  /// status SolverFailure with a step_left_model_range() message (status model_range in a
  /// flight), on the state (t_, y).
  Finished left_model_range(double t_step, const std::string& why, ConstVec y) {
    return finish(Status::SolverFailure, step_left_model_range(st_.name(), t_step, why), y);
  }
  Finished run_steps(std::vector<double>& y0);
  /// Which bound of p_.budget the run has reached after its latest step ("" if none).
  std::string over_budget();

  const Problem& p_;
  Stepper& st_;
  std::size_t n_, m_;
  /// The run's buffers (time events sorted; values at the step's ends; per-event state). Owned
  /// here, or a DriverWorkspace's storage lent for the run (lend()).
  DriverWorkspace buf_;
  IntegrationResult& res_;  ///< the caller's result, filled in place
  Emitter out_;
  std::size_t ti_ = 0;  ///< first time event not yet processed
  SampleGrid grid_;
  Branch branch_;
  double t_ = 0.0, t_good_ = 0.0, seg_end_ = 0.0;
  bool zero_check_pending_ = false;  ///< finds_roots(): evaluate g at the restart before stepping
  bool stop_set_ = false;
  long steps_since_output_ = 0;
  long steps_total_ = 0;  ///< steps of the whole run (RunBudget::max_steps)
  std::string terminal_name_;
  ModelRangeGuard guard_;  ///< this run's recoverable model errors (lent to the stepper)
  DriverWorkspace* ws_ = nullptr;
  std::chrono::steady_clock::time_point wall0_ = std::chrono::steady_clock::now();
};

/// Locates event i inside (a0, h] of the step from t_a (g = g_a at t_a + a0, g_b at the step end
/// t_a + h, on the crossed side) by Illinois regula falsi on the stepper's dense output
/// (bisection after 30 iterations) until the bracket is ≤ 1e-12 s; the reported time is the
/// bracket end on the crossed side. No early exit on g == 0: g may be 0 on a whole interval (a
/// step function); the bracket is shrunk regardless, so the first zero is found.
void Driver::locate(std::size_t i, double t_a, double a0, double g_a, double h, double g_b) {
  const StateEvent& ev = p_.state_events[i];
  const auto crossed = [g_a](double f) { return g_a < 0.0 ? f >= 0.0 : f <= 0.0; };
  const Vec yb = event_state(i);  // state at the crossed end b of the bracket
  const ConstVec y_end = st_.y();
  std::copy(y_end.begin(), y_end.end(), yb.begin());
  double a = a0, fa = g_a, b = h, fb = g_b;
  int side = 0;  // which end moved last: -1 = b, +1 = a (Illinois bookkeeping)
  for (int it = 0; it < kMaxLocateIterations && b - a > kEventTimeTol; ++it) {
    double c = it < kIllinoisIterations ? b - fb * (b - a) / (fb - fa) : 0.5 * (a + b);
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    const ConstVec yc = st_.dense(t_a + c, c);
    const double fc = ev.g(t_a + c, yc, branch_);
    ++res_.stats.root_evals;
    if (crossed(fc)) {
      b = c;
      fb = fc;
      std::copy(yc.begin(), yc.end(), yb.begin());
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == +1) fb *= 0.5;
      side = +1;
    }
  }
  buf_.tau[i] = b;
}

/// The re-arming rule's probe time after a restart at t [s]: far beyond a located root's
/// round-off (≤ 1e-12 s for the driver, ≈ 100·ε·t for CVODE/ARKODE), below the 1e-9 s
/// event-time accuracy, and relative at large t as a time's own resolution is.
double rearm_probe(double t) noexcept { return 1e-9 * std::max(1.0, std::abs(t)); }

/// Event i fired at the restart (y_before: the state it was recorded with) and a handler ran:
/// if the state jumped, its g there is the located root's round-off, on the side just crossed
/// — it is re-armed, and the first step's end is checked by recross().
void Driver::rearm_after_jump(std::size_t i, ConstVec y_before) {
  const ConstVec y = st_.y();
  if (!std::equal(y.begin(), y.end(), y_before.begin())) buf_.rearm[i] = 1;
}

/// The re-arming rule for the first step [t_a, t_a + h] after a restart at a root of event i
/// whose handler moved the state. g(t_a) is that root's round-off (say −4e-13 m, a bouncing
/// ball just below the ground), so its sign is not the side the state moves to. The side is
/// read from g at the probe time t_a + τ, τ = min(h/2, rearm_probe(t_a)) (dense output): if g
/// is strictly on one side there and strictly on the other, in the event's direction, at the
/// step end, g∘(dense output) is continuous, so it has a root in (τ, h] (intermediate values):
/// it is located by the same bracketing as every driver-located event, whether or not the step
/// ends show a sign change (a stepper's root finder sees only the round-off start and the end:
/// a step of ERK over a whole exactly integrated arc ends on the crossed side again). If g at
/// the probe is on the step end's side (or 0), the state moved that way and, under the
/// one-sign-change-per-step assumption of every step-end root test, did not come back.
void Driver::recross(std::size_t i, double t_a, double h) {
  const StateEvent& ev = p_.state_events[i];
  const double gb = buf_.g_hi[i];
  if (!strictly_beyond(ev.direction, gb)) return;
  const double tau = std::min(0.5 * h, rearm_probe(t_a));
  const double gp = ev.g(t_a + tau, st_.dense(t_a + tau, tau), branch_);
  ++res_.stats.root_evals;
  if (!(gb > 0.0 ? gp < 0.0 : gp > 0.0)) return;
  locate(i, t_a, tau, gp, h, gb);
  buf_.crossings.push_back({i, t_a + buf_.tau[i]});
}

/// Re-initialises the stepper at (t_, y()) and re-reads the event functions there: a state jump
/// made by a handler is not a crossing.
void Driver::restart() {
  st_.reinit(t_);
  ++res_.stats.restarts;
  stop_set_ = false;
  if (st_.finds_roots()) {
    zero_check_pending_ = true;  // on the next segment's branch, just before the next step
  } else {
    eval_g(t_, st_.y(), buf_.g_lo);
    set_zero_flags(buf_.g_lo);
  }
}

/// The zero-start rule: events in `fire` were exactly 0 at the step start t_good_ and are now
/// strictly beyond it; they fire at t_good_ with the state there. If one of them acts, the
/// step is discarded and the run restarts (or ends) there.
Driver::Next Driver::fire_at_step_start(const std::vector<std::size_t>& fire, bool& discarded) {
  const auto& ev = p_.state_events;
  const bool acting = std::any_of(fire.begin(), fire.end(),
                                  [&](std::size_t i) { return ev[i].handler || ev[i].terminal; });
  for (std::size_t i : fire) {
    if (!ev[i].name.empty()) out_.event(ev[i].name, t_good_, buf_.y_good, branch_.mode);
    buf_.fired_t[i] = t_good_;
  }
  discarded = acting;
  if (!acting) return Next::Continue;  // recorded; the step itself stands
  t_ = t_good_;
  const Vec y = st_.y();
  std::copy(buf_.y_good.begin(), buf_.y_good.end(), y.begin());
  bool handled = false, terminal = false;
  for (std::size_t i : fire) act(ev[i].handler, ev[i].terminal, ev[i].name, handled, terminal);
  if (terminal) return Next::Terminal;
  for (std::size_t i : fire) rearm_after_jump(i, buf_.y_good);
  project(y);
  save_good();
  restart();
  return Next::Continue;
}

Driver::Next Driver::after_step(const StepResult& r, bool null_step) {
  const auto& sev = p_.state_events;
  const bool honours = st_.honours_stop_times();
  const double t_a = t_;
  double t_b = r.t;
  const bool reached = r.at_stop || t_b >= seg_end_;
  if (reached && honours) t_b = seg_end_;
  const ConstVec yb = st_.y();

  // State events in (t_a, t_b], and the zero-start rule.
  buf_.crossings.clear();
  buf_.zero_fire.clear();
  if (!null_step) {
    const bool any_zero = std::any_of(buf_.zero.begin(), buf_.zero.end(), [](char z) { return z != 0; });
    const bool any_rearm = std::any_of(buf_.rearm.begin(), buf_.rearm.end(), [](char z) { return z != 0; });
    if (!st_.finds_roots() || any_zero || any_rearm) eval_g(t_b, yb, buf_.g_hi);
    for (std::size_t i = 0; i < m_; ++i) {
      if (!buf_.zero[i] || buf_.g_hi[i] == 0.0) continue;
      buf_.zero[i] = 0;
      if (strictly_beyond(sev[i].direction, buf_.g_hi[i])) buf_.zero_fire.push_back(i);
    }
    if (!buf_.zero_fire.empty()) {
      bool discarded = false;
      const Next nx = fire_at_step_start(buf_.zero_fire, discarded);
      if (discarded) return nx;
    }
    if (st_.finds_roots()) {
      if (r.root) {
        st_.root_info(buf_.roots);
        for (std::size_t i = 0; i < m_; ++i)
          if (buf_.roots[i] != 0 && !fired_near(i, t_b)) {
            buf_.crossings.push_back({i, t_b});
            std::copy(yb.begin(), yb.end(), event_state(i).begin());
          }
      }
    } else {
      for (std::size_t i = 0; i < m_; ++i) {
        if (!crosses(sev[i].direction, buf_.g_lo[i], buf_.g_hi[i])) continue;
        locate(i, t_a, 0.0, buf_.g_lo[i], t_b - t_a, buf_.g_hi[i]);
        buf_.crossings.push_back({i, t_a + buf_.tau[i]});
      }
    }
    if (any_rearm)  // the re-arming rule, for the first step after the restart only
      for (std::size_t i = 0; i < m_; ++i) {
        if (!buf_.rearm[i]) continue;
        buf_.rearm[i] = 0;
        if (std::none_of(buf_.crossings.begin(), buf_.crossings.end(), [i](const Crossing& c) { return c.i == i; }))
          recross(i, t_a, t_b - t_a);
      }
  }
  if (r.root) steps_since_output_ = 0;

  // The step ends at the earliest event that acts, terminates or is a kink (restart).
  double t_cut = t_b;
  for (const Crossing& c : buf_.crossings)
    if (sev[c.i].handler || sev[c.i].terminal || sev[c.i].restart) t_cut = std::min(t_cut, c.t);
  const bool time_events_due = !honours || reached;
  const double tol_b = same_time_tolerance(t_b, t_b);
  if (time_events_due)
    for (std::size_t j = ti_; j < buf_.time_events.size() && buf_.time_events[j]->t <= t_b + tol_b; ++j)
      if (buf_.time_events[j]->terminal) {
        t_cut = std::min(t_cut, buf_.time_events[j]->t);
        break;
      }

  // Everything in (t_a, t_cut], in time order (times within a few ulps of the step end count
  // as the step end), each with the state before any handler.
  const double tol_cut = same_time_tolerance(t_cut, t_cut);
  buf_.items.clear();
  for (; !grid_.done() && grid_.next() <= t_cut + tol_cut; grid_.advance()) buf_.items.push_back({grid_.next(), 0, 0});
  for (const Crossing& c : buf_.crossings)
    if (c.t <= t_cut) buf_.items.push_back({c.t, 1, c.i});
  if (time_events_due)
    for (; ti_ < buf_.time_events.size() && buf_.time_events[ti_]->t <= t_cut + tol_cut; ++ti_) buf_.items.push_back({buf_.time_events[ti_]->t, 2, ti_});
  // Stepper-located steps (CVODE, ARKODE) count every time within a few ulps of the step end as
  // the step end (a grid time 14.100000000000001 sorts before the burnout at 14.1); bracketed
  // steps (RK4) sort by the times themselves. Both keep the outputs of the per-integrator
  // loops this driver replaced byte for byte.
  const bool snap = st_.finds_roots();
  const auto key = [&](double t) { return snap && t_b - t <= tol_b ? t_b : t; };
  std::sort(buf_.items.begin(), buf_.items.end(), [&](const Item& a, const Item& b) {
    const double ka = key(a.t), kb = key(b.t);
    return ka != kb ? ka < kb : (a.order != b.order ? a.order < b.order : a.index < b.index);
  });
  buf_.pending_time.clear();
  for (const Item& it : buf_.items) {
    ConstVec ys = yb;
    if (it.order == 1) ys = event_state(it.index);
    else if (snap ? t_b - it.t > tol_b : it.t < t_b - tol_b) ys = st_.dense(it.t, it.t - t_a);
    if (it.order == 0) {
      out_.record(RecordKind::Sample, it.t, ys, branch_.mode);
      steps_since_output_ = 0;
    } else if (it.order == 1) {
      if (!sev[it.index].name.empty()) out_.event(sev[it.index].name, it.t, ys, branch_.mode);
      buf_.fired_t[it.index] = it.t;
    } else {
      if (!buf_.time_events[it.index]->name.empty()) out_.event(buf_.time_events[it.index]->name, it.t, ys, branch_.mode);
      buf_.pending_time.push_back(it.index);
    }
  }

  // The new start: the step end, the acting state event, or a terminal time event inside the step.
  const bool cut = t_cut < t_b;
  if (cut) {
    const Vec y = st_.y();
    auto k = std::find_if(buf_.crossings.begin(), buf_.crossings.end(), [&](const Crossing& c) { return c.t == t_cut; });
    const ConstVec ys = k != buf_.crossings.end() ? ConstVec(event_state(k->i)) : st_.dense(t_cut, t_cut - t_a);
    std::copy(ys.begin(), ys.end(), y.begin());
  }
  t_ = cut ? t_cut : t_b;

  bool handled = false, terminal = false, kink = false;
  for (std::size_t j : buf_.pending_time) act(buf_.time_events[j]->handler, buf_.time_events[j]->terminal, buf_.time_events[j]->name, handled, terminal);
  for (const Item& it : buf_.items)
    if (it.order == 1) {
      act(sev[it.index].handler, sev[it.index].terminal, sev[it.index].name, handled, terminal);
      kink = kink || sev[it.index].restart;
    }
  if (terminal) return Next::Terminal;
  if (handled)
    for (const Item& it : buf_.items)
      if (it.order == 1 && it.t == t_) rearm_after_jump(it.index, event_state(it.index));
  const bool discontinuity = !buf_.pending_time.empty() && st_.restarts_at_discontinuities();
  if (handled || discontinuity) project(st_.y());
  save_good();
  // A kink located by the stepper ends the step on the root itself (not a cut): restart there.
  if ((handled || cut || discontinuity || kink) && t_ < p_.t_end) {
    restart();
  } else if (!st_.finds_roots() && !null_step) {
    std::swap(buf_.g_lo, buf_.g_hi);
  }
  if (reached && !cut) return t_ >= p_.t_end ? Next::Done : Next::SegmentEnd;
  return Next::Continue;
}

Finished Driver::finish(Status s, std::string message, ConstVec y) {
  st_.harvest();
  out_.record(RecordKind::Final, t_, y, branch_.mode);
  res_.status = s;
  res_.message = std::move(message);
  res_.t_final = t_;
  res_.y_final.assign(y.begin(), y.end());
  res_.mode_final = branch_.mode;
  res_.stats.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
  return {};
}

std::string Driver::over_budget() {
  const RunBudget& b = p_.budget;
  ++steps_total_;
  if (b.max_steps > 0 && steps_total_ >= b.max_steps)
    return fmt::format("{} integration steps by t = {:.17g} s (the step budget)", steps_total_, t_);
  if (b.max_events > 0 && res_.events.size() >= b.max_events)
    return fmt::format("{} events recorded by t = {:.17g} s (the event-row limit)", res_.events.size(), t_);
  if (b.max_wall_s > 0.0 && steps_total_ % 256 == 0) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
    if (s >= b.max_wall_s) return fmt::format("{:.1f} s of wall-clock time by t = {:.17g} s (the time budget)", s, t_);
  }
  return {};
}

Finished Driver::run_steps(std::vector<double>& y0) {
  st_.start(t_, y0);
  save_good();
  if (st_.finds_roots()) {
    zero_check_pending_ = true;
  } else {
    eval_g(t_, st_.y(), buf_.g_lo);
    set_zero_flags(buf_.g_lo);
  }
  double seg_start = t_;
  for (;;) {
    seg_end_ = st_.honours_stop_times() && ti_ < buf_.time_events.size() ? buf_.time_events[ti_]->t : p_.t_end;
    branch_.t = 0.5 * (seg_start + seg_end_);
    stop_set_ = false;
    steps_since_output_ = 0;
    for (;;) {
      if (zero_check_pending_) {  // g at the (re)start, on the branch of the coming step
        eval_g(t_, st_.y(), buf_.g_lo);
        set_zero_flags(buf_.g_lo);
        zero_check_pending_ = false;
      }
      StepResult r;
      const bool null_step = seg_end_ - t_ <= same_time_tolerance(t_, seg_end_);
      if (null_step) {  // already there (a restart on the segment end)
        r.t = seg_end_;
        r.at_stop = true;
      } else {
        if (!stop_set_) {
          st_.set_stop_time(seg_end_);
          stop_set_ = true;
        }
        if (st_.max_steps() > 0 && steps_since_output_ >= st_.max_steps()) st_.too_much_work(t_);
        r = st_.step(seg_end_);
        if (guard_.gave_up()) {  // the creep guard: the step is discarded (model_range_guard.hpp)
          t_ = t_good_;
          const Vec y = st_.y();
          std::copy(buf_.y_good.begin(), buf_.y_good.end(), y.begin());
          return left_model_range(t_, guard_.reason(r.failed ? r.message : std::string()), y);
        }
        if (r.failed) {
          t_ = r.t;
          if (r.use_last_good) {
            const Vec y = st_.y();
            std::copy(buf_.y_good.begin(), buf_.y_good.end(), y.begin());
          }
          // A step that met a model error and could not get past it (the solver gave up, or
          // the creep guard did: model_range_guard.hpp) left the model's range.
          if (guard_.in_failed_step()) return left_model_range(t_, guard_.reason(r.message), st_.y());
          return finish(Status::SolverFailure, r.message, st_.y());
        }
        guard_.step_accepted();
        ++steps_since_output_;
      }
      const Next nx = after_step(r, null_step);
      if (nx == Next::Terminal) return finish(Status::TerminalEvent, terminal_name_, st_.y());
      if (nx == Next::Done) return finish(Status::Ok, {}, st_.y());
      if (!null_step)  // the step's records are out: the run may end here on its state
        if (const std::string over = over_budget(); !over.empty())
          return finish(Status::SolverFailure, kRunLimitMessage + over, st_.y());
      if (nx == Next::SegmentEnd) {
        seg_start = t_;
        break;
      }
    }
  }
}

Finished Driver::run() {
  std::vector<double>& y0 = buf_.y0;
  y0.assign(p_.y0.begin(), p_.y0.end());
  t_ = p_.t0;
  // The initial state and the time events at t0: recorded, then handlers, then projection.
  project(y0);
  out_.record(RecordKind::Initial, t_, y0, branch_.mode);
  const std::size_t first = ti_;
  while (ti_ < buf_.time_events.size() && buf_.time_events[ti_]->t <= t_ + same_time_tolerance(t_, buf_.time_events[ti_]->t)) ++ti_;
  bool terminal = false;
  for (std::size_t j = first; j < ti_; ++j)
    if (!buf_.time_events[j]->name.empty()) out_.event(buf_.time_events[j]->name, t_, y0, branch_.mode);
  for (std::size_t j = first; j < ti_; ++j) {
    if (buf_.time_events[j]->handler) buf_.time_events[j]->handler(t_, y0, branch_.mode);
    if (buf_.time_events[j]->terminal && !terminal) {
      terminal = true;
      terminal_name_ = buf_.time_events[j]->name;
    }
  }
  if (terminal) return finish(Status::TerminalEvent, terminal_name_, y0);
  if (ti_ > first) project(y0);
  try {
    return run_steps(y0);
  } catch (const SolverError& e) {
    return finish(Status::SolverFailure, e.what(), st_.y());
  } catch (const OutOfModelRange& e) {
    // A fixed step cannot be retried smaller; an adaptive stepper passes one on when the root
    // function (the event functions) met it. The run ends on the latest state it reached — the
    // last step's end, or a partial step recorded inside the failing step — keeping every row
    // and counter computed so far (status model_range).
    const double t_step = t_good_;
    t_ = t_good_;
    std::vector<double> y = buf_.y_good;
    if (out_.last_t() > t_good_) {
      t_ = out_.last_t();
      y = out_.last_y();
      branch_.mode = out_.last_mode();
    }
    return left_model_range(t_step, e.what(), y);
  }
}

}  // namespace

IntegrationResult drive(const Problem& p, Stepper& stepper, const Recorder& rec, DriverWorkspace* ws) {
  IntegrationResult r;
  drive(p, stepper, rec, ws, r);
  return r;
}

void drive(const Problem& p, Stepper& stepper, const Recorder& rec, DriverWorkspace* ws, IntegrationResult& out) {
  validate_problem(p);
  Driver d(p, stepper, rec, ws, out);
  d.run();
}

}  // namespace balsim::detail
