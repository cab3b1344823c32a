// Tests of balsim::Gravity (SM 1081 (2.9,5–6)): against the gravity column of the
// published standard-atmosphere rows in tests/data/us1976_table.csv and hand values.
#define BOOST_TEST_MODULE gravity
#include <boost/test/unit_test.hpp>

#include "balsim/error.hpp"
#include "balsim/physics/gravity.hpp"
#include "us1976_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

using balsim::Gravity;
using balsim::GravityModel;
using balsim::GravitySpec;

namespace {
bool close_rel(double x, double ref, double rel) {
  return std::fabs(x - ref) <= rel * std::fabs(ref);
}
}  // namespace

BOOST_AUTO_TEST_CASE(inverse_square_matches_table_gravity_column) {
  // The table's g = g0·(r0/(r0 + h))² with g0 = 9.80665 m/s², r0 = 6 356 766 m (the
  // GravitySpec defaults), printed to 5 significant figures: tolerance half a unit of
  // the 5th figure.
  const Gravity g(GravitySpec{});
  const auto rows = balsim_test::read_us1976_table();
  BOOST_REQUIRE_EQUAL(rows.size(), 21u);
  double worst = 0.0;
  for (const auto& r : rows) {
    BOOST_TEST_CONTEXT("h = " << r.exact_h_m) {
      const double tol = balsim_test::half_unit(r.g_mps2, 5);
      const double err = std::fabs(g.at(r.exact_h_m) - r.g_mps2);
      BOOST_TEST(err <= tol, "got " << g.at(r.exact_h_m) << ", table " << r.g_mps2);
      worst = std::max(worst, err / tol);
    }
  }
  BOOST_TEST_MESSAGE("gravity vs table: worst error = " << worst << " of the printed half-unit");
}

BOOST_AUTO_TEST_CASE(inverse_square_hand_values) {
  GravitySpec s;
  s.g0_mps2 = 9.80665;
  s.r_earth_m = 6356766.0;
  const Gravity g(s);
  const double rE = s.r_earth_m, g0 = s.g0_mps2;
  // Exact identities of g0·(rE/(rE+h))²; 1e-15 relative allows a few ulp of rounding.
  BOOST_TEST(g.at(0.0) == g0);
  BOOST_TEST(close_rel(g.at(rE * (std::sqrt(2.0) - 1.0)), g0 / 2.0, 1e-15));
  BOOST_TEST(close_rel(g.at(rE), g0 / 4.0, 1e-15));
  BOOST_TEST(close_rel(g.at(-rE / 2.0), 4.0 * g0, 1e-15));
  BOOST_TEST(close_rel(g.at(2.0 * rE), g0 / 9.0, 1e-15));
}

BOOST_AUTO_TEST_CASE(report_constants_hand_value) {
  // The report's g0 = 9.80667 m/s², rE = 6.3567658e6 m at h = 10 km:
  // bc -l gives 9.775888379144 m/s²; 1e-12 relative for the 13-digit reference.
  GravitySpec s;
  s.g0_mps2 = 9.80667;
  s.r_earth_m = 6.3567658e6;
  BOOST_TEST(close_rel(Gravity(s).at(10000.0), 9.775888379144, 1e-12));
}

BOOST_AUTO_TEST_CASE(constant_model) {
  GravitySpec s;
  s.model = GravityModel::Constant;
  s.g0_mps2 = 9.81;
  const Gravity g(s);
  BOOST_TEST(g.at(0.0) == 9.81);
  BOOST_TEST(g.at(50000.0) == 9.81);
  BOOST_TEST(g.at(-3000.0) == 9.81);
}

BOOST_AUTO_TEST_CASE(domain_and_input_errors) {
  const Gravity g(GravitySpec{});
  BOOST_CHECK_THROW(g.at(-6356766.0), std::domain_error);
  BOOST_CHECK_THROW(g.at(std::numeric_limits<double>::quiet_NaN()), std::domain_error);
  BOOST_CHECK_THROW(g.at(std::numeric_limits<double>::infinity()), std::domain_error);
  GravitySpec s;
  s.g0_mps2 = 0.0;
  BOOST_CHECK_THROW(Gravity{s}, balsim::InputError);
  s = GravitySpec{};
  s.r_earth_m = -1.0;
  BOOST_CHECK_THROW(Gravity{s}, balsim::InputError);
  s.r_earth_m = std::numeric_limits<double>::quiet_NaN();
  BOOST_CHECK_THROW(Gravity{s}, balsim::InputError);
}
