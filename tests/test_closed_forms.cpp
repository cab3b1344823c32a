// Closed-form checks of the whole 6-DOF chain (model + rhs + CVODE + events):
// vacuum parabola, Tsiolkovsky burn, torque-free rotation invariants, rail events.
#define BOOST_TEST_MODULE closed_forms
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/integrators/cvode_integrator.hpp"
#include "balsim/sim/simulation.hpp"
#include "closed_form_vehicles.hpp"

using namespace balsim;
using balsim::testing::kPi;

namespace {

RunOptions tight_cvode() {
  RunOptions o;
  o.cvode.rtol = 1e-13;
  o.cvode.atol = 1e-12;
  return o;
}

const EventRecord* find_event(const FlightResult& r, const std::string& name) {
  for (const auto& e : r.events)
    if (e.name == name) return &e;
  return nullptr;
}

}  // namespace

BOOST_AUTO_TEST_CASE(vacuum_parabola_constant_gravity) {
  // No aerodynamic coefficients → no aerodynamic force; constant g: the cg flies a parabola.
  Vehicle v = balsim::testing::inert_body();
  const double V0 = 300.0, th = 40.0 * kPi / 180.0, g = v.gravity.g0_mps2;
  v.launch.u0_mps = V0;
  v.launch.theta0_rad = th;
  const SixDof sys(v);
  const FlightResult r = simulate(sys, tight_cvode());
  BOOST_REQUIRE_EQUAL(r.summary.status, "ok");
  const double Vz = V0 * std::sin(th), Vx = V0 * std::cos(th);
  const double t_ap = Vz / g, h_ap = Vz * Vz / (2 * g), t_f = 2 * Vz / g, range = Vx * t_f;
  // rtol 1e-13 over ~40 s gives ~1e-11 relative global error; 1e-9 leaves a margin of 100.
  BOOST_TEST(r.summary.apogee_time_s == t_ap, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(r.summary.apogee_above_launch_m == h_ap, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(r.summary.flight_time_s == t_f, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(r.summary.range_m == range, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(std::abs(r.summary.cross_range_m) < 1e-9);
  // Event times to 1e-9 s absolute (the requirement for located events).
  BOOST_TEST(std::abs(find_event(r, "apogee")->t_s - t_ap) < 1e-9);
  BOOST_TEST(std::abs(find_event(r, "termination")->t_s - t_f) < 1e-9);
  BOOST_TEST(r.summary.impact_speed_mps == V0, boost::test_tools::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(vacuum_parabola_rk4_is_exact_for_quadratics) {
  // The translational solution is a polynomial of degree 2 in t, which classic RK4 integrates
  // exactly; only round-off and the event location (to 1e-12 s) remain.
  Vehicle v = balsim::testing::inert_body();
  const double V0 = 250.0, th = 60.0 * kPi / 180.0, g = v.gravity.g0_mps2;
  v.launch.u0_mps = V0;
  v.launch.theta0_rad = th;
  const SixDof sys(v);
  RunOptions o;
  o.integrator = IntegratorKind::Rk4;
  o.rk4 = {0.01, 0.05, true};
  const FlightResult r = simulate(sys, o);
  const double t_f = 2 * V0 * std::sin(th) / g;
  BOOST_TEST(std::abs(r.summary.flight_time_s - t_f) < 1e-9);
  BOOST_TEST(r.summary.range_m == V0 * std::cos(th) * t_f, boost::test_tools::tolerance(1e-10));
}

BOOST_AUTO_TEST_CASE(tsiolkovsky_vertical_burn_in_vacuum) {
  // Vertical (θ = 90°: fine with quaternions) constant-thrust burn, no aerodynamics, constant g:
  // v_b = Isp g0 ln(m0/m1) − g t_b, and the mass drops by exactly the propellant loaded.
  Vehicle v = balsim::testing::inert_body(20.0);
  const double T = 2000.0, tb = 3.0, isp = 220.0, g = v.gravity.g0_mps2;
  balsim::testing::add_constant_motor(v, T, tb, isp);
  v.launch.theta0_rad = kPi / 2;
  v.sim.t_stop_s = tb;
  const SixDof sys(v);
  const FlightResult r = simulate(sys, tight_cvode());
  const double mprop = T * tb / (isp * kIspG0);
  const double m0 = r.summary.initial_mass_kg, m1 = m0 - mprop;
  const double vb = isp * kIspG0 * std::log(m0 / m1) - g * tb;
  const auto& st = r.summary.stages.at(1);
  BOOST_REQUIRE(st.burnout_speed_mps.has_value());
  // rtol 1e-13 on a 3 s smooth burn: global error ~1e-12 relative; 1e-10 leaves margin.
  BOOST_TEST(*st.burnout_speed_mps == vb, boost::test_tools::tolerance(1e-10));
  BOOST_TEST(*st.burnout_time_s == tb, boost::test_tools::tolerance(1e-15));  // a stop time: exact
  // Propellant is integrated as a state: the drop equals the loaded propellant to the tolerance.
  BOOST_TEST(r.summary.final_mass_kg == m1, boost::test_tools::tolerance(1e-11));
  // Height: ∫v dt = Isp g0 [t − (m1/ṁ) ln(m0/m1)] … closed form of the rocket equation.
  const double mdot = mprop / tb;
  const double h = isp * kIspG0 * (tb - (m1 / mdot) * std::log(m0 / m1)) - 0.5 * g * tb * tb;
  BOOST_TEST(*st.burnout_altitude_m == h, boost::test_tools::tolerance(1e-10));
}

BOOST_AUTO_TEST_CASE(torque_free_rotation_conserves_invariants) {
  // General formulation, asymmetric inertia, no torques: the angular momentum in F_I and the
  // rotational energy are invariants of the exact solution.
  Vehicle v = balsim::testing::inert_body();
  v.airframe.ixx_kgm2 = 0.3;
  v.airframe.iyy_kgm2 = 1.1;
  v.airframe.izz_kgm2 = 1.7;
  v.launch.p0_radps = 2.0;
  v.launch.q0_radps = -1.0;
  v.launch.r0_radps = 0.5;
  v.launch.u0_mps = 1000.0;  // stays aloft for the whole run
  v.launch.theta0_rad = kPi / 2;
  v.sim.t_stop_s = 20.0;
  v.sim.sample_dt_s = 1.0;
  const SixDof sys(v);
  RunOptions o = tight_cvode();
  Problem p = make_problem(sys, 1.0);
  std::vector<Vec3> H;
  std::vector<double> E;
  auto rec = [&](const Record& rr) {
    FlightPoint fp;
    Branch b;
    b.mode = rr.mode;
    sys.evaluate(rr.t, rr.y, b, fp);
    const Mat3& I = fp.mass.inertia_B;
    H.push_back(fp.L_BI.transpose() * (I * fp.w_B));
    E.push_back(0.5 * fp.w_B.dot(I * fp.w_B));
  };
  const IntegrationResult ir = integrate_cvode(p, o.cvode, rec);
  BOOST_REQUIRE(ir.status != Status::SolverFailure);
  BOOST_REQUIRE_GE(H.size(), 20u);
  for (std::size_t k = 1; k < H.size(); ++k) {
    // rtol 1e-13 per step, ~1e4 steps of a non-stiff rotation: drift stays below 1e-10 relative.
    BOOST_TEST((H[k] - H[0]).norm() / H[0].norm() < 1e-10);
    BOOST_TEST(std::abs(E[k] - E[0]) / E[0] < 1e-10);
  }
}
