// balsim — fixed-step classic RK4 as a Stepper of the event driver (event_driver.hpp):
//  * Step length dt_burn if Problem::burning(t_start) else dt_coast; a step that would end
//    within 1e-6·dt of its stop time (the next TimeEvent when aligned, else t_end) is
//    shortened or stretched to end exactly there.
//  * align = true: steps end exactly on each TimeEvent and the rhs gets Branch::t = step
//    midpoint (one-sided pieces). align = false: Branch::t = NaN, steps straddle events (the
//    driver records a TimeEvent inside a step with the RK4 state at its time and applies its
//    handler at the END of that step).
//  * Dense output — samples, time events and located state events inside a step — is the RK4
//    solution of a partial step of the right length from the step start (not an
//    interpolant), projected like a step end. OdeSystem::project runs after every step.
//  * The driver brackets state events between step ends and locates them on the partial
//    steps; restarts cost nothing (no history), so the state is re-initialised only where a
//    handler changed it.
#include "balsim/integrators/rk4_integrator.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "balsim/error.hpp"
#include "integration_common.hpp"
#include "event_driver.hpp"
#include "steppers.hpp"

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

namespace detail {

class Rk4Stepper final : public Stepper {
 public:
  explicit Rk4Stepper(const Rk4Settings& s) : s_(s) {}
  const char* name() const override { return "rk4"; }
  void start(double t0, ConstVec y0) override {
    t_ = t0;
    y_.assign(y0.begin(), y0.end());
    y_start_.assign(y0.size(), 0.0);
    y_part_.assign(y0.size(), 0.0);
  }
  void reinit(double t) override { t_ = t; }
  void set_stop_time(double) override {}
  StepResult step(double t_stop) override {
    const Problem& p = *problem_;
    const double h_nom = (p.burning && p.burning(t_)) ? s_.dt_burn : s_.dt_coast;
    const double slack = 1e-6 * h_nom;  // never leave a sliver step before a target
    double t_next = t_ + h_nom;
    if (t_next > t_stop - slack) t_next = t_stop;
    const double h = t_next - t_;
    branch_->t = s_.align ? 0.5 * (t_ + t_next) : std::numeric_limits<double>::quiet_NaN();
    std::swap(y_, y_start_);
    rk4_step(*p.system, t_, h, y_start_, y_, *branch_, &stats_->rhs_evals);
    project(y_);
    ++stats_->steps;
    t_start_ = t_;
    t_ = t_next;
    StepResult r;
    r.t = t_next;
    r.at_stop = t_next == t_stop;
    return r;
  }
  Vec y() override { return y_; }
  ConstVec dense(double, double tau) override {
    rk4_step(*problem_->system, t_start_, tau, y_start_, y_part_, *branch_, &stats_->rhs_evals);
    project(y_part_);
    return y_part_;
  }
  bool finds_roots() const override { return false; }
  bool restarts_at_discontinuities() const override { return false; }
  bool honours_stop_times() const override { return s_.align; }
  bool fixed_step() const override { return true; }

 private:
  Rk4Settings s_;
  double t_ = 0.0, t_start_ = 0.0;
  std::vector<double> y_, y_start_, y_part_;
};

}  // namespace detail

void validate_rk4_settings(const Rk4Settings& s) {
  if (!(s.dt_burn > 0.0) || !std::isfinite(s.dt_burn))
    throw InputError("rk4.dt_burn", "must be a finite step > 0");
  if (!(s.dt_coast > 0.0) || !std::isfinite(s.dt_coast))
    throw InputError("rk4.dt_coast", "must be a finite step > 0");
}

std::unique_ptr<detail::Stepper> detail::make_rk4_stepper(const Rk4Settings& s) {
  validate_rk4_settings(s);
  return std::make_unique<Rk4Stepper>(s);
}

IntegrationResult integrate_rk4(const Problem& p, const Rk4Settings& s, const Recorder& rec) {
  detail::validate_problem(p);
  validate_rk4_settings(s);
  detail::Rk4Stepper st(s);
  return detail::drive(p, st, rec);
}

}  // namespace balsim
