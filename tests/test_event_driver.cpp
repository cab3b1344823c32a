// The one event driver (src/integrators/event_driver.hpp), one typed suite over every
// stepper: CVODE Adams, CVODE BDF, ARKODE ERK (default table), aligned RK4. Each scenario has
// a closed form; the rules under test are the driver's, so every stepper must pass each one.
// Then the zero-start rule on small flights (horizontal launch, zero thrust with no rail) with
// every integrator, through simulate().
#define BOOST_TEST_MODULE event_driver
#include <boost/mpl/list.hpp>
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/integrators/integrator.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/sim/simulation.hpp"
#include "integrator_toys.hpp"
#include "stepper_list.hpp"
#include "vehicle_yaml_fixture.hpp"

using namespace balsim;
using toys::kG;
using toys::make;

namespace {

/// Tight settings for each stepper (the closed forms below are then met to ≲ 1e-9).
struct Tight {
  static constexpr double tol = 1e-12;   ///< rtol = atol
  static constexpr double rk4_dt = 0.01; ///< [s]
};
using Steppers = testing::Steppers<Tight>;

/// x'' = 0 in mode 0 ("held"), x'' = c·t in mode 1; "liftoff" g = c·t while held (exactly 0 at
/// t0, > 0 after), 1 once free; its handler frees the body. Closed form: liftoff at t0 exactly,
/// then x = c t³/6.
struct HeldRamp final : OdeSystem {
  double c = 6.0;
  std::size_t size() const override { return 2; }
  void rhs(double t, ConstVec y, Vec d, const Branch& b) const override {
    d[0] = y[1];
    d[1] = b.mode == 1 ? c * t : 0.0;
  }
};

int count(const IntegrationResult& r, const std::string& name) {
  int n = 0;
  for (const auto& e : r.events) n += e.name == name;
  return n;
}

}  // namespace

BOOST_AUTO_TEST_CASE_TEMPLATE(event_starting_at_zero_fires_at_t0_and_the_flight_goes_on, S, Steppers) {
  HeldRamp sys;
  Problem p = make(sys, {0.0, 0.0}, 2.0);
  p.state_events.push_back({"liftoff", Direction::Rising,
                            [&sys](double t, ConstVec, const Branch& b) { return b.mode == 0 ? sys.c * t : 1.0; },
                            false, [](double, Vec, int& mode) { mode = 1; }});
  const auto r = integrate(p, S::settings(), {});
  BOOST_TEST(r.status == Status::Ok);
  BOOST_REQUIRE_EQUAL(r.events.size(), 1u);
  BOOST_TEST(r.events[0].name == "liftoff");
  BOOST_TEST(r.events[0].t == 0.0);  // the (re)start time itself, not a step later
  BOOST_TEST(r.mode_final == 1);
  // x(2) = c·8/6 = 8: rtol 1e-12 adaptive, RK4 exact on a cubic; 1e-9 leaves 3 decades.
  BOOST_TEST(std::abs(r.y_final[0] - sys.c * 8.0 / 6.0) < 1e-9);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(terminal_event_starting_at_zero_ends_the_run_at_t0, S, Steppers) {
  // Dropped from rest at z = 0 (z down): "ground" (height −z falling through 0) is exactly 0 at
  // t0 and strictly negative after the first step: the run ends at t0, not at t_end far below.
  toys::Projectile sys;
  sys.half_gravity_mode = -1;
  Problem p = make(sys, {0.0, 0.0}, 100.0);
  p.state_events.push_back({"ground", Direction::Falling,
                            [](double, ConstVec y, const Branch&) { return -y[0]; }, true, {}});
  const auto r = integrate(p, S::settings(), {});
  BOOST_TEST(r.status == Status::TerminalEvent);
  BOOST_TEST(r.message == "ground");
  BOOST_TEST(r.t_final == 0.0);
  BOOST_TEST(r.y_final[0] == 0.0);
  BOOST_TEST(r.y_final[1] == 0.0);
  BOOST_TEST(r.stats.steps <= 2);  // the one discarded step (CVODE/ERK: maybe its retry)
}

BOOST_AUTO_TEST_CASE_TEMPLATE(zero_start_event_on_the_wrong_side_or_identically_zero_never_fires, S, Steppers) {
  // Thrown up from z = 0: "impact" (falling) starts at 0 but rises: it must fire only on the way
  // down, at 2·v0/g. "flat" (g ≡ 0, Either) never fires.
  toys::Projectile sys;
  sys.half_gravity_mode = -1;
  const double v0 = 20.0;
  Problem p = toys::projectile_events(sys, v0);
  p.state_events.push_back({"flat", Direction::Either, [](double, ConstVec, const Branch&) { return 0.0; }, false, {}});
  const auto r = integrate(p, S::settings(), {});
  BOOST_TEST(r.status == Status::TerminalEvent);
  BOOST_TEST(count(r, "flat") == 0);
  BOOST_TEST(count(r, "apogee") == 1);
  BOOST_TEST(count(r, "impact") == 1);
  // The event location requirement (≤ 1e-9 s); a polynomial solution, so every method is near exact.
  BOOST_TEST(std::abs(r.t_final - 2.0 * v0 / kG) < 1e-9);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(launcher_events_leave_zero_at_ignition, S, Steppers) {
  // On the launcher vz ≡ 0 until ignition at t = 1; then vz < 0 (climbing, z down). "drop"
  // (vz falling through 0) has been exactly 0 since t0 and is strictly negative after ignition:
  // it fires at t = 1, once. "apogee" (vz rising through 0) fires once at its closed form.
  toys::LauncherRocket sys;
  const Problem p = toys::launcher_events(sys);
  const auto r = integrate(p, S::settings(), {});
  BOOST_REQUIRE_EQUAL(r.events.size(), 4u);
  BOOST_TEST(r.events[0].name == "ignition");
  BOOST_TEST(r.events[1].name == "drop");
  BOOST_TEST(r.events[1].t == sys.t_ign);
  BOOST_TEST(r.events[1].y[1] == 0.0);  // still at rest there
  BOOST_TEST(r.events[2].name == "burnout");
  BOOST_TEST(r.events[3].name == "apogee");
  BOOST_TEST(std::abs(r.events[3].t - sys.apogee_time()) < 1e-9);  // the location requirement
}

BOOST_AUTO_TEST_CASE_TEMPLATE(event_crossing_exactly_at_a_restart_fires_once, S, Steppers) {
  // g = t − 1 reaches 0 exactly on a time event at t = 1 whose handler forces a restart; the
  // crossing must be reported once, at 1, not again by the zero-start rule after the restart.
  toys::Decay sys;
  Problem p = make(sys, {1.0}, 2.0);
  p.time_events.push_back({1.0, "kick", false, [](double, Vec y, int&) { y[0] *= 0.5; }});
  p.state_events.push_back({"cross", Direction::Rising, [](double t, ConstVec, const Branch&) { return t - 1.0; },
                            false, {}});
  const auto r = integrate(p, S::settings(), {});
  BOOST_TEST(count(r, "cross") == 1);
  for (const auto& e : r.events)
    if (e.name == "cross") BOOST_TEST(std::abs(e.t - 1.0) < 1e-9);  // the location requirement
  // y(2) = e^{−1}·0.5·e^{−1}: rtol 1e-12 (RK4 dt 0.01: ~1e-11), a decade of margin.
  BOOST_TEST(std::abs(r.y_final[0] - 0.5 * std::exp(-2.0)) < 1e-10);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(samples_and_events_in_time_order_with_the_state_before_handlers, S, Steppers) {
  // Thrown up at v0: apogee switches to half gravity (mode 1); impact at (1 + √2)·v0/g.
  toys::Projectile sys;
  const double v0 = 10.0;
  Problem p = toys::apogee_switch(sys, v0);
  p.sample_dt = 0.25;
  std::vector<toys::Captured> rec;
  const auto r = integrate(p, S::settings(), toys::capture(rec));
  BOOST_TEST(r.status == Status::TerminalEvent);
  BOOST_TEST(std::abs(r.t_final - toys::apogee_switch_impact_time(v0)) < 1e-9);  // location requirement
  for (std::size_t i = 1; i < rec.size(); ++i) BOOST_TEST(rec[i].t >= rec[i - 1].t);
  for (const auto& c : rec)
    if (c.kind == RecordKind::Event && c.name == "apogee") BOOST_TEST(c.mode == 0);  // before the handler
  // Every sample on the grid up to impact: floor(t_final / 0.25) of them.
  BOOST_TEST(toys::count_kind(rec, RecordKind::Sample) == static_cast<long>(std::floor(r.t_final / 0.25)));
  // Samples from dense output lie on the closed form z(t) = −v0 t + g t²/2 before apogee
  // (interpolation error at rtol 1e-12 ≲ 1e-10 m; RK4 partial steps are exact on a quadratic).
  for (const auto& c : rec)
    if (c.kind == RecordKind::Sample && c.t < v0 / kG)
      BOOST_TEST(std::abs(c.y[0] - (-v0 * c.t + 0.5 * kG * c.t * c.t)) < 1e-8);
}

BOOST_AUTO_TEST_CASE(the_factory_knows_every_integrator_by_name) {
  for (const auto& i : integrators()) BOOST_TEST((integrator_from_name(i.name) == std::optional{i.kind}));
  BOOST_TEST(!integrator_from_name("rk45").has_value());
  BOOST_TEST(integrator_names() == "cvode | erk | rk4 | legacy");
  toys::Decay sys;
  const Problem p = make(sys, {1.0}, 1.0);
  IntegratorSettings s;
  s.kind = IntegratorKind::Legacy;
  BOOST_CHECK_THROW(integrate(p, s, {}), std::invalid_argument);
}

// ---- Flights: the zero-start rule through simulate(), with every integrator over a Problem ----

namespace {

FlightResult fly(const std::string& yaml, IntegratorKind k) {
  const Vehicle v = parse_vehicle_yaml(yaml, "edge.yaml", "");
  const SixDof sys(v);
  RunOptions o;
  o.integrator = k;
  return simulate(sys, o);
}

const EventRecord* find(const FlightResult& r, const std::string& name) {
  for (const auto& e : r.events)
    if (e.name == name) return &e;
  return nullptr;
}

const IntegratorKind kProblemIntegrators[] = {IntegratorKind::Cvode, IntegratorKind::Erk, IntegratorKind::Rk4};

}  // namespace

BOOST_AUTO_TEST_CASE(horizontal_launch_lifts_off_at_t0_and_leaves_the_rail) {
  // Elevation 0, still air, a thrust table starting at 0 N: the free axial acceleration is
  // exactly 0 at t0 and positive once the thrust ramps up, so liftoff fires at t0 and the
  // vehicle leaves its 2-m rail (before: it sat there until t_stop with the motor burning).
  std::string yaml = fixture::edit(fixture::kMinimal, "elevation_deg: 45", "elevation_deg: 0\n  rail_length_m: 2");
  yaml = fixture::edit(yaml, "name: minimal", "name: horizontal\nsimulation:\n  t_stop_s: 30");
  for (IntegratorKind k : kProblemIntegrators) {
    BOOST_TEST_CONTEXT(integrator_name(k)) {
      const FlightResult r = fly(yaml, k);
      const auto* lift = find(r, "liftoff");
      const auto* exit = find(r, "rail_exit");
      BOOST_REQUIRE(lift != nullptr);
      BOOST_REQUIRE(exit != nullptr);
      BOOST_TEST(lift->t_s == 0.0);
      // Thrust ramps 0 → 5000 N over 0.1 s on ~15 kg: 2 m takes ≈ 0.1 s; well under 1 s.
      BOOST_TEST(exit->t_s > 0.0);
      BOOST_TEST(exit->t_s < 1.0);
      BOOST_TEST(r.summary.status == "ok");  // a terminal event ended it, not the time limit
      BOOST_TEST(r.summary.range_m >= 2.0);  // at least the rail's length downrange
    }
  }
}

BOOST_AUTO_TEST_CASE(unpowered_start_without_rail_ends_at_ground_contact_at_once) {
  // No rail, elevation 0, the only stage failed (no thrust): the height above launch is exactly
  // 0 at t0 and negative after the first step, so termination fires at t0 (before: the vehicle
  // fell to −5 km and CVODE crept for 2 million steps).
  std::string yaml = fixture::edit(fixture::kMinimal, "elevation_deg: 45", "elevation_deg: 0");
  yaml = fixture::edit(yaml, "ignition_time_s: 0", "ignition_time_s: 0\n    failed: true");
  for (IntegratorKind k : kProblemIntegrators) {
    BOOST_TEST_CONTEXT(integrator_name(k)) {
      const FlightResult r = fly(yaml, k);
      BOOST_TEST(r.summary.status == "ok");
      BOOST_TEST(r.summary.message == "termination");
      BOOST_TEST(r.summary.flight_time_s == 0.0);
      BOOST_TEST(r.integration.stats.steps <= 2);
    }
  }
}

// ---- Solver failures: the time with all its digits, the components that failed the error test ----

namespace {
/// y0' = y0² (y0 = 1/(1 − t): blows up at t = 1), y1' = 0.
struct BlowUp final : OdeSystem {
  std::size_t size() const override { return 2; }
  void rhs(double, ConstVec y, Vec d, const Branch&) const override {
    d[0] = y[0] * y[0];
    d[1] = 0.0;
  }
};
using Adaptive = boost::mpl::list<testing::CvodeAdams<Tight>, testing::CvodeBdf<Tight>, testing::Erk<Tight>>;
}  // namespace

BOOST_AUTO_TEST_CASE_TEMPLATE(solver_failure_names_time_and_worst_components, S, Adaptive) {
  BlowUp sys;
  Problem p = make(sys, {1.0, 1.0}, 2.0);
  p.state_names = {"blowup", "calm"};
  IntegratorSettings s = S::settings();
  s.cvode.rtol = s.erk.rtol = 1e-8;
  s.cvode.max_steps = s.erk.max_steps = 500;  // runs out near the singularity at t = 1
  const auto r = integrate(p, s, {});
  BOOST_REQUIRE(r.status == Status::SolverFailure);
  BOOST_TEST_MESSAGE(r.message);
  BOOST_TEST(r.t_final > 0.9);  // it got close to the blow-up at t = 1
  // The time as %.17g (e.g. 0.99999961261838497), not %f's 6 decimals.
  char t17[32];
  std::snprintf(t17, sizeof t17, "%.17g", r.t_final);
  BOOST_TEST(r.message.find(std::string("at t = ") + t17 + " s") != std::string::npos);
  // The component that grows without bound leads the weighted local errors.
  BOOST_TEST(r.message.find("largest weighted local errors: blowup") != std::string::npos);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(root_evals_counts_every_call_of_the_event_functions, S, Steppers) {
  // SolverStats::root_evals is the number of times the event functions were evaluated at one
  // (t, y), by the stepper's own root finding and by the driver alike, over every restart.
  // A bouncing ball restarts at each of its bounces and at two time events (silent
  // breakpoints), so a count that a restart zeroes (ARKODE's, at the first ERKStepEvolve after
  // ERKStepReset) would fall short. The probe counts the calls of g; no g_all, so no
  // start-up consistency check adds calls of its own.
  toys::Projectile sys;
  sys.half_gravity_mode = -1;
  Problem p = toys::bouncing_ball(sys, 10.0, 0.8, 6.0);
  p.time_events.push_back({1.0, "", false, {}});
  p.time_events.push_back({2.5, "", false, {}});
  long calls = 0;
  const auto g = p.state_events[0].g;
  p.state_events[0].g = [&calls, g](double t, ConstVec y, const Branch& b) {
    ++calls;
    return g(t, y, b);
  };
  const auto r = integrate(p, S::settings(), {});
  BOOST_TEST(r.status == Status::Ok);
  // Bounces at 1.43, 3.71, 5.54 s (toys::bounce_times) plus the two breakpoints: restarts of
  // the SUNDIALS steppers (RK4 brackets the roots in the driver and does not re-initialise).
  if (S::settings().kind != IntegratorKind::Rk4) BOOST_REQUIRE(r.stats.restarts >= 5);
  BOOST_TEST(calls > 0);
  BOOST_TEST(r.stats.root_evals == calls);  // exact: a count, no tolerance
}
