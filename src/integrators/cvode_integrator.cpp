// balsim — CVODE driver. Behaviour (see also cvode_integrator.hpp):
//  * The run is split into segments between consecutive TimeEvent times. In a segment
//    [ta, tb] the rhs sees Branch{t = (ta+tb)/2, mode}; CVODE never steps past tb
//    (CVodeSetStopTime), so an evaluation at tb uses the left piece.
//  * CVode is called in CV_ONE_STEP mode towards tb: after each step, the sample times it
//    passed are interpolated in that step (CVodeGetDky) — no extra steps are taken for
//    output, and since the initial step after a (re)start is estimated towards tb rather
//    than towards the next sample, the trajectory does not depend on sample_dt.
//    CvodeSettings::max_steps bounds the steps between two output times (CVODE's mxstep in
//    CV_NORMAL mode); more is CV_TOO_MUCH_WORK.
//  * At tb: the sample at tb (left limit) is emitted first, then the named time events at
//    tb (state before any handler), then all their handlers run in input order, then the
//    state is projected and CVODE re-initialised (CVodeReInit; a terminal one ends the run).
//  * A root (CV_ROOT_RETURN): every event found there is recorded with the state before
//    the handlers, then handlers run in StateEvent order. If none of the fired events has
//    a handler, integration continues without a restart (no order reset); otherwise the
//    state is projected and CVODE re-initialised. A terminal event ends the run after its
//    handler. The same event is never reported twice at (nearly) one time; CVODE masks a
//    g that is exactly 0 at a (re)start, and one that stays 0 never fires.
//  * State jumps made by handlers are not crossings (g is re-read after each restart).
//  * CVODE failures become Status::SolverFailure with the last successfully reached state;
//    exceptions thrown by rhs/g are rethrown (with their type) after clean-up.
#include "balsim/integrators/cvode_integrator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "cvode_session.hpp"
#include "integration_common.hpp"

namespace balsim {
namespace {

using detail::check;

/// Two reports of one event closer than this in time are the same report.
double duplicate_window(double t) noexcept { return 1e-12 * std::max(1.0, std::abs(t)); }

class Driver {
 public:
  Driver(const Problem& p, const CvodeSettings& s, const Recorder& rec)
      : p_(p), s_(s), sys_(*p.system), n_(p.y0.size()), out_(rec, res_.events),
        tev_(detail::sorted_time_events(p)), grid_(p.t0, p.t_end, p.sample_dt),
        scratch_(n_), y_good_(p.y0), fired_last_(p.state_events.size(), 0),
        roots_(p.state_events.size(), 0) {
    cb_.sys = &sys_;
    cb_.problem = &p;
    cb_.n = n_;
    cb_.branch.mode = p.mode0;
  }

  IntegrationResult run();

 private:
  enum class Outcome { Continue, Restart, Terminal };

  Outcome time_events_at(std::size_t& ti, double t, Vec y);
  Outcome roots_at(double t, Vec y);
  void project(Vec y) {
    res_.stats.max_projection =
        std::max(res_.stats.max_projection, detail::project_measured(sys_, y, scratch_));
  }
  void restart(double t) {
    ses_->harvest(res_.stats, bdf());
    // CvodeSettings::h_init is for the very first step; after a discontinuity CVODE's own
    // estimate (order 1, tolerance-based) beat every multiple of the last step tried.
    if (s_.h_init > 0.0 && res_.stats.restarts == 0)
      check(CVodeSetInitStep(ses_->mem(), 0.0), "CVodeSetInitStep", t);
    check(CVodeReInit(ses_->mem(), t, ses_->y()), "CVodeReInit", t, cb_.message);
    ++res_.stats.restarts;
  }
  void save_good(double t, ConstVec y) {
    t_good_ = t;
    std::copy(y.begin(), y.end(), y_good_.begin());
  }
  double recover_after_failure(Vec y);
  bool samples_through(double t_to, ConstVec y_to);
  bool bdf() const noexcept { return s_.method == CvodeSettings::Method::Bdf; }
  IntegrationResult finish(Status st, double t, ConstVec y, std::string message);

  const Problem& p_;
  const CvodeSettings& s_;
  const OdeSystem& sys_;
  std::size_t n_;
  IntegrationResult res_;
  detail::Emitter out_;
  std::vector<const TimeEvent*> tev_;
  detail::SampleGrid grid_;
  detail::CallbackData cb_;
  std::vector<double> scratch_, y_good_;
  double t_good_ = 0.0;
  std::vector<char> fired_last_;   ///< events reported at last_root_t_
  double last_root_t_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<int> roots_;
  std::string terminal_name_;
  std::chrono::steady_clock::time_point wall0_ = std::chrono::steady_clock::now();
  std::optional<detail::Session> ses_;
};

/// Processes every time event at tev_[ti]->t == t (advancing ti past them): records the
/// named ones, then runs all handlers, then projects.
Driver::Outcome Driver::time_events_at(std::size_t& ti, double t, Vec y) {
  const std::size_t first = ti;
  while (ti < tev_.size() && tev_[ti]->t <= t + detail::same_time_tolerance(t, tev_[ti]->t)) ++ti;
  bool terminal = false;
  for (std::size_t i = first; i < ti; ++i)
    if (!tev_[i]->name.empty()) out_.event(tev_[i]->name, t, y, cb_.branch.mode);
  for (std::size_t i = first; i < ti; ++i) {
    if (tev_[i]->handler) tev_[i]->handler(t, y, cb_.branch.mode);
    if (tev_[i]->terminal && !terminal) {
      terminal = true;
      terminal_name_ = tev_[i]->name;
    }
  }
  project(y);
  return terminal ? Outcome::Terminal : Outcome::Restart;
}

/// Handles a CV_ROOT_RETURN at t (y = state at the root).
Driver::Outcome Driver::roots_at(double t, Vec y) {
  check(CVodeGetRootInfo(ses_->mem(), roots_.data()), "CVodeGetRootInfo", t, cb_.message);
  const bool same_time = std::abs(t - last_root_t_) <= duplicate_window(t);
  if (!same_time) {
    std::fill(fired_last_.begin(), fired_last_.end(), 0);
    last_root_t_ = t;
  }
  const auto& ev = p_.state_events;
  std::vector<std::size_t> fired;  // at most a handful, only at events
  for (std::size_t i = 0; i < ev.size(); ++i)
    if (roots_[i] != 0 && !fired_last_[i]) fired.push_back(i);
  if (fired.empty()) return Outcome::Continue;
  bool handled = false, terminal = false;
  for (std::size_t i : fired) {
    fired_last_[i] = 1;
    out_.event(ev[i].name, t, y, cb_.branch.mode);
  }
  for (std::size_t i : fired) {
    if (ev[i].handler) {
      ev[i].handler(t, y, cb_.branch.mode);
      handled = true;
    }
    if (ev[i].terminal && !terminal) {
      terminal = true;
      terminal_name_ = ev[i].name;
    }
  }
  if (terminal) return Outcome::Terminal;
  if (!handled) return Outcome::Continue;
  project(y);
  return Outcome::Restart;
}

/// After a failed CVode call: CVODE's own last completed step if it took one since the
/// last (re)initialisation, else the state saved at the last successful return.
double Driver::recover_after_failure(Vec y) {
  long nst = 0;
  double tn = 0.0;
  void* m = ses_->mem();
  if (CVodeGetNumSteps(m, &nst) == CV_SUCCESS && nst > 0 && CVodeGetCurrentTime(m, &tn) == CV_SUCCESS &&
      CVodeGetDky(m, tn, 0, ses_->y()) == CV_SUCCESS)
    return tn;
  std::copy(y_good_.begin(), y_good_.end(), y.begin());
  return t_good_;
}

/// Records every sample time not yet recorded up to t_to (a few ulps included): the state at
/// t_to itself is y_to, the others lie in CVODE's last step and are interpolated there
/// (CVodeGetDky). Returns whether any was recorded.
bool Driver::samples_through(double t_to, ConstVec y_to) {
  bool any = false;
  for (; !grid_.done() && grid_.next() <= t_to + detail::same_time_tolerance(t_to, grid_.next()); grid_.advance()) {
    const double ts = grid_.next();
    if (t_to - ts <= detail::same_time_tolerance(ts, t_to)) {
      out_.record(RecordKind::Sample, ts, y_to, cb_.branch.mode);
    } else {
      check(CVodeGetDky(ses_->mem(), ts, 0, ses_->dense()), "CVodeGetDky", ts, cb_.message);
      out_.record(RecordKind::Sample, ts, ConstVec(N_VGetArrayPointer(ses_->dense()), n_), cb_.branch.mode);
    }
    any = true;
  }
  return any;
}

IntegrationResult Driver::finish(Status st, double t, ConstVec y, std::string message) {
  if (ses_) ses_->harvest(res_.stats, bdf());
  out_.record(RecordKind::Final, t, y, cb_.branch.mode);
  res_.status = st;
  res_.message = std::move(message);
  res_.t_final = t;
  res_.y_final.assign(y.begin(), y.end());
  res_.mode_final = cb_.branch.mode;
  res_.stats.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
  return std::move(res_);
}

IntegrationResult Driver::run() {
  std::vector<double> y0(p_.y0);
  Vec y(y0);  // the state: y0 until the session exists, then CVODE's vector
  double t = p_.t0;
  project(y);
  out_.record(RecordKind::Initial, t, y, cb_.branch.mode);
  std::size_t ti = 0;
  if (!tev_.empty() && tev_[0]->t <= t + detail::same_time_tolerance(t, tev_[0]->t) &&
      time_events_at(ti, t, y) == Outcome::Terminal)
    return finish(Status::TerminalEvent, t, y, terminal_name_);
  try {
    ses_.emplace(s_, cb_, t, y, static_cast<int>(p_.state_events.size()));
    y = ses_->state();
    save_good(t, y);
    double seg_start = t;
    for (;;) {
      const double seg_end = ti < tev_.size() ? tev_[ti]->t : p_.t_end;
      cb_.branch.t = 0.5 * (seg_start + seg_end);
      bool stop_set = false;
      long steps_since_output = 0;
      for (;;) {
        if (seg_end - t <= detail::same_time_tolerance(t, seg_end)) {  // already there
          samples_through(seg_end, y);
          break;
        }
        if (!stop_set) {
          check(CVodeSetStopTime(ses_->mem(), seg_end), "CVodeSetStopTime", t, cb_.message);
          stop_set = true;
        }
        if (steps_since_output >= s_.max_steps)  // CVODE's mxstep, counted as in CV_NORMAL mode
          check(CV_TOO_MUCH_WORK, "CVode", t,
                std::to_string(s_.max_steps) + " steps taken since the last output time (CvodeSettings::max_steps)");
        double tret = t;
        // One step at a time towards the segment end: the initial step after a (re)start is
        // then estimated from the segment, not from the next output time, so the trajectory
        // does not depend on sample_dt; samples are interpolated in the step just taken.
        const int flag = CVode(ses_->mem(), seg_end, ses_->y(), &tret, CV_ONE_STEP);
        if (cb_.error) std::rethrow_exception(cb_.error);
        if (flag < 0) {
          std::string why = cb_.message;  // before recovery calls can overwrite it
          if (!cb_.range_message.empty()) why += " (last recoverable rhs failure: " + cb_.range_message + ")";
          t = recover_after_failure(y);
          check(flag, "CVode", t, why);
        }
        ++steps_since_output;
        if (samples_through(tret, y)) steps_since_output = 0;
        t = tret;
        cb_.range_message.clear();
        if (flag == CV_ROOT_RETURN) {
          steps_since_output = 0;
          const Outcome o = roots_at(t, y);
          if (o == Outcome::Terminal) return finish(Status::TerminalEvent, t, y, terminal_name_);
          if (o == Outcome::Restart) {
            restart(t);
            stop_set = false;
          }
          save_good(t, y);
          continue;
        }
        save_good(t, y);
        if (flag == CV_TSTOP_RETURN || t >= seg_end) {
          t = seg_end;
          break;
        }
      }
      if (ti >= tev_.size()) return finish(Status::Ok, t, y, {});
      if (time_events_at(ti, t, y) == Outcome::Terminal)
        return finish(Status::TerminalEvent, t, y, terminal_name_);
      save_good(t, y);
      seg_start = t;
      if (t < p_.t_end) restart(t);  // at t_end the next pass ends at once
    }
  } catch (const SolverError& e) {
    return finish(Status::SolverFailure, t, y, e.what());
  }
}

}  // namespace

IntegrationResult integrate_cvode(const Problem& p, const CvodeSettings& s, const Recorder& rec) {
  detail::validate_problem(p);
  detail::validate_settings(s);
  Driver d(p, s, rec);
  return d.run();
}

}  // namespace balsim
