// balsim — every ARKODE ERK table steps as its Butcher table says. SUNDIALS 6.4.1's ERKStep
// reuses f at a table's last stage as the next step's first stage whenever that stage has
// c = 1, also for the tables that are not FSAL (their last row of A is not b): Heun–Euler,
// Sayfy–Aburub, Verner 6(5), Fehlberg 7(8) and the five ARK ERKs were stepped as other methods
// (src/integrators/erk_integrator.cpp, fsal_safe_table; docs/integrators.md). The check: on
// y'' = −y with the step held at h = 0.1 (h_init = h_max, a tolerance loose enough never to
// reject), balsim's ERK must reach the state of the same table stepped here directly,
// y_{n+1} = y_n + h Σ b_i k_i, k_i = f(y_n + h Σ_j a_ij k_j), from ARKODE's own coefficients.
#define BOOST_TEST_MODULE erk_tables
#include <boost/test/unit_test.hpp>

#include <arkode/arkode_butcher_erk.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "balsim/integrators/erk_integrator.hpp"
#include "balsim/integrators/integrator.hpp"
#include "integrator_toys.hpp"

using namespace balsim;

namespace {

constexpr double kH = 0.1;
constexpr int kSteps = 100;

/// n steps of h of the table `name` on y'' = −y from (1, 0), done here.
std::array<double, 2> stepped_here(const std::string& name) {
  ARKodeButcherTable B = ARKodeButcherTable_LoadERKByName(("ARKODE_" + name).c_str());
  BOOST_REQUIRE(B != nullptr);
  const int s = B->stages;
  std::array<double, 2> y{1.0, 0.0};
  std::vector<std::array<double, 2>> k(s);
  for (int n = 0; n < kSteps; ++n) {
    for (int i = 0; i < s; ++i) {
      std::array<double, 2> Y = y;
      for (int j = 0; j < i; ++j)
        for (int c = 0; c < 2; ++c) Y[c] += kH * B->A[i][j] * k[j][c];
      k[i] = {Y[1], -Y[0]};
    }
    for (int i = 0; i < s; ++i)
      for (int c = 0; c < 2; ++c) y[c] += kH * B->b[i] * k[i][c];
  }
  ARKodeButcherTable_Free(B);
  return y;
}

/// ARKODE's table name for ours: "verner-8-5-6" → "VERNER_8_5_6" (SUNDIALS' enum spelling).
std::string arkode_name(const std::string& t) {
  std::string u;
  for (char ch : t) u += ch == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  if (u.rfind("ARK548L2SAB", 0) == 0) u.replace(0, 11, "ARK548L2SAb");
  return u;
}

}  // namespace

BOOST_AUTO_TEST_CASE(every_table_steps_as_its_butcher_table) {
  toys::Oscillator osc;
  for (const std::string& t : erk_table_names()) {
    if (t == "knoth-wolke-3-3") continue;  // no embedding: not an adaptive table (validate_erk_settings)
    BOOST_TEST_CONTEXT("table " << t) {
      Problem p = toys::make(osc, {1.0, 0.0}, kH * kSteps);
      IntegratorSettings s;
      s.kind = IntegratorKind::Erk;
      s.erk.table = t;
      // A local error estimate ≤ 1e-4 at h = 0.1 for every table here: tolerance 1 rejects none.
      s.erk.rtol = s.erk.atol = 1.0;
      s.erk.h_init = s.erk.h_max = kH;
      const auto r = integrate(p, s, {});
      BOOST_REQUIRE(r.status == Status::Ok);
      BOOST_TEST(r.stats.steps >= kSteps);
      const auto y = stepped_here(arkode_name(t));
      // Round-off of 100 steps of up to 13 stages in another summation order: ≲ 1e-13. A first
      // stage taken from the last stage's state (the fault) is off by 8e-12 (Fehlberg 7(8),
      // whose error is that small at h = 0.1) … 2e-2 (Heun–Euler).
      BOOST_TEST(std::abs(r.y_final[0] - y[0]) < 1e-12);
      BOOST_TEST(std::abs(r.y_final[1] - y[1]) < 1e-12);
    }
  }
}
