// balsim — the event scenarios every stepper must pass (one typed suite over
// tests/stepper_list.hpp: CVODE Adams, CVODE BDF, ARKODE ERK, aligned RK4), each against a
// closed form (toys in integrator_toys.hpp). Events are located to the required 1e-9 s; what
// only one method does (CVODE's error control, RK4's exactness on polynomials) stays in
// test_cvode.cpp / test_rk4.cpp, the driver's own rules in test_event_driver.cpp.
#define BOOST_TEST_MODULE scenarios
#include <boost/mpl/list.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "balsim/integrators/integrator.hpp"
#include "integrator_toys.hpp"
#include "stepper_list.hpp"

using namespace balsim;
using toys::Captured;
using toys::kG;
using toys::make;

namespace {

/// rtol = atol = 1e-12 (the located time error ≈ rtol·H/v0, far below 1e-9 s); RK4 at 0.01 s,
/// exact on these piecewise-quadratic solutions up to round-off.
struct Tight {
  static constexpr double tol = 1e-12;
  static constexpr double rk4_dt = 0.01;
};
using Steppers = testing::Steppers<Tight>;
/// The bouncing ball at three accuracies: rtol = atol 1e-6 / 1e-9 / 1e-12, RK4 at 1 s / 0.1 s /
/// 0.01 s. Its arcs are quadratics, which ERK and RK4 integrate exactly at any tolerance or step,
/// so their steps grow across whole arcs (ERK after the first bounce; RK4 at 1 s from the second:
/// the 0.71-s and 0.36-s arcs lie inside one step) — the case of the driver's re-arming rule.
struct Loose {
  static constexpr double tol = 1e-6;
  static constexpr double rk4_dt = 1.0;
};
struct Mid {
  static constexpr double tol = 1e-9;
  static constexpr double rk4_dt = 0.1;
};
using BallSteppers = boost::mpl::list<testing::CvodeAdams<Loose>, testing::CvodeBdf<Loose>, testing::Erk<Loose>,
                                      testing::Rk4Aligned<Loose>, testing::CvodeAdams<Mid>, testing::CvodeBdf<Mid>,
                                      testing::Erk<Mid>, testing::Rk4Aligned<Mid>, testing::CvodeAdams<Tight>,
                                      testing::CvodeBdf<Tight>, testing::Erk<Tight>, testing::Rk4Aligned<Tight>>;

/// Flies the bouncing ball (h0 = 10 m, e = 0.5, 4 s: four bounces) and checks every bounce
/// against the closed form; `clamp`: the handler also puts the ball exactly on the ground
/// (g exactly 0 at the restart, on neither side).
void check_bounces(const IntegratorSettings& s, bool clamp) {
  toys::Projectile sys;
  sys.half_gravity_mode = -1;  // the mode counts bounces here; gravity stays full
  const double h0 = 10.0, e = 0.5;
  Problem p = toys::bouncing_ball(sys, h0, e, 4.0);
  if (clamp)
    p.state_events[0].handler = [e](double, Vec y, int& mode) {
      y[0] = 0.0;
      y[1] = -e * y[1];
      ++mode;
    };
  const auto r = integrate(p, s, {});
  const std::vector<double> t_exact = toys::bounce_times(h0, e, 4.0);
  // The required 1e-9 s event-time accuracy from every method that integrates the arcs exactly
  // (ERK, RK4) and from CVODE at rtol 1e-12; CVODE's own integration error at looser rtol moves
  // its bounces by more (≈ rtol·H/v), so there the bound is 0.01 s: a missed or doubled bounce
  // moves the later times by at least the shortest arc, 0.36 s.
  const bool exact = s.kind != IntegratorKind::Cvode || s.cvode.rtol <= 1e-12;
  const double dt_max = exact ? 1e-9 : 1e-2;
  BOOST_REQUIRE_EQUAL(t_exact.size(), 4u);
  BOOST_REQUIRE_EQUAL(r.events.size(), t_exact.size());  // none missed, none reported twice
  for (std::size_t k = 0; k < t_exact.size(); ++k)
    BOOST_TEST(std::abs(r.events[k].t - t_exact[k]) < dt_max, "bounce " << k << ": dt " << r.events[k].t - t_exact[k]);
  BOOST_TEST(r.mode_final == static_cast<int>(t_exact.size()));
  BOOST_TEST(r.stats.restarts == static_cast<long>(t_exact.size()));
  BOOST_TEST(r.y_final[0] < 0.0);  // in the air at t_end (z down), never below the ground
}

}  // namespace

BOOST_AUTO_TEST_CASE_TEMPLATE(projectile_apogee_and_impact_located_to_1e_9_s, S, Steppers) {
  // Launched upwards at v0 from altitude 0 (z down): apogee when vz rises through 0 at v0/g,
  // impact when the altitude −z falls through 0 at 2·v0/g. The altitude event's g is exactly
  // 0 at t0: it must not fire there.
  toys::Projectile sys;
  const double v0 = 50.0;
  const Problem p = toys::projectile_events(sys, v0);
  std::vector<Captured> rec;
  const auto r = integrate(p, S::settings(), toys::capture(rec));
  BOOST_TEST(r.status == Status::TerminalEvent);
  BOOST_TEST(r.message == "impact");
  BOOST_REQUIRE_EQUAL(r.events.size(), 2u);
  BOOST_TEST(r.events[0].name == "apogee");
  BOOST_TEST(r.events[1].name == "impact");
  BOOST_TEST(std::abs(r.events[0].t - v0 / kG) < 1e-9);  // the required event-time accuracy
  BOOST_TEST(std::abs(r.events[1].t - 2 * v0 / kG) < 1e-9);
  BOOST_TEST(r.t_final == r.events[1].t);
  // Apogee height H = v0²/(2g) ≈ 127 m; 1e-9 m ≫ rtol·H ≈ 1.3e-10 m.
  BOOST_TEST(std::abs(-r.events[0].y[0] - v0 * v0 / (2 * kG)) < 1e-9);
  BOOST_REQUIRE_EQUAL(rec.size(), 4u);  // Initial, apogee, impact, Final
  BOOST_TEST(rec.front().kind == RecordKind::Initial);
  BOOST_TEST(rec[1].kind == RecordKind::Event);
  BOOST_TEST(rec[1].name == "apogee");
  BOOST_TEST(rec.back().kind == RecordKind::Final);
  BOOST_TEST(rec.back().t == r.t_final);
  BOOST_TEST(r.stats.restarts == 0);  // events without handlers do not restart the stepper
  BOOST_TEST(r.stats.root_evals > 0);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(piecewise_forcing_time_event_uses_left_branch, S, Steppers) {
  // x'' = a for t < 1, 0 after, with a silent breakpoint at t = 1: x(2) = 1.5·a, v(2) = a.
  long wrong = 0;
  toys::PiecewiseForcing sys;
  sys.wrong_branch = &wrong;
  Problem p = make(sys, {0.0, 0.0}, 2.0);
  p.time_events.push_back({1.0, "", false, {}});
  std::vector<Captured> rec;
  const auto r = integrate(p, S::settings(), toys::capture(rec));
  BOOST_TEST(r.status == Status::Ok);
  BOOST_TEST(wrong == 0);  // never evaluated with the other side's piece
  // The pieces are polynomials (≤ quadratic): every method meets them to ≲ 1e-12 relative
  // (measured ≤ 2e-15); using the right piece at t = 1 from the left would cost O(a·h) ≫ this.
  BOOST_TEST(std::abs(r.y_final[0] - 1.5 * sys.a) < 1e-10 * 4.5);
  BOOST_TEST(std::abs(r.y_final[1] - sys.a) < 1e-10 * 3.0);
  // The breakpoint restarts the adaptive methods; for RK4 it is only the end of a step.
  BOOST_TEST(r.stats.restarts == (S::settings().kind == IntegratorKind::Rk4 ? 0 : 1));
  BOOST_TEST(r.events.empty());  // unnamed events are not reported
  BOOST_TEST(rec.size() == 2u);  // Initial, Final
}

BOOST_AUTO_TEST_CASE_TEMPLATE(handler_changes_mode_at_apogee, S, Steppers) {
  // After apogee the handler switches to half gravity (mode 1): the fall from H = v0²/2g takes
  // sqrt(2H/(g/2)) = √2·v0/g, so impact is at (1 + √2)·v0/g.
  toys::Projectile sys;
  const double v0 = 40.0;
  const Problem p = toys::apogee_switch(sys, v0);
  std::vector<Captured> rec;
  const auto r = integrate(p, S::settings(), toys::capture(rec));
  BOOST_REQUIRE_EQUAL(r.events.size(), 2u);
  BOOST_TEST(std::abs(r.events[1].t - toys::apogee_switch_impact_time(v0)) < 1e-9);  // required accuracy
  BOOST_TEST(r.mode_final == 1);
  BOOST_TEST(r.stats.restarts == 1);  // one handler → one restart
  // The apogee record carries the mode before the handler, the final one the mode after.
  BOOST_TEST(rec[1].mode == 0);
  BOOST_TEST(rec.back().mode == 1);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(bouncing_ball_handler_changes_state, S, BallSteppers) {
  // Dropped from h0: impacts at t1 = sqrt(2h0/g), then t_{k+1} = t_k + 2·e^k·v1/g with
  // v1 = g·t1; the handler reverses and scales vz and counts bounces in the mode. After each
  // bounce g (the altitude) starts at the root's round-off on the crossed side (≈ −4e-13 m):
  // a stepper whose next step spans the whole arc ends on that side again, and only the
  // driver's re-arming rule (event_driver.cpp) finds the next bounce.
  check_bounces(S::settings(), false);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(bouncing_ball_handler_leaves_g_exactly_zero, S, BallSteppers) {
  // The handler also sets the altitude to exactly 0: g is on neither side at the restart, and
  // the zero-start rule must not fire it again there (it just fired); the next bounce is found.
  check_bounces(S::settings(), true);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(event_with_g_stuck_at_zero_is_reported_once, S, Steppers) {
  // g jumps from −1 to exactly 0 at t = 1 and stays 0 ("step"); "never" is identically 0.
  // One report of "step", not one per restart, although its handler and a silent breakpoint
  // at t = 2 restart the stepper with both g at 0; "never" never fires. The time of a flat
  // zero is only bracketed by the step that reaches it (CVODE does not bisect it; RK4 and the
  // driver's bracketing find t = 1 to 1e-12): within the first step after t = 1.
  toys::Decay sys;
  int handled = 0;
  Problem p = toys::step_and_zero_events(sys, handled);
  p.time_events.push_back({2.0, "", false, {}});
  const auto r = integrate(p, S::settings(), {});
  BOOST_REQUIRE_EQUAL(r.events.size(), 1u);
  BOOST_TEST(r.events[0].name == "step");
  BOOST_TEST(handled == 1);
  BOOST_TEST(r.events[0].t >= 1.0);
  BOOST_TEST(r.events[0].t < 1.2);  // the first step after t = 1 (CVODE ≈ 0.03 s measured)
  BOOST_TEST(r.status == Status::Ok);
}
