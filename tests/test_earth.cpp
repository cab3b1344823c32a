// The Earth model (physics/earth.hpp): the WGS-84 normal gravity against its published values,
// closed forms of motion on the rotating Earth (a dropped body's eastward deflection, an
// inertially non-rotating body's apparent rotation), the Jacobi integral of a coasting point
// mass in vacuum, and the summary's geodetic impact point. The flat Earth behind the same seam
// is tested bit for bit by test_golden_vehicles.cpp and scripts/same-outputs.sh.
#define BOOST_TEST_MODULE earth
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/error.hpp"
#include "balsim/sim/simulation.hpp"
#include "closed_form_vehicles.hpp"

using namespace balsim;
using balsim::testing::inert_body;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kOmegaE = 7.292115e-5;  // WGS-84 ω_E [rad/s]

Vehicle on_wgs84(Vehicle v, double lat_deg, double lon_deg, double h0_m) {
  v.earth.model = EarthModel::Wgs84;
  v.earth.latitude_rad = lat_deg * kDeg;
  v.earth.longitude_rad = lon_deg * kDeg;
  v.launch.altitude_m = h0_m;
  v.sim.alt_stop_m = -h0_m - 100.0;  // below the ellipsoid: never reached in these flights
  return v;
}

RunOptions tight() {
  RunOptions o;
  o.integrator = IntegratorKind::Cvode;
  o.cvode.rtol = 1e-12;
  o.cvode.atol = 1e-10;
  return o;
}

Vec3 pos(const SixDof& s, const std::vector<double>& y) {
  const auto& L = s.layout();
  return {y[L.r_I], y[L.r_I + 1], y[L.r_I + 2]};
}
}  // namespace

BOOST_AUTO_TEST_CASE(normal_gravity_matches_the_published_wgs84_values) {
  // NIMA TR8350.2 (WGS-84), Table 3.4: γ_e = 9.7803253359, γ_p = 9.8321849378 m/s², printed to
  // 1e-10: one unit in that last digit is the tolerance (the rounding of the published table).
  for (auto [lat, gamma] : {std::pair{0.0, 9.7803253359}, std::pair{90.0, 9.8321849378}}) {
    Vehicle v = on_wgs84(inert_body(), lat, 10.0, 0.0);
    const Earth e(v.earth, v.gravity, v.launch);
    EarthPoint p;
    e.locate_wgs84(Vec3::Zero(), p);
    BOOST_TEST(std::abs(p.gravity_I.norm() - gamma) <= 1e-10, "lat " << lat << ": " << p.gravity_I.norm());
    // On the ellipsoid normal gravity is normal to it: along local down, i.e. z of the site's NED.
    BOOST_TEST(std::hypot(p.gravity_I.x(), p.gravity_I.y()) <= 1e-12 * gamma);
    BOOST_TEST(std::abs(p.altitude_m) <= 1e-8);  // the origin is on the ellipsoid (round-off of ~6e6 m)
  }
}

BOOST_AUTO_TEST_CASE(dropped_body_drifts_east_by_one_third_omega_g_t_cubed_cos_latitude) {
  // Vacuum (no aerodynamic coefficients), dropped from rest relative to the Earth at 45° N,
  // 1000 m above the ellipsoid. The Coriolis term −2 Ω × v with v ≈ (0, 0, g t) (NED) gives
  // ÿ_E = 2 ω g t cos λ, y_E = ω g t³ cos λ / 3; normal gravity has no east component.
  const double lat = 45.0, T = 10.0;
  Vehicle v = on_wgs84(inert_body(), lat, 0.0, 1000.0);
  v.sim.t_stop_s = T;
  const SixDof sys(v);
  const FlightResult r = simulate(sys, tight());
  BOOST_REQUIRE(r.summary.status == "time_limit");
  const Vec3 rT = pos(sys, r.y_final);
  EarthPoint p0;
  sys.earth().locate_wgs84(Vec3::Zero(), p0);
  const double g = p0.gravity_I.norm();
  const double expect = kOmegaE * g * T * T * T * std::cos(lat * kDeg) / 3.0;
  // Neglected: g's growth over the 490-m fall (relative 1.5e-4 at the bottom, ~1e-4 on the
  // mean), the O(ω²) terms (ω t ≈ 7e-4 relative): 3e-4 relative covers them with margin.
  BOOST_TEST(std::abs(rT.y() - expect) <= 3e-4 * expect, "east " << rT.y() << " expected " << expect);
  // The same drop on the flat Earth does not drift at all (the deflection is the rotating Earth's).
  Vehicle f = inert_body();
  f.launch.altitude_m = 1000.0;
  f.sim.alt_stop_m = -2000.0;
  f.sim.t_stop_s = T;
  const SixDof flat(f);
  BOOST_TEST(pos(flat, simulate(flat, tight()).y_final).y() == 0.0);
  // The summary's geodesic runs from the site to the foot of the end point: ≈ the east drift
  // (the foot of a point 510 m up is a/(a+h) ≈ 1 − 8e-5 closer; the north drift of the plumb
  // line's curvature is below 1e-4 m), azimuth ≈ 90° up to the O(ω² g T⁴) southward term:
  // its angle against the east drift is ≈ 3 ω T / cos λ (3e-3 rad here), the tolerance.
  BOOST_REQUIRE(r.summary.geodetic.has_value());
  BOOST_TEST(std::abs(r.summary.geodetic->geodesic_range_m - expect) <= 1e-3 * expect);
  BOOST_TEST(std::abs(r.summary.geodetic->geodesic_azimuth_rad - 90.0 * kDeg) <=
             3.0 * kOmegaE * T / std::cos(lat * kDeg));
}

BOOST_AUTO_TEST_CASE(jacobi_integral_is_conserved_for_a_coasting_point_mass_in_vacuum) {
  // In the Earth-fixed frame the Coriolis force does no work and gravity + centrifugal has the
  // potential U: J = ½|v|² − U is constant. A 1-km/s shot at 45° elevation towards the NE from
  // 30° N, 60 s, on both gravity models. CVODE at rtol 1e-12 keeps position and velocity to
  // ~1e-6 m and ~1e-8 m/s: J to ~g·1e-6 + v·1e-8 ≈ 2e-5 m²/s²; 1e-4 m²/s² (2e-10 of ½v²) allows that.
  for (EarthGravity model : {EarthGravity::Normal, EarthGravity::J2}) {
    Vehicle v = on_wgs84(inert_body(), 30.0, 20.0, 100.0);
    v.earth.gravity = model;
    v.launch.theta0_rad = 45.0 * kDeg;
    v.launch.psi0_rad = 45.0 * kDeg;
    v.launch.u0_mps = 1000.0;
    v.sim.t_stop_s = 60.0;
    const SixDof sys(v);
    const FlightResult r = simulate(sys, tight());
    BOOST_REQUIRE(r.summary.status == "time_limit");
    const std::size_t ix = trajectory_column("x"), ivx = trajectory_column("vx");
    double jmin = 1e300, jmax = -1e300;
    for (const auto& row : r.rows) {
      const Vec3 rI(row[ix], row[ix + 1], row[ix + 2]), vI(row[ivx], row[ivx + 1], row[ivx + 2]);
      const double J = 0.5 * vI.squaredNorm() - sys.earth().potential(rI);
      jmin = std::min(jmin, J);
      jmax = std::max(jmax, J);
    }
    BOOST_TEST(r.rows.size() > 100u);
    BOOST_TEST(jmax - jmin <= 1e-4, "gravity " << static_cast<int>(model) << ": J varies by " << jmax - jmin);
  }
}

BOOST_AUTO_TEST_CASE(inertially_still_body_turns_at_minus_omega_relative_to_the_earth) {
  // Torque-free (no aerodynamics), its inertial rate zero at t = 0 (relative rate −L_BI Ω_I):
  // it keeps its inertial attitude, so relative to the Earth-fixed F_I every body axis turns
  // about Ω by −ω_E t. 60 s (a fall from 20 km): 4.4e-3 rad of turn, checked to 1e-10 rad (rtol 1e-12 on the
  // attitude state). General (asymmetric inertia: the ΔM term of the header matters) and
  // non-rolling (F_B' rates with the spin p) formulations.
  for (Formulation form : {Formulation::General, Formulation::Nonrolling}) {
    Vehicle v = on_wgs84(inert_body(), 40.0, 0.0, 20000.0);
    v.sim.formulation = form;
    if (form == Formulation::General) {
      v.airframe.iyy_kgm2 = 1.0;
      v.airframe.izz_kgm2 = 2.5;
    }
    v.launch.theta0_rad = 30.0 * kDeg;
    v.launch.psi0_rad = 70.0 * kDeg;
    v.launch.phi0_rad = 10.0 * kDeg;
    const Mat3 L_BI0 = dcm_BI({v.launch.phi0_rad, v.launch.theta0_rad, v.launch.psi0_rad});
    const Earth e(v.earth, v.gravity, v.launch);
    const Vec3 w0 = -(L_BI0 * e.omega_I());
    v.launch.p0_radps = w0.x();
    v.launch.q0_radps = w0.y();
    v.launch.r0_radps = w0.z();
    const double T = 60.0;
    v.sim.t_stop_s = T;
    const SixDof sys(v);
    const FlightResult r = simulate(sys, tight());
    BOOST_REQUIRE(r.summary.status == "time_limit");
    FlightPoint fp;
    Branch b;
    b.mode = r.integration.mode_final;
    sys.evaluate(T, r.y_final, b, fp);
    const Eigen::AngleAxisd turn(-kOmegaE * T, e.omega_I().normalized());
    const Mat3 expect = L_BI0 * turn.toRotationMatrix().transpose();  // L_BI(T) = L_BI(0) R(−ωT)ᵀ
    BOOST_TEST((fp.L_BI - expect).cwiseAbs().maxCoeff() <= 1e-10, "formulation " << static_cast<int>(form));
    // The rate relative to the Earth stays −L_BI Ω_I (inertial rate zero).
    BOOST_TEST((fp.w_B + fp.L_BI * e.omega_I()).norm() <= 1e-12);  // 1e-8 of ω_E
  }
}

BOOST_AUTO_TEST_CASE(bad_launch_site_is_an_input_error) {
  Vehicle v = on_wgs84(inert_body(), 91.0, 0.0, 0.0);
  BOOST_CHECK_THROW(SixDof{v}, InputError);
}
