// Golden values of every shipped vehicle (and every case of the elevation sweep) with the default
// CVODE settings (Adams, rtol 1e-10, atol 1e-8): an unintended change of the model shows here,
// where the system-level tests that compare the model with itself cannot see it.
//
// What pins the numbers: the flights of commit a0b6d77 (the README's "Default vehicle, measured"
// figures for robot9 — range 5902.183 m, cross range 4125.486 m, apogee 12200.969 m at 49.07 s,
// flight time 117.957 s — and the README's vehicle table for the others), printed to 10
// significant digits. They are the model's own output, not an independent reference: this test
// guards against change, the closed-form tests guard correctness.
//
// Tolerances: the integration error of these runs is ≤ 2e-4 m in position anywhere on the
// trajectory (balsim converge, README) and ≤ 1e-5 s in the times; 1e-3 m and 1e-4 s leave room for
// another compiler's or libm's rounding (which moves results by ~1e-9 relative) and are 1000×
// below the smallest model changes that matter (removing the inertia-rate term İ·ω moves robot9's
// impact point by 1.6–5 m).
#define BOOST_TEST_MODULE golden_vehicles
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>

#include "balsim/io/vehicle_loader.hpp"
#include "balsim/sim/cases.hpp"
#include "balsim/sim/simulation.hpp"

using namespace balsim;

namespace {

struct Golden {
  const char* file;
  const char* case_name;  ///< "" for a file without cases
  double range_m, cross_range_m, apogee_m, apogee_time_s, flight_time_s, max_mach;
};

constexpr double kPosTol_m = 1e-3, kTimeTol_s = 1e-4, kMachTol = 1e-6;

void check(const Golden& g) {
  const CaseSet set = load_cases(std::string(BALSIM_SOURCE_DIR) + "/vehicles/" + g.file);
  const RunCase* c = nullptr;
  for (const auto& rc : set.cases)
    if (rc.name == g.case_name || (!set.named && std::string(g.case_name).empty())) c = &rc;
  BOOST_REQUIRE_MESSAGE(c != nullptr, "case " << g.case_name << " of " << g.file);
  const SixDof sys(c->vehicle);
  const FlightSummary s = simulate(sys, RunOptions{}).summary;
  BOOST_TEST_CONTEXT(g.file << " " << g.case_name) {
    BOOST_TEST(s.status == "ok");
    BOOST_TEST(std::abs(s.range_m - g.range_m) < kPosTol_m, s.range_m);
    BOOST_TEST(std::abs(s.cross_range_m - g.cross_range_m) < kPosTol_m, s.cross_range_m);
    BOOST_TEST(std::abs(s.apogee_m - g.apogee_m) < kPosTol_m, s.apogee_m);
    BOOST_TEST(std::abs(s.apogee_time_s - g.apogee_time_s) < kTimeTol_s, s.apogee_time_s);
    BOOST_TEST(std::abs(s.flight_time_s - g.flight_time_s) < kTimeTol_s, s.flight_time_s);
    BOOST_TEST(std::abs(s.max_mach - g.max_mach) < kMachTol, s.max_mach);  // Mach ~2: 5e-7 relative
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(robot9) {
  check({"robot9.yaml", "", 5902.18302, 4125.48594, 12200.9687, 49.0657294, 117.957047, 1.93964189});
}

BOOST_AUTO_TEST_CASE(mk66) {
  check({"mk66.yaml", "", 7656.92534, -1.69847572, 1798.5427, 15.9573617, 37.4170694, 2.09435897});
}

BOOST_AUTO_TEST_CASE(crv7_bats) {
  check({"crv7_bats.yaml", "", 9342.97614, -3.96677528, 7236.25558, 30.2458605, 80.5953373, 2.97825443});
}

BOOST_AUTO_TEST_CASE(mk66_elevation_sweep) {
  // cases.csv of the same commit (range, apogee, flight time, apogee time, max Mach); the cross
  // ranges from each case's summary.json.
  check({"mk66_elevation_sweep.yaml", "quadrant-30", 7656.92534, -1.69847572, 1798.54270, 15.9573617, 37.4170694,
         2.09435897});
  check({"mk66_elevation_sweep.yaml", "quadrant-45", 7779.13923, -1.7429154, 3182.73077, 21.0796091, 50.2569521,
         2.09050014});
  check({"mk66_elevation_sweep.yaml", "quadrant-60", 6587.72651, -1.48718408, 4520.56889, 25.3469784, 60.6614833,
         2.08750100});
  check({"mk66_elevation_sweep.yaml", "quadrant-45-crosswind", 7760.70344, 24.8689199, 3179.92092, 21.0659391, 50.2293977,
         2.09079135});
}
