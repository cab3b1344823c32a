// The 6-DOF right-hand side as a whole: formulations, attitude representations, the
// launcher constraint and its events against closed forms, purity of the rhs.
#define BOOST_TEST_MODULE six_dof
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/sim/simulation.hpp"
#include "closed_form_vehicles.hpp"

using namespace balsim;
using balsim::testing::kPi;

namespace {

/// An axisymmetric, statically stable, spinning finned rocket in a cross wind.
Vehicle spinning_rocket() {
  Vehicle v = balsim::testing::inert_body(10.0);
  v.aero.mach = {0.0, 0.8, 1.2, 3.0};
  v.aero.cd = {0.5, 0.55, 0.8, 0.6};
  v.aero.cn_alpha = {8.0, 8.5, 9.5, 9.0};
  v.aero.xcp_m = {1.0, 1.0, 1.05, 1.1};
  v.aero.ref_diameter_m = 0.07;
  v.aero.ref_area_m2 = 0.25 * kPi * 0.07 * 0.07;
  v.aero.clp = -10.0;
  v.aero.cmq = -1000.0;
  v.aero.cnr = -1000.0;
  v.aero.cl_delta = 5.0;
  v.aero.fin_cant_rad = 0.5 * kPi / 180;
  v.airframe.cg = {0.7, 0.0, 0.0};
  v.airframe.ixx_kgm2 = 0.006;
  v.airframe.iyy_kgm2 = 1.5;
  v.airframe.izz_kgm2 = 1.5;
  v.gravity.model = GravityModel::InverseSquare;
  v.wind.alt_m = {0.0, 2000.0};
  v.wind.w1_mps = {0.0, 0.0};
  v.wind.w2_mps = {3.0, 8.0};
  v.wind.w3_mps = {0.0, 0.0};
  v.launch.u0_mps = 250.0;
  v.launch.theta0_rad = 35.0 * kPi / 180;
  v.launch.p0_radps = 20.0;
  v.sim.t_stop_s = 60.0;
  return v;
}

FlightResult fly(const Vehicle& v) {
  RunOptions o;
  o.cvode.rtol = 1e-11;
  o.cvode.atol = 1e-10;
  return simulate(SixDof(v), o);
}

}  // namespace

BOOST_AUTO_TEST_CASE(three_formulations_agree_on_an_axisymmetric_vehicle) {
  Vehicle v = spinning_rocket();
  v.sim.formulation = Formulation::General;
  const FlightResult g = fly(v);
  v.sim.formulation = Formulation::Axisymmetric;
  const FlightResult a = fly(v);
  v.sim.formulation = Formulation::Nonrolling;
  const FlightResult n = fly(v);
  BOOST_REQUIRE_EQUAL(g.summary.status, "ok");
  // Same physics in three coordinate systems: they differ only by integration error
  // (rtol 1e-11 → ~1e-9 relative on a 40 s flight); 1e-7 relative leaves margin for the
  // different error-control histories.
  for (const FlightResult* r : {&a, &n}) {
    BOOST_TEST(r->summary.range_m == g.summary.range_m, boost::test_tools::tolerance(1e-7));
    BOOST_TEST(r->summary.cross_range_m == g.summary.cross_range_m, boost::test_tools::tolerance(1e-6));
    BOOST_TEST(r->summary.apogee_m == g.summary.apogee_m, boost::test_tools::tolerance(1e-7));
    BOOST_TEST(r->summary.flight_time_s == g.summary.flight_time_s, boost::test_tools::tolerance(1e-7));
  }
  // The cross wind makes the flight genuinely three-dimensional.
  BOOST_TEST(std::abs(g.summary.cross_range_m) > 1.0);
}

BOOST_AUTO_TEST_CASE(quaternion_and_euler_attitude_agree_off_vertical) {
  Vehicle v = spinning_rocket();
  v.sim.attitude = AttitudeRep::Quaternion;
  const FlightResult q = fly(v);
  v.sim.attitude = AttitudeRep::Euler;
  const FlightResult e = fly(v);
  // Same equations, different attitude coordinates: integration error only (see above).
  BOOST_TEST(e.summary.range_m == q.summary.range_m, boost::test_tools::tolerance(1e-7));
  BOOST_TEST(e.summary.apogee_m == q.summary.apogee_m, boost::test_tools::tolerance(1e-7));
  BOOST_TEST(e.summary.cross_range_m == q.summary.cross_range_m, boost::test_tools::tolerance(1e-6));
}

BOOST_AUTO_TEST_CASE(rail_exit_time_closed_form) {
  // Constant thrust T on a rail of length s_G at elevation θ, no aerodynamics, constant g,
  // negligible mass flow (Isp huge): u̇ = T/m − g sinθ = A, s = ½ A t², t_exit = √(2 s_G/A).
  Vehicle v = balsim::testing::inert_body(10.0);
  balsim::testing::add_constant_motor(v, 500.0, 2.0, 1e12);
  v.motor_types.back().propellant_mass_kg = 1.0;  // flow ~1e-10 kg/s: mass constant to 1e-10
  v.launch.rail_length_m = 3.0;
  v.launch.theta0_rad = 50.0 * kPi / 180;
  v.sim.t_stop_s = 1.0;
  const SixDof sys(v);
  BOOST_TEST(static_cast<int>(sys.initial_mode()) == static_cast<int>(LaunchMode::Sliding));
  const FlightResult r = fly(v);
  const double m = 10.0 + 1e-3 + 1e-3 + 1.0 + 1.0;  // airframe + dummy stage + motor case + propellant
  const double A = 500.0 / m - 9.80665 * std::sin(v.launch.theta0_rad);
  const double t_exit = std::sqrt(2 * 3.0 / A);
  BOOST_REQUIRE(r.summary.rail_exit_time_s.has_value());
  // 1e-9 s: the event-location requirement; mass drift contributes < 1e-10 relative.
  BOOST_TEST(std::abs(*r.summary.rail_exit_time_s - t_exit) < 1e-9);
  BOOST_TEST(*r.summary.rail_exit_speed_mps == A * t_exit, boost::test_tools::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(held_on_rail_until_thrust_exceeds_weight_component) {
  // Thrust ramps linearly, T = k t: held (u̇ = 0, no sliding back) until k t = m g sinθ (liftoff),
  // then u = k (t² − t_l²)/(2m) − g sinθ (t − t_l); s(t) = k/(2m)(t³/3 − t_l² t + 2 t_l³/3) − g sinθ (t − t_l)²/2.
  Vehicle v = balsim::testing::inert_body(10.0);
  balsim::testing::add_constant_motor(v, 0.0, 4.0, 1e12);
  auto& mt = v.motor_types.back();
  const double k = 400.0;  // N/s
  mt.thrust.x = {0.0, 4.0};
  mt.thrust.y = {0.0, 4.0 * k};
  mt.propellant_mass_kg = 1.0;
  v.launch.rail_length_m = 2.0;
  v.launch.theta0_rad = 30.0 * kPi / 180;
  v.sim.t_stop_s = 4.0;
  const SixDof sys(v);
  BOOST_TEST(static_cast<int>(sys.initial_mode()) == static_cast<int>(LaunchMode::Held));
  const FlightResult r = fly(v);
  const double m = 12.002, gs = 9.80665 * std::sin(v.launch.theta0_rad);
  const double tl = m * gs / k;
  BOOST_REQUIRE(r.summary.liftoff_time_s.has_value());
  BOOST_TEST(std::abs(*r.summary.liftoff_time_s - tl) < 1e-9);
  auto s = [&](double t) {
    return k / (2 * m) * (t * t * t / 3 - tl * tl * t + 2 * tl * tl * tl / 3) - gs * (t - tl) * (t - tl) / 2;
  };
  auto u = [&](double t) { return k * (t * t - tl * tl) / (2 * m) - gs * (t - tl); };
  double t = tl + 1.0;
  for (int i = 0; i < 60; ++i) t -= (s(t) - 2.0) / u(t);  // Newton on the closed form
  BOOST_REQUIRE(r.summary.rail_exit_time_s.has_value());
  BOOST_TEST(std::abs(*r.summary.rail_exit_time_s - t) < 1e-9);
  // Before liftoff the vehicle has not moved.
  for (const auto& row : r.rows)
    if (row[0] < tl - 1e-9) BOOST_TEST(row[38] == 0.0);  // rail_s column
}

BOOST_AUTO_TEST_CASE(rhs_is_pure) {
  // Same (t, y, branch) → bit-identical derivative, whatever was evaluated in between.
  const Vehicle v = spinning_rocket();
  const SixDof sys(v);
  std::vector<double> y = sys.initial_state(), d1(y.size()), d2(y.size()), scratch(y.size());
  y[sys.layout().v_B + 2] = 4.0;
  Branch b;
  sys.rhs(0.3, y, d1, b);
  std::vector<double> y2 = y;
  y2[0] += 100.0;
  sys.rhs(7.0, y2, scratch, b);
  sys.rhs(0.3, y, d2, b);
  for (std::size_t i = 0; i < y.size(); ++i) BOOST_TEST(d1[i] == d2[i]);
}

BOOST_AUTO_TEST_CASE(evaluate_dynamics_is_evaluate_without_the_euler_angles) {
  // The event functions use evaluate_dynamics: every dynamic quantity must be evaluate()'s.
  const Vehicle v = spinning_rocket();
  const SixDof sys(v);
  std::vector<double> y = sys.initial_state();
  y[sys.layout().v_B + 2] = 4.0;
  y[sys.layout().w_B + 1] = 0.3;
  Branch b;
  FlightPoint full, dyn;
  sys.evaluate(0.3, y, b, full);
  sys.evaluate_dynamics(0.3, y, b, dyn);
  for (int k = 0; k < 3; ++k) {
    BOOST_TEST(dyn.accel_I[k] == full.accel_I[k]);
    BOOST_TEST(dyn.v_I[k] == full.v_I[k]);
    BOOST_TEST(dyn.force_B[k] == full.force_B[k]);
    BOOST_TEST(dyn.moment_B[k] == full.moment_B[k]);
  }
  BOOST_TEST(dyn.udot_free == full.udot_free);
  BOOST_TEST(dyn.aero.qbar == full.aero.qbar);
  BOOST_TEST(dyn.aero.mach == full.aero.mach);
  BOOST_TEST(dyn.mass.mass_kg == full.mass.mass_kg);
  BOOST_TEST(full.euler.theta != 0.0);  // the launch elevation: evaluate() did fill it
  BOOST_TEST(dyn.euler.theta == 0.0);   // skipped
}
