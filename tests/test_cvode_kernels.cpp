// balsim — the compiled-in serial N_Vector kernels (src/integrators/fast_nvector.hpp) give
// bit-identical results to SUNDIALS' own: every recorded state, every event, every counter.
#define BOOST_TEST_MODULE cvode_kernels
#include <boost/test/unit_test.hpp>

#include <cstring>
#include <string>
#include <vector>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/integrators/cvode_integrator.hpp"
#include "balsim/integrators/accuracy.hpp"
#include "balsim/io/vehicle_loader.hpp"
#include "balsim/sim/simulation.hpp"
#include "integrator_toys.hpp"

using namespace balsim;
using toys::Captured;

namespace {

/// Same bits (so +0 ≠ −0 and a NaN equals itself).
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void same_stats(const SolverStats& a, const SolverStats& b) {
  BOOST_TEST(a.steps == b.steps);
  BOOST_TEST(a.rhs_evals == b.rhs_evals);
  BOOST_TEST(a.error_test_failures == b.error_test_failures);
  BOOST_TEST(a.nonlinear_iterations == b.nonlinear_iterations);
  BOOST_TEST(a.nonlinear_convergence_failures == b.nonlinear_convergence_failures);
  BOOST_TEST(a.root_evals == b.root_evals);
  BOOST_TEST(a.restarts == b.restarts);
  BOOST_TEST(a.max_projection == b.max_projection);
}

CvodeSettings settings(bool stock, CvodeSettings::Method m = CvodeSettings::Method::Adams, double rtol = 1e-10) {
  CvodeSettings s;
  s.method = m;
  s.rtol = rtol;
  s.stock_vector_kernels = stock;
  return s;
}

}  // namespace

BOOST_AUTO_TEST_CASE(toy_problems_are_bit_identical_with_stock_kernels) {
  // Adams with a silent breakpoint and a state event with a handler (restarts), and BDF
  // (dense linear solver) on a stiff problem.
  toys::LauncherRocket rocket;
  Problem p = toys::make(rocket, {0.0, 0.0}, 20.0);
  p.sample_dt = 0.25;
  p.time_events.push_back({rocket.t_ign, "ignition", false, {}});
  p.time_events.push_back({rocket.t_bo, "", false, {}});
  p.state_events.push_back({"apogee", Direction::Rising,
                            [](double, ConstVec y, const Branch&) { return y[1]; }, false,
                            [](double, Vec y, int&) { y[1] = 0.0; }});
  toys::StiffLinear stiff;
  Problem q = toys::make(stiff, {2.0, 1.0}, 10.0);
  q.sample_dt = 0.5;
  for (const auto& [prob, method] : {std::pair{&p, CvodeSettings::Method::Adams},
                                     std::pair{&q, CvodeSettings::Method::Bdf}}) {
    std::vector<Captured> ra, rb;
    const auto a = integrate_cvode(*prob, settings(true, method), toys::capture(ra));
    const auto b = integrate_cvode(*prob, settings(false, method), toys::capture(rb));
    BOOST_TEST(a.status == b.status);
    BOOST_TEST(same_bits(a.y_final, b.y_final));
    same_stats(a.stats, b.stats);
    BOOST_REQUIRE(ra.size() == rb.size());
    for (std::size_t i = 0; i < ra.size(); ++i) {
      BOOST_TEST(ra[i].t == rb[i].t);
      BOOST_TEST(same_bits(ra[i].y, rb[i].y));
    }
  }
}

BOOST_AUTO_TEST_CASE(vehicle_flights_are_bit_identical_with_stock_kernels) {
  for (const char* name : {"mk66", "robot9", "crv7_bats"}) {
    BOOST_TEST_CONTEXT(name) {
      const SixDof sys(load_vehicle(std::string(BALSIM_SOURCE_DIR) + "/vehicles/" + name + ".yaml"));
      RunOptions o;
      o.cvode = settings(true);
      const FlightResult a = simulate(sys, o);
      o.cvode = settings(false);
      const FlightResult b = simulate(sys, o);
      BOOST_TEST(a.summary.status == "ok");
      BOOST_TEST(a.summary.status == b.summary.status);
      same_stats(a.integration.stats, b.integration.stats);
      BOOST_REQUIRE(a.rows.size() == b.rows.size());
      std::size_t differing = 0;
      for (std::size_t i = 0; i < a.rows.size(); ++i)
        if (!same_bits(a.rows[i], b.rows[i]) || a.row_event[i] != b.row_event[i]) ++differing;
      BOOST_TEST(differing == 0u);
    }
  }
}

BOOST_AUTO_TEST_CASE(erk_flights_are_bit_identical_with_stock_kernels) {
  // ERKStep calls N_VLinearCombination for every stage, solution and interpolation (the one
  // fused operation the kernels set): Dormand–Prince and Cash–Karp at the dispersion and the
  // reference tolerances, with rows (dense output at every sample) and without.
  for (const char* name : {"mk66", "robot9", "crv7_bats"})
    for (const char* table : {"dormand-prince-7-4-5", "cash-karp-6-4-5"})
      for (double rtol : {1e-5, 1e-9})
        for (bool rows : {true, false}) {
          BOOST_TEST_CONTEXT(name << " " << table << " rtol " << rtol << " rows " << rows) {
            const SixDof sys(load_vehicle(std::string(BALSIM_SOURCE_DIR) + "/vehicles/" + name + ".yaml"));
            RunOptions o;
            o.integrator = IntegratorKind::Erk;
            o.record_rows = rows;
            o.erk.table = table;
            o.erk.rtol = rtol;
            o.erk.atol_groups = kToleranceGroupSizes.scaled(rtol);
            o.erk.stock_vector_kernels = true;
            const FlightResult a = simulate(sys, o);
            o.erk.stock_vector_kernels = false;
            const FlightResult b = simulate(sys, o);
            BOOST_TEST(a.summary.status == "ok");
            BOOST_TEST(a.summary.status == b.summary.status);
            same_stats(a.integration.stats, b.integration.stats);
            BOOST_TEST(same_bits(a.integration.y_final, b.integration.y_final));
            BOOST_REQUIRE(a.rows.size() == b.rows.size());
            std::size_t differing = 0;
            for (std::size_t i = 0; i < a.rows.size(); ++i)
              if (!same_bits(a.rows[i], b.rows[i]) || a.row_event[i] != b.row_event[i]) ++differing;
            BOOST_TEST(differing == 0u);
          }
        }
}
