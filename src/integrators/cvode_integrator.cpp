// balsim — CVODE (SUNDIALS 6.4) as a Stepper of the event driver (event_driver.hpp):
//  * CVode is called in CV_ONE_STEP mode towards the segment end, which is its stop time
//    (CVodeSetStopTime): the initial step after a (re)start is estimated from the segment, not
//    from the next output time, so the trajectory does not depend on sample_dt; samples are
//    interpolated in the step just taken (CVodeGetDky). CvodeSettings::max_steps bounds the
//    steps between two output times (CVODE's mxstep in CV_NORMAL mode); more is
//    CV_TOO_MUCH_WORK.
//  * State events are CVODE's root functions (directions via CVodeSetRootDirection); CVODE
//    re-initialises (CVodeReInit) at every discontinuity and after every state jump, which
//    sends it back to order 1.
//  * A failed CVode call: the state is CVODE's own last completed step if it took one since
//    the last (re)initialisation, else the driver's last good state; exceptions thrown by the
//    rhs/g are rethrown (with their type).
#include "balsim/integrators/cvode_integrator.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "cvode_session.hpp"
#include "event_driver.hpp"
#include "steppers.hpp"
#include "integration_common.hpp"

namespace balsim {
namespace detail {
namespace {

class CvodeStepper final : public Stepper {
 public:
  explicit CvodeStepper(const CvodeSettings& s) : s_(s) {}
  const char* name() const override { return "cvode"; }
  /// A stepper that has run before reuses its Session (IntegratorSession: one per thread).
  void start(double t0, ConstVec y0) override {
    cb_.attach(*problem_, *branch_, *guard_);
    cb_.error = nullptr;
    cb_.message.clear();
    t_ = t0;
    reinits_ = 0;
    const int n_roots = static_cast<int>(problem_->state_events.size());
    if (ses_ && ses_->fits(y0.size(), n_roots)) {
      ses_->restart(s_, cb_, t0, y0);
    } else {
      ses_.reset();
      ses_.emplace(s_, cb_, t0, y0, n_roots);
    }
  }
  void reinit(double t) override {
    ses_->harvest(*stats_, bdf());
    cb_.take_root_calls(stats_->root_evals, stats_->shared_root_evals);
    // CvodeSettings::h_init is for the very first step; after a discontinuity CVODE's own
    // estimate (order 1, tolerance-based) beat every multiple of the last step tried.
    if (s_.h_init > 0.0 && reinits_ == 0) check(CVodeSetInitStep(ses_->mem(), 0.0), "CVodeSetInitStep", t);
    check(CVodeReInit(ses_->mem(), t, ses_->y()), "CVodeReInit", t, cb_.message);
    ++reinits_;
    t_ = t;
  }
  void set_stop_time(double t_stop) override {
    check(CVodeSetStopTime(ses_->mem(), t_stop), "CVodeSetStopTime", t_, cb_.message);
  }
  StepResult step(double t_stop) override {
    double tret = t_;
    const int flag = CVode(ses_->mem(), t_stop, ses_->y(), &tret, CV_ONE_STEP);
    if (cb_.error) std::rethrow_exception(cb_.error);
    StepResult r;
    if (flag < 0) {
      const std::string why = cb_.failure_reason(local_error_report());  // before recovery overwrites it
      r.failed = true;
      r.t = recover(r.use_last_good);
      try {
        check(flag, "CVode", r.t, why);
      } catch (const SolverError& e) {
        r.message = e.what();
      }
      return r;
    }
    t_ = tret;
    r.t = tret;
    r.root = flag == CV_ROOT_RETURN;
    r.at_stop = flag == CV_TSTOP_RETURN;
    return r;
  }
  Vec y() override { return ses_->state(); }
  ConstVec dense(double t, double) override {
    check(CVodeGetDky(ses_->mem(), t, 0, ses_->dense()), "CVodeGetDky", t, cb_.message);
    return ConstVec(N_VGetArrayPointer(ses_->dense()), cb_.n);
  }
  bool finds_roots() const override { return true; }
  void root_info(std::span<int> out) override {
    check(CVodeGetRootInfo(ses_->mem(), out.data()), "CVodeGetRootInfo", t_, cb_.message);
  }
  bool restarts_at_discontinuities() const override { return true; }
  long max_steps() const override { return s_.max_steps; }
  void too_much_work(double t) override {
    check(CV_TOO_MUCH_WORK, "CVode", t,
          std::to_string(s_.max_steps) + " steps taken since the last output time (CvodeSettings::max_steps); " +
              local_error_report());
  }
  void harvest() override {
    if (ses_) ses_->harvest(*stats_, bdf());
    cb_.take_root_calls(stats_->root_evals, stats_->shared_root_evals);
  }
  std::string local_error_report() override {
    if (!ses_) return {};
    VectorOwner w(N_VClone(ses_->y()));
    void* m = ses_->mem();
    if (!w || CVodeGetEstLocalErrors(m, ses_->dense()) != CV_SUCCESS || CVodeGetErrWeights(m, w.get()) != CV_SUCCESS)
      return {};
    return largest_weighted_errors(*problem_, ConstVec(N_VGetArrayPointer(ses_->dense()), cb_.n),
                                   ConstVec(N_VGetArrayPointer(w.get()), cb_.n));
  }

 private:
  bool bdf() const noexcept { return s_.method == CvodeSettings::Method::Bdf; }
  /// After a failed CVode call: CVODE's own last completed step if it took one since the last
  /// (re)initialisation (into y()), else the driver's last good state (at t_).
  double recover(bool& use_last_good) {
    long nst = 0;
    double tn = 0.0;
    void* m = ses_->mem();
    if (CVodeGetNumSteps(m, &nst) == CV_SUCCESS && nst > 0 && CVodeGetCurrentTime(m, &tn) == CV_SUCCESS &&
        CVodeGetDky(m, tn, 0, ses_->y()) == CV_SUCCESS)
      return tn;
    use_last_good = true;
    return t_;
  }

  CvodeSettings s_;
  CallbackData cb_;
  std::optional<Session> ses_;
  double t_ = 0.0;
  long reinits_ = 0;
};

}  // namespace

std::unique_ptr<Stepper> make_cvode_stepper(const CvodeSettings& s) {
  validate_settings(s);
  return std::make_unique<CvodeStepper>(s);
}

}  // namespace detail

IntegrationResult integrate_cvode(const Problem& p, const CvodeSettings& s, const Recorder& rec) {
  detail::validate_problem(p);
  detail::validate_settings(s);
  detail::CvodeStepper st(s);
  return detail::drive(p, st, rec);
}

}  // namespace balsim
