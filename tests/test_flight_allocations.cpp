// studies::FlightEngine: a dispersed flight allocates nothing after the first, and its outcome
// is bit-identical to a fresh SixDof + simulate() of the same vehicle.
//
// "Nothing" is counted, not inferred: this executable replaces the global operator new
// (tests/counting_new.hpp) and counts the calls made only around fly(v, out).
// BALSIM_ALLOC_TRACE=1 in the environment prints the stack of each counted allocation.
#define BOOST_TEST_MODULE flight_allocations
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>

#include "counting_new.hpp"

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/integrators/accuracy.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/sim/simulation.hpp"
#include "balsim/studies/flight_engine.hpp"

using balsim::testing::allocations_in;

using namespace balsim;
using studies::FlightEngine;
using studies::Outcome;

namespace {

/// Operator-new calls made by fly(v, out).
long news_in_fly(const FlightEngine& engine, const Vehicle& v, Outcome& out) {
  return allocations_in([&] { engine.fly(v, out); });
}

Vehicle load(const char* name) {
  Vehicle v = load_vehicle_file(std::string(BALSIM_SOURCE_DIR) + "/vehicles/" + name + ".yaml").vehicle;
  // A wind profile (none in the shipped files), so that dispersed wind values are flown.
  v.wind.alt_m = {0.0, 2000.0, 8000.0};
  v.wind.w1_mps = {2.0, 6.0, 12.0};
  v.wind.w2_mps = {-1.0, 3.0, 5.0};
  v.wind.w3_mps = {0.0, 0.0, 0.0};
  // And a non-standard day (percentage deviations), so that dispersed deviations are flown.
  v.atmosphere.dev_alt_m = {0.0, 5000.0, 20000.0};
  v.atmosphere.dev_temperature_pct = {1.0, -2.0, 0.5};
  v.atmosphere.dev_pressure_pct = {0.5, 1.0, -1.0};
  return v;
}

/// Dispersed copy k of `base`: several scalar fields changed, the shape (stages, tables) not.
Vehicle dispersed(const Vehicle& base, int k) {
  Vehicle v = base;
  const double f = 1.0 + 0.01 * k;
  v.airframe.mass_kg *= f;
  v.airframe.cg.x_m *= 1.0 + 0.002 * k;
  for (auto& m : v.motor_types) m.thrust_factor *= 1.0 - 0.005 * k;
  v.launch.theta0_rad -= 0.01 * k;
  v.wind.w1_mps[1] += 0.7 * k;
  v.wind.w2_mps[2] -= 0.4 * k;
  v.atmosphere.dev_temperature_pct[1] += 0.3 * k;
  v.atmosphere.dev_pressure_pct[0] -= 0.2 * k;
  return v;
}

/// Are a and b the same double (NaN equals NaN: a stage that did not burn out)?
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

/// The engine's outcome against a fresh SixDof(v) + simulate() of the same vehicle, on every
/// double with == (no tolerance: the engine must change no bit).
void require_fresh(const Outcome& o, const Vehicle& v, const RunOptions& opt, double az) {
  RunOptions fresh_opt = opt;
  fresh_opt.record_rows = false;  // as the engine flies it
  std::string status, reason;
  FlightSummary s;
  try {
    const SixDof sys(v);
    s = simulate(sys, fresh_opt).summary;
    status = s.status;
    reason = status == "ok" ? "" : status == "time_limit" ? "the time limit ended the flight before impact" : s.message;
  } catch (const InputError& e) {
    status = "invalid";
    reason = e.what();
  }
  BOOST_REQUIRE_EQUAL(o.status, status);
  BOOST_REQUIRE_EQUAL(o.reason, reason);
  if (status == "invalid") return;
  BOOST_TEST(o.impact_x_m == s.range_m);
  BOOST_TEST(o.impact_y_m == s.cross_range_m);
  BOOST_TEST(o.downrange_m == s.range_m * std::cos(az) + s.cross_range_m * std::sin(az));
  BOOST_TEST(o.crossrange_m == -s.range_m * std::sin(az) + s.cross_range_m * std::cos(az));
  BOOST_TEST(o.ground_range_m == std::hypot(s.range_m, s.cross_range_m));
  BOOST_TEST(o.apogee_m == s.apogee_m);
  BOOST_TEST(o.flight_time_s == s.flight_time_s);
  BOOST_TEST(o.impact_speed_mps == s.impact_speed_mps);
  BOOST_TEST(o.max_mach == s.max_mach);
  BOOST_TEST(o.max_qbar_pa == s.max_qbar_pa);
  BOOST_REQUIRE_EQUAL(o.burnout_speed_mps.size(), s.stages.size());
  for (std::size_t i = 0; i < s.stages.size(); ++i)
    BOOST_TEST(same(o.burnout_speed_mps[i], s.stages[i].burnout_speed_mps.value_or(std::nan(""))));
}

RunOptions options(IntegratorKind kind, const char* erk_table = nullptr) {
  RunOptions o;
  o.integrator = kind;
  // The dispersion preset for the adaptive methods (ERK: its Cash–Karp table), the dispersion
  // runner's setting; RK4 at the vehicle files' steps.
  if (kind != IntegratorKind::Rk4) apply_accuracy(*accuracy_preset("dispersion"), o.cvode, o.erk);
  if (erk_table != nullptr) o.erk.table = erk_table;
  return o;
}

void check(const char* vehicle, IntegratorKind kind, const char* erk_table = nullptr) {
  BOOST_TEST_CONTEXT(vehicle << ", " << integrator_name(kind) << (erk_table ? erk_table : "")) {
    const Vehicle base = load(vehicle);
    const RunOptions opt = options(kind, erk_table);
    const double az = base.launch.psi0_rad;
    const FlightEngine engine(opt, az);
    Outcome out;
    engine.fly(base, out);  // the first flight: allocates the engine's storage
    BOOST_REQUIRE_MESSAGE(out.ok(), out.status << ": " << out.reason);
    require_fresh(out, base, opt, az);
    double first_x = out.impact_x_m;
    for (int k = 1; k <= 5; ++k) {
      const Vehicle v = dispersed(base, k);
      const long news = news_in_fly(engine, v, out);
      BOOST_TEST(news == 0, "dispersed flight " << k << ": " << news << " allocations");
      BOOST_REQUIRE_MESSAGE(out.ok(), out.status << ": " << out.reason);
      BOOST_TEST(out.impact_x_m != first_x);  // a different flight really was flown
      require_fresh(out, v, opt, az);
    }
    // An invalid vehicle in the middle (it allocates: the error message), then a good one.
    Vehicle bad = dispersed(base, 2);
    bad.airframe.mass_kg = -1.0;
    engine.fly(bad, out);
    BOOST_TEST(out.status == "invalid");
    require_fresh(out, bad, opt, az);
    const Vehicle after = dispersed(base, 3);
    BOOST_TEST(news_in_fly(engine, after, out) == 0, "the flight after an invalid vehicle");
    require_fresh(out, after, opt, az);
    // A stage that fails (never ignites): fewer time events, the same storage. (Not on the
    // non-rolling crv7_bats: a full pair left with the other burnt out is not axisymmetric, an
    // invalid vehicle for that formulation — the invalid case above.)
    if (base.sim.formulation != Formulation::Nonrolling) {
      Vehicle failed = dispersed(base, 4);
      failed.stages.back().failed = true;
      BOOST_TEST(news_in_fly(engine, failed, out) == 0, "a failed stage: " << out.status << " " << out.reason);
      BOOST_TEST(out.status != "invalid");
      require_fresh(out, failed, opt, az);
    }
    // A flight that fails (forces overflow in a wind rising to 1e300 m/s: status model_range,
    // a message: it may allocate), then a good one.
    Vehicle blowup = dispersed(base, 1);
    blowup.wind.w1_mps[1] = 1e300;
    engine.fly(blowup, out);
    BOOST_TEST(!out.ok());
    require_fresh(out, blowup, opt, az);
    const Vehicle last = dispersed(base, 5);
    BOOST_TEST(news_in_fly(engine, last, out) == 0, "the flight after a failed flight");
    BOOST_REQUIRE(out.ok());
    require_fresh(out, last, opt, az);
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_counter_counts) {
  // Without it every "0" below would hold vacuously: a fresh engine's first flight allocates
  // its system, problem and result.
  const FlightEngine engine(options(IntegratorKind::Cvode), 0.0);
  Outcome out;
  BOOST_TEST(news_in_fly(engine, load("mk66"), out) > 10);
}

BOOST_AUTO_TEST_CASE(robot9_cvode) { check("robot9", IntegratorKind::Cvode); }
BOOST_AUTO_TEST_CASE(robot9_erk) { check("robot9", IntegratorKind::Erk); }
BOOST_AUTO_TEST_CASE(robot9_rk4) { check("robot9", IntegratorKind::Rk4); }
// ERK with `balsim run`'s default table (Dormand–Prince) instead of the preset's Cash–Karp.
BOOST_AUTO_TEST_CASE(robot9_erk_dormand_prince) { check("robot9", IntegratorKind::Erk, ErkSettings{}.table.c_str()); }
BOOST_AUTO_TEST_CASE(mk66_cvode) { check("mk66", IntegratorKind::Cvode); }
BOOST_AUTO_TEST_CASE(mk66_erk) { check("mk66", IntegratorKind::Erk); }
BOOST_AUTO_TEST_CASE(mk66_rk4) { check("mk66", IntegratorKind::Rk4); }
BOOST_AUTO_TEST_CASE(crv7_bats_cvode) { check("crv7_bats", IntegratorKind::Cvode); }
BOOST_AUTO_TEST_CASE(crv7_bats_erk) { check("crv7_bats", IntegratorKind::Erk); }
BOOST_AUTO_TEST_CASE(crv7_bats_rk4) { check("crv7_bats", IntegratorKind::Rk4); }
