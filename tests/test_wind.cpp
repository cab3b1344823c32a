// Tests of balsim::Wind and balsim::airspeed_B (SM 1081 §2.8, (2.8,1), (2.4,4)).
// Expected values are hand calculations from the tables and rotations written here.
#define BOOST_TEST_MODULE wind
#include <boost/test/unit_test.hpp>

#include "balsim/error.hpp"
#include "balsim/physics/wind.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

using balsim::Wind;
using balsim::WindSpec;

namespace {

// Component-wise tolerance 1e-12 m/s: one interpolation of values ≤ 30 m/s (a few ulp).
constexpr double kTol = 1e-12;

bool near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) {
  return (a - b).cwiseAbs().maxCoeff() <= tol;
}

WindSpec three_rows() {
  WindSpec s;
  s.alt_m = {0.0, 1000.0, 3000.0};
  s.w1_mps = {0.0, 10.0, 30.0};
  s.w2_mps = {5.0, 5.0, -5.0};
  s.w3_mps = {0.0, 1.0, 0.0};
  return s;
}

/// L_BI (2.2,2a) for Euler angles ψ, θ, φ, entry by entry as in the listing's A(i,j).
Eigen::Matrix3d L_BI(double psi, double theta, double phi) {
  const double cps = std::cos(psi), sps = std::sin(psi), cth = std::cos(theta),
               sth = std::sin(theta), cph = std::cos(phi), sph = std::sin(phi);
  Eigen::Matrix3d A;
  A << cth * cps, cth * sps, -sth,
       sph * sth * cps - sps * cph, sps * sth * sph + cps * cph, sph * cth,
       cps * cph * sth + sps * sph, sps * cph * sth - cps * sph, cph * cth;
  return A;
}

}  // namespace

BOOST_AUTO_TEST_CASE(linear_interpolation_between_rows) {
  const Wind w(three_rows());
  BOOST_TEST(!w.calm());
  // 500 m: halfway in [0, 1000]; 2000 m: halfway in [1000, 3000]; 2500 m: 3/4 of the way.
  BOOST_TEST(near(w.at_I(500.0), Eigen::Vector3d(5.0, 5.0, 0.5), kTol));
  BOOST_TEST(near(w.at_I(2000.0), Eigen::Vector3d(20.0, 0.0, 0.5), kTol));
  BOOST_TEST(near(w.at_I(2500.0), Eigen::Vector3d(25.0, -2.5, 0.25), kTol));
  // At the rows themselves, the tabulated values.
  BOOST_TEST(near(w.at_I(1000.0), Eigen::Vector3d(10.0, 5.0, 1.0), kTol));
  BOOST_TEST(near(w.at_I(3000.0), Eigen::Vector3d(30.0, -5.0, 0.0), kTol));
}

BOOST_AUTO_TEST_CASE(end_values_held_beyond_the_table) {
  const Wind w(three_rows());
  // Below the first row (a launch site below the lowest entry) and far above the last:
  // the end rows, not a linear extrapolation (which would give (-1, 5, -0.1) at -100 m).
  BOOST_TEST(near(w.at_I(-100.0), Eigen::Vector3d(0.0, 5.0, 0.0), kTol));
  BOOST_TEST(near(w.at_I(5000.0), Eigen::Vector3d(30.0, -5.0, 0.0), kTol));
  BOOST_TEST(near(w.at_I(80000.0), Eigen::Vector3d(30.0, -5.0, 0.0), kTol));
}

BOOST_AUTO_TEST_CASE(single_row_is_uniform_wind) {
  WindSpec s;
  s.alt_m = {2000.0};
  s.w1_mps = {-7.0};
  s.w2_mps = {3.0};
  s.w3_mps = {0.5};
  const Wind w(s);
  BOOST_TEST(!w.calm());
  for (double h : {-500.0, 0.0, 2000.0, 15000.0})
    BOOST_TEST(near(w.at_I(h), Eigen::Vector3d(-7.0, 3.0, 0.5), 0.0));
}

BOOST_AUTO_TEST_CASE(empty_and_zero_tables_are_calm) {
  const Wind none{WindSpec{}};
  BOOST_TEST(none.calm());
  BOOST_TEST(near(none.at_I(1234.0), Eigen::Vector3d::Zero(), 0.0));
  WindSpec z;
  z.alt_m = {0.0, 1000.0};
  z.w1_mps = {0.0, 0.0};
  z.w2_mps = {0.0, 0.0};
  z.w3_mps = {0.0, 0.0};
  BOOST_TEST(Wind(z).calm());
  z.w3_mps = {0.0, 0.1};
  BOOST_TEST(!Wind(z).calm());
}

BOOST_AUTO_TEST_CASE(airspeed_yawed_frame) {
  // ψ = 90°: x_B points along +y_I, y_B along −x_I. L_BI = [[0,1,0],[−1,0,0],[0,0,1]].
  // Wind 10 m/s along +x_I → L_BI·W = (0, −10, 0); ground velocity (100, 0, 0) in F_B
  // → airspeed (100, 10, 0): the wind from the vehicle's left gives β > 0.
  const Eigen::Matrix3d L = L_BI(std::numbers::pi / 2.0, 0.0, 0.0);
  // 1e-12: cos(π/2) ≈ 6e-17 times 10 m/s, plus rounding.
  const auto v = balsim::airspeed_B(L, Eigen::Vector3d(100.0, 0.0, 0.0),
                                    Eigen::Vector3d(10.0, 0.0, 0.0));
  BOOST_TEST(near(v, Eigen::Vector3d(100.0, 10.0, 0.0), 1e-12));
}

BOOST_AUTO_TEST_CASE(airspeed_pitched_and_yawed_frame) {
  // θ = 30°, ψ = 0: updraft W = (0, 0, −5) (z down). Column 3 of L_BI is (−sin θ, 0,
  // cos θ) → L_BI·W = (2.5, 0, −5·cos 30°) = (2.5, 0, −4.330127018922193);
  // V_B = (100, 0, 0) − that = (97.5, 0, 4.330127018922193): the updraft raises α.
  const double c30 = std::sqrt(3.0) / 2.0;
  const double pi = std::numbers::pi;
  auto v = balsim::airspeed_B(L_BI(0.0, pi / 6.0, 0.0), Eigen::Vector3d(100.0, 0.0, 0.0),
                              Eigen::Vector3d(0.0, 0.0, -5.0));
  // 1e-12 m/s: sin/cos of π/6 to ~1 ulp, times 5 m/s.
  BOOST_TEST(near(v, Eigen::Vector3d(97.5, 0.0, 5.0 * c30), 1e-12));
  // ψ = 90°, θ = 30°, φ = 0: rows of L_BI are (0, c30, −1/2), (−1, 0, 0), (0, 1/2, c30).
  // W = (10, 4, −2): L_BI·W = (4·c30 + 1, −10, 2 − 2·c30).
  // V_E,B = (50, 1, 2) → V_B = (49 − 4·c30, 11, 2·c30).
  v = balsim::airspeed_B(L_BI(pi / 2.0, pi / 6.0, 0.0), Eigen::Vector3d(50.0, 1.0, 2.0),
                         Eigen::Vector3d(10.0, 4.0, -2.0));
  BOOST_TEST(near(v, Eigen::Vector3d(49.0 - 4.0 * c30, 11.0, 2.0 * c30), 1e-12));
  // Still air: the airspeed is the ground velocity.
  const Eigen::Vector3d vg(30.0, -2.0, 1.0);
  BOOST_TEST(near(balsim::airspeed_B(L_BI(0.3, 0.2, 0.1), vg, Eigen::Vector3d::Zero()), vg, 0.0));
}

BOOST_AUTO_TEST_CASE(invalid_tables_and_altitudes) {
  WindSpec s = three_rows();
  s.w2_mps.pop_back();
  BOOST_CHECK_THROW(Wind{s}, balsim::InputError);  // lengths differ
  s = three_rows();
  s.alt_m = {0.0, 1000.0, 1000.0};
  BOOST_CHECK_THROW(Wind{s}, balsim::InputError);  // not strictly increasing
  s = three_rows();
  s.w1_mps[1] = std::numeric_limits<double>::infinity();
  BOOST_CHECK_THROW(Wind{s}, balsim::InputError);
  const Wind w(three_rows());
  BOOST_CHECK_THROW(w.at_I(std::numeric_limits<double>::quiet_NaN()), std::domain_error);
}

BOOST_AUTO_TEST_CASE(slope_is_the_segment_above_and_zero_where_held) {
  // dW/dh by hand from three_rows(): [0, 1000] m: (10, 0, 1)/1000; [1000, 3000] m: (20, −10, −1)/2000.
  const Wind w(three_rows());
  BOOST_TEST(near(w.slope_I(500.0), Eigen::Vector3d(0.01, 0.0, 0.001), kTol));
  BOOST_TEST(near(w.slope_I(1000.0), Eigen::Vector3d(0.01, -0.005, -0.0005), kTol));  // at a row: the piece above
  BOOST_TEST(near(w.slope_I(2999.0), Eigen::Vector3d(0.01, -0.005, -0.0005), kTol));
  BOOST_TEST(near(w.slope_I(3000.0), Eigen::Vector3d::Zero(), 0.0));  // held from the last row up
  BOOST_TEST(near(w.slope_I(-10.0), Eigen::Vector3d::Zero(), 0.0));   // held below the first
  BOOST_TEST(near(Wind(WindSpec{}).slope_I(100.0), Eigen::Vector3d::Zero(), 0.0));
  BOOST_CHECK_THROW(w.slope_I(std::numeric_limits<double>::quiet_NaN()), std::domain_error);
}
