#include "rk4_driver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "balsim/error.hpp"
#include "balsim/integrators/rk4_integrator.hpp"

namespace balsim::detail {

namespace {
constexpr double kEventTimeTol = 1e-12;  ///< bracket width for state-event location [s]
constexpr int kIllinoisIterations = 30;  ///< then plain bisection (guaranteed to finish)
constexpr int kMaxLocateIterations = 200;
}  // namespace

Rk4Driver::Rk4Driver(const Problem& p, const Rk4Settings& s, const Recorder& rec)
    : p_(p), s_(s), sys_(*p.system), n_(p.y0.size()), out_(rec, res_.events),
      tev_(sorted_time_events(p)), grid_(p.t0, p.t_end, p.sample_dt), t_(p.t0), y_(p.y0),
      y_new_(n_), y_part_(n_), scratch_(n_), y_ev_(n_ * p.state_events.size()),
      tau_(p.state_events.size()), g_lo_(p.state_events.size()), g_hi_(p.state_events.size()) {
  branch_.mode = p.mode0;
}

void Rk4Driver::project(Vec y) {
  res_.stats.max_projection =
      std::max(res_.stats.max_projection, project_measured(sys_, y, scratch_));
}

void Rk4Driver::partial(double tau, Vec out) {
  rk4_step(sys_, t_, tau, y_, out, branch_, &res_.stats.rhs_evals);
  project(out);
}

void Rk4Driver::eval_g(double t, ConstVec y, std::vector<double>& g) {
  event_values(p_, t, y, branch_, g);
  ++res_.stats.root_evals;
}

void Rk4Driver::locate(std::size_t i, double h, double g_lo, double g_hi) {
  const StateEvent& ev = p_.state_events[i];
  const auto crossed = [g_lo](double f) { return g_lo < 0.0 ? f >= 0.0 : f <= 0.0; };
  const Vec yb = event_state(i);  // state at the crossed end b of the bracket
  std::copy(y_new_.begin(), y_new_.end(), yb.begin());
  double a = 0.0, fa = g_lo, b = h, fb = g_hi;
  int side = 0;  // which end moved last: -1 = b, +1 = a (Illinois bookkeeping)
  // No early exit on fb == 0: g may be 0 on a whole interval (a step function); the
  // bracket is shrunk to the tolerance regardless, so the first time g reaches 0 is found.
  for (int it = 0; it < kMaxLocateIterations && b - a > kEventTimeTol; ++it) {
    double c = it < kIllinoisIterations ? b - fb * (b - a) / (fb - fa) : 0.5 * (a + b);
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    partial(c, y_part_);
    const double fc = ev.g(t_ + c, y_part_, branch_);
    ++res_.stats.root_evals;
    if (crossed(fc)) {
      b = c;
      fb = fc;
      std::copy(y_part_.begin(), y_part_.end(), yb.begin());
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == +1) fb *= 0.5;
      side = +1;
    }
  }
  tau_[i] = b;
}

bool Rk4Driver::step() {
  const double h_nom = (p_.burning && p_.burning(t_)) ? s_.dt_burn : s_.dt_coast;
  const double slack = 1e-6 * h_nom;  // never leave a sliver step before a target
  double t_next = t_ + h_nom;
  if (t_next > p_.t_end - slack) t_next = p_.t_end;
  if (s_.align && ti_ < tev_.size() && t_next > tev_[ti_]->t - slack) t_next = tev_[ti_]->t;
  const double h = t_next - t_;
  branch_.t = s_.align ? 0.5 * (t_ + t_next) : std::numeric_limits<double>::quiet_NaN();

  rk4_step(sys_, t_, h, y_, y_new_, branch_, &res_.stats.rhs_evals);
  project(y_new_);
  ++res_.stats.steps;
  eval_g(t_next, y_new_, g_hi_);

  const auto& sev = p_.state_events;
  crossings_.clear();
  double t_cut = t_next;  // the step ends at the earliest event that acts or terminates
  for (std::size_t i = 0; i < sev.size(); ++i) {
    if (!crosses(sev[i].direction, g_lo_[i], g_hi_[i])) continue;
    locate(i, h, g_lo_[i], g_hi_[i]);
    crossings_.push_back(i);
    if (sev[i].handler || sev[i].terminal) t_cut = std::min(t_cut, t_ + tau_[i]);
  }
  const double tol_next = same_time_tolerance(t_next, t_next);
  for (std::size_t j = ti_; j < tev_.size() && tev_[j]->t <= t_next + tol_next; ++j)
    if (tev_[j]->terminal) {
      t_cut = std::min(t_cut, tev_[j]->t);
      break;
    }

  // Everything in (t_, t_cut], in time order.
  const double tol_cut = same_time_tolerance(t_cut, t_cut);
  items_.clear();
  for (; !grid_.done() && grid_.next() <= t_cut + tol_cut; grid_.advance())
    items_.push_back({grid_.next(), 0, 0});
  for (std::size_t i : crossings_)
    if (t_ + tau_[i] <= t_cut) items_.push_back({t_ + tau_[i], 1, i});
  for (; ti_ < tev_.size() && tev_[ti_]->t <= t_cut + tol_cut; ++ti_)
    items_.push_back({tev_[ti_]->t, 2, ti_});
  std::sort(items_.begin(), items_.end(), [](const Item& a, const Item& b) {
    return a.t != b.t ? a.t < b.t : (a.order != b.order ? a.order < b.order : a.index < b.index);
  });
  pending_time_.clear();
  for (const Item& it : items_) {
    ConstVec ys = y_new_;
    if (it.order == 1) {
      ys = event_state(it.index);
    } else if (it.t < t_next - tol_next) {
      partial(it.t - t_, y_part_);
      ys = y_part_;
    }
    if (it.order == 0) {
      out_.record(RecordKind::Sample, it.t, ys, branch_.mode);
    } else if (it.order == 1) {
      out_.event(sev[it.index].name, it.t, ys, branch_.mode);
    } else {
      if (!tev_[it.index]->name.empty()) out_.event(tev_[it.index]->name, it.t, ys, branch_.mode);
      pending_time_.push_back(it.index);
    }
  }

  // The new step start: the step end, the acting state event, or a terminal time event.
  const bool cut = t_cut < t_next;
  if (!cut) {
    std::swap(y_, y_new_);
  } else {
    auto k = std::find_if(crossings_.begin(), crossings_.end(),
                          [&](std::size_t i) { return t_ + tau_[i] == t_cut; });
    if (k != crossings_.end()) {
      const ConstVec ye = event_state(*k);
      std::copy(ye.begin(), ye.end(), y_part_.begin());
    } else {
      partial(t_cut - t_, y_part_);
    }
    std::swap(y_, y_part_);
  }
  t_ = cut ? t_cut : t_next;

  bool handled = false, terminal = false;
  const auto act = [&](const EventHandler& hnd, bool term, const std::string& name) {
    if (hnd) {
      hnd(t_, y_, branch_.mode);
      handled = true;
    }
    if (term && !terminal) {
      terminal = true;
      terminal_name_ = name;
    }
  };
  for (std::size_t j : pending_time_) act(tev_[j]->handler, tev_[j]->terminal, tev_[j]->name);
  for (const Item& it : items_)
    if (it.order == 1) act(sev[it.index].handler, sev[it.index].terminal, sev[it.index].name);
  if (terminal) return true;
  if (handled) project(y_);
  if (cut || handled) {
    ++res_.stats.restarts;
    eval_g(t_, y_, g_lo_);
  } else {
    std::swap(g_lo_, g_hi_);
  }
  return false;
}

IntegrationResult Rk4Driver::finish(Status st, std::string message) {
  out_.record(RecordKind::Final, t_, y_, branch_.mode);
  res_.status = st;
  res_.message = std::move(message);
  res_.t_final = t_;
  res_.y_final = y_;
  res_.mode_final = branch_.mode;
  res_.stats.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
  return std::move(res_);
}

IntegrationResult Rk4Driver::run() {
  try {
    return run_steps();
  } catch (const OutOfModelRange& e) {
    // A fixed step cannot be retried smaller: the run ends on the latest state it reached —
    // the last step's end, or a partial step recorded inside the failing step — keeping every
    // row and counter computed so far (as a CVODE failure does).
    const double t_step = t_;
    if (out_.last_t() > t_) {
      t_ = out_.last_t();
      y_ = out_.last_y();
      branch_.mode = out_.last_mode();
    }
    return finish(Status::SolverFailure, step_left_model_range("rk4", t_step, e.what()));
  }
}

IntegrationResult Rk4Driver::run_steps() {
  project(y_);
  out_.record(RecordKind::Initial, t_, y_, branch_.mode);
  // Time events at t0: recorded, then handlers, like any other time event.
  const double tol0 = same_time_tolerance(t_, t_);
  bool terminal = false;
  std::size_t first = ti_;
  for (; ti_ < tev_.size() && tev_[ti_]->t <= t_ + tol0; ++ti_)
    if (!tev_[ti_]->name.empty()) out_.event(tev_[ti_]->name, t_, y_, branch_.mode);
  for (std::size_t j = first; j < ti_; ++j) {
    if (tev_[j]->handler) tev_[j]->handler(t_, y_, branch_.mode);
    if (tev_[j]->terminal && !terminal) {
      terminal = true;
      terminal_name_ = tev_[j]->name;
    }
  }
  if (terminal) return finish(Status::TerminalEvent, terminal_name_);
  project(y_);
  eval_g(t_, y_, g_lo_);
  while (p_.t_end - t_ > same_time_tolerance(t_, p_.t_end))
    if (step()) return finish(Status::TerminalEvent, terminal_name_);
  return finish(Status::Ok, {});
}

}  // namespace balsim::detail
