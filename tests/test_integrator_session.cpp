// IntegratorSession / studies::FlightEngine: after the first flight on a session no SUNDIALS
// object is created, and every flight is bit-identical to a fresh simulate().
//
// "No object created" is counted, not inferred: this executable interposes the SUNDIALS
// constructors that CVODE, ARKODE and balsim call (context, serial vectors and clones, solver
// memories, nonlinear/linear solvers, dense matrix) — the dynamic linker resolves the libraries'
// own calls to these definitions (ENABLE_EXPORTS), which count and forward to the real ones.
#define BOOST_TEST_MODULE integrator_session
#include <boost/test/unit_test.hpp>

#include <dlfcn.h>

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <string>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/integrators/accuracy.hpp"
#include "balsim/integrators/session.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/sim/simulation.hpp"
#include "balsim/studies/flight_engine.hpp"

namespace {
std::atomic<long> g_created{0};

template <class F>
F real(const char* name) {
  static_assert(sizeof(F) == sizeof(void*));
  void* p = dlsym(RTLD_NEXT, name);
  if (p == nullptr) std::abort();
  F f;
  std::memcpy(&f, &p, sizeof f);
  return f;
}
}  // namespace

extern "C" {
int SUNContext_Create(void* comm, SUNContext* ctx) {
  ++g_created;
  static const auto f = real<int (*)(void*, SUNContext*)>("SUNContext_Create");
  return f(comm, ctx);
}
N_Vector N_VNew_Serial(sunindextype n, SUNContext ctx) {
  ++g_created;
  static const auto f = real<N_Vector (*)(sunindextype, SUNContext)>("N_VNew_Serial");
  return f(n, ctx);
}
N_Vector N_VClone(N_Vector w) {
  ++g_created;
  static const auto f = real<N_Vector (*)(N_Vector)>("N_VClone");
  return f(w);
}
// CVODE's difference-quotient dense Jacobian (BDF) wraps a matrix column in an empty vector
// header at every Jacobian evaluation, in a fresh run as in a reused one: counted apart.
std::atomic<long> g_empty_headers{0};
N_Vector N_VCloneEmpty(N_Vector w) {
  ++g_empty_headers;
  static const auto f = real<N_Vector (*)(N_Vector)>("N_VCloneEmpty");
  return f(w);
}
void* CVodeCreate(int lmm, SUNContext ctx) {
  ++g_created;
  static const auto f = real<void* (*)(int, SUNContext)>("CVodeCreate");
  return f(lmm, ctx);
}
void* ERKStepCreate(ARKRhsFn fn, realtype t0, N_Vector y0, SUNContext ctx) {
  ++g_created;
  static const auto f = real<void* (*)(ARKRhsFn, realtype, N_Vector, SUNContext)>("ERKStepCreate");
  return f(fn, t0, y0, ctx);
}
SUNNonlinearSolver SUNNonlinSol_FixedPoint(N_Vector y, int m, SUNContext ctx) {
  ++g_created;
  static const auto f = real<SUNNonlinearSolver (*)(N_Vector, int, SUNContext)>("SUNNonlinSol_FixedPoint");
  return f(y, m, ctx);
}
SUNMatrix SUNDenseMatrix(sunindextype m, sunindextype n, SUNContext ctx) {
  ++g_created;
  static const auto f = real<SUNMatrix (*)(sunindextype, sunindextype, SUNContext)>("SUNDenseMatrix");
  return f(m, n, ctx);
}
SUNLinearSolver SUNLinSol_Dense(N_Vector y, SUNMatrix a, SUNContext ctx) {
  ++g_created;
  static const auto f = real<SUNLinearSolver (*)(N_Vector, SUNMatrix, SUNContext)>("SUNLinSol_Dense");
  return f(y, a, ctx);
}
}

using namespace balsim;

namespace {

Vehicle robot9(double elevation_deg) {
  Vehicle v = load_vehicle_file(std::string(BALSIM_SOURCE_DIR) + "/vehicles/robot9.yaml").vehicle;
  v.launch.theta0_rad = elevation_deg * M_PI / 180.0;
  return v;
}

/// Every number a flight produces, compared bit for bit.
/// `rhs_slack`: ERKStepReInit evaluates f at the start a few more times than a fresh
/// ERKStepCreate (measured 2–3 per flight); those evaluations change no step (every other number
/// is compared exactly), so only the rhs count may exceed the fresh one, by at most that. So
/// may the root-function count (SolverStats::root_evals counts every call ARKODE makes: the
/// reused memory's first step evaluates g 2 more times on robot9), by the same slack.
void require_same(const FlightResult& a, const FlightResult& b, long rhs_slack = 0) {
  BOOST_REQUIRE_MESSAGE(a.summary.status == "ok", a.summary.status << ": " << a.summary.message);
  BOOST_REQUIRE(a.integration.status == b.integration.status);
  BOOST_REQUIRE_EQUAL(a.integration.message, b.integration.message);
  BOOST_REQUIRE(a.integration.t_final == b.integration.t_final);
  BOOST_REQUIRE(a.y_final == b.y_final);
  BOOST_REQUIRE_EQUAL(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    BOOST_REQUIRE_EQUAL(a.events[i].name, b.events[i].name);
    BOOST_REQUIRE(a.events[i].t_s == b.events[i].t_s);
    BOOST_REQUIRE(a.events[i].altitude_m == b.events[i].altitude_m);
  }
  BOOST_REQUIRE(a.rows == b.rows);
  const auto &sa = a.integration.stats, &sb = b.integration.stats;
  BOOST_REQUIRE_EQUAL(sa.steps, sb.steps);
  BOOST_TEST(sa.rhs_evals >= sb.rhs_evals);
  BOOST_TEST(sa.rhs_evals <= sb.rhs_evals + rhs_slack);
  BOOST_REQUIRE_EQUAL(sa.error_test_failures, sb.error_test_failures);
  BOOST_TEST(sa.root_evals >= sb.root_evals);
  BOOST_TEST(sa.root_evals <= sb.root_evals + rhs_slack);
  BOOST_REQUIRE_EQUAL(sa.restarts, sb.restarts);
}

void check_kind(RunOptions o, long rhs_slack = 0) {
  IntegratorSession session;
  // Three different flights in turn on one session, each against a fresh flight.
  int flight = 0;
  for (double elev : {80.0, 60.0, 80.0}) {
    const SixDof sys(robot9(elev));
    const FlightResult fresh = simulate(sys, o);
    const long before = g_created.load();
    const FlightResult reused = simulate(sys, o, &session);
    const long created = g_created.load() - before;
    BOOST_TEST_MESSAGE(integrator_name(o.integrator) << " elevation " << elev << ": " << created
                                                     << " SUNDIALS objects created");
    require_same(reused, fresh, rhs_slack);
    if (flight++ > 0) BOOST_TEST(created == 0);
  }
  // After the first flight: none.
  const SixDof sys(robot9(70.0));
  const long before = g_created.load();
  (void)simulate(sys, o, &session);
  BOOST_TEST(g_created.load() - before == 0);
  BOOST_TEST(session.steppers_created() == 1);
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_interposition_counts) {
  // Without it the "0 created" assertions below would hold vacuously: a fresh CVODE flight
  // must be seen to create its context, vectors and solver memory.
  RunOptions o;
  o.record_rows = false;
  const SixDof sys(robot9(80.0));
  const long before = g_created.load();
  (void)simulate(sys, o);
  BOOST_TEST(g_created.load() - before >= 5);  // context, y, dense, CVODE memory, its vectors
}

BOOST_AUTO_TEST_CASE(cvode_adams_reuses_and_matches) {
  RunOptions o;
  check_kind(o);
}

BOOST_AUTO_TEST_CASE(cvode_bdf_reuses_and_matches) {
  RunOptions o;
  o.cvode.method = CvodeSettings::Method::Bdf;
  o.cvode.rtol = 1e-8;  // BDF at the default 1e-10 is slow on this explicit problem; any setting will do
  o.cvode.atol = 1e-6;
  check_kind(o);
}

BOOST_AUTO_TEST_CASE(erk_with_atol_groups_reuses_and_matches) {
  RunOptions o;
  o.integrator = IntegratorKind::Erk;
  apply_accuracy(*accuracy_preset("dispersion"), o.cvode, o.erk);  // per-group atol: the SV path
  check_kind(o, 4);
}

BOOST_AUTO_TEST_CASE(rk4_reuses_and_matches) {
  RunOptions o;
  o.integrator = IntegratorKind::Rk4;
  o.rk4 = {0.002, 0.01, true};
  check_kind(o);
}

BOOST_AUTO_TEST_CASE(flight_engine_reuses_its_session) {
  RunOptions o;
  o.integrator = IntegratorKind::Erk;
  apply_accuracy(*accuracy_preset("dispersion"), o.cvode, o.erk);
  const studies::FlightEngine engine(o, 0.5);
  const studies::Outcome first = engine.fly(robot9(80.0));
  BOOST_REQUIRE_MESSAGE(first.ok(), first.status << ": " << first.reason);
  const long before = g_created.load();
  const studies::Outcome second = engine.fly(robot9(75.0));
  const studies::Outcome third = engine.fly(robot9(80.0));
  BOOST_TEST(g_created.load() - before == 0);
  BOOST_REQUIRE(third.ok());
  // The same vehicle flown again on the reused objects: the same outcome, bit for bit.
  BOOST_TEST(third.impact_x_m == first.impact_x_m);
  BOOST_TEST(third.impact_y_m == first.impact_y_m);
  BOOST_TEST(third.apogee_m == first.apogee_m);
  BOOST_TEST(second.impact_x_m != first.impact_x_m);  // a different flight really was flown
}

BOOST_AUTO_TEST_CASE(changed_settings_make_a_new_stepper) {
  IntegratorSession session;
  RunOptions o;
  o.record_rows = false;
  const SixDof sys(robot9(80.0));
  (void)simulate(sys, o, &session);
  o.cvode.rtol = 1e-8;
  const FlightResult fresh = simulate(sys, o);
  const FlightResult reused = simulate(sys, o, &session);
  BOOST_TEST(session.steppers_created() == 2);
  require_same(reused, fresh);
}
