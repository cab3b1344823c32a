// A closed form that exercises the inertia-rate term İ·ω of the moment equation (2.3,15):
// with no external moment, M = d(Iω)/dt = İω + Iω̇ + ω × Iω, and for a rotation about one
// principal axis ω × Iω = 0, so the angular momentum about that axis is constant while the
// burn changes the inertia:
//   spin:  I_xx(t)·p(t) = I_xx(0)·p(0)   (2.3,15)/(2.3,23a)/(2.3,29a)
//   pitch: I_yy(t)·q(t) = I_yy(0)·q(0)   (2.3,15)/(2.3,23b)/(2.3,29b)
// The body has no aerodynamic coefficients (no aerodynamic force or moment), thrust along the
// axis through the cg line (no thrust moment) and constant gravity (no moment about the cg).
// Dropping İω, or flipping its sign, makes p (q) follow I⁻¹ or I⁻² instead of I⁻¹·I(0): a change
// of 17–50 % here, against a tolerance of 1e-8.
//
// The spin case needs a changing I_xx: two mirrored motors 0.1 m off the axis (point masses on
// the axis carry no I_xx). That vehicle is not axisymmetric (I_zz gains m r², I_yy does not), so
// it flies with the general formulation only; for an axisymmetric vehicle of this mass model
// I_xx is constant (every point mass on the axis), so the İ_xx·p terms of the axisymmetric and
// non-rolling formulations are multiplied by exactly 0 — there is nothing for a test to see.
// The pitch case (propellant on the axis, 1 m aft of the cg) flies with all three formulations.
#define BOOST_TEST_MODULE inertia_rate
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "balsim/sim/simulation.hpp"
#include "closed_form_vehicles.hpp"

using namespace balsim;
using namespace balsim::testing;

namespace {

/// The inert body (10 kg, I = diag(0.05, 1, 1) kg m², cg 0.5 m) with one stage of `count`
/// motors burning 1000 N each for 2 s (Isp 200 s: 1.0197 kg of propellant per motor) whose
/// propellant sits at (x_p, r_p) and whose thrust acts parallel to the axis at the same radius.
Vehicle burning_body(double x_p, double r_p, int count, Formulation f, double p0, double q0) {
  Vehicle v = inert_body(10.0);
  v.motor_types.clear();
  v.stages.clear();
  add_constant_motor(v, 1000.0, 2.0, 200.0);
  Stage& s = v.stages.back();
  s.motor_count = count;
  s.propellant_cg = {x_p, r_p, 0.0};
  s.case_cg = {0.5, r_p, 0.0};
  s.thrust_point = {1.0, r_p, 0.0};
  v.motor_types.back().case_mass_kg = 0.2;
  v.sim.formulation = f;
  v.sim.t_stop_s = 3.0;  // through burnout at 2 s
  v.sim.sample_dt_s = 0.05;
  v.sim.dt_burn_s = 0.002;
  v.sim.dt_coast_s = 0.002;
  v.launch.theta0_rad = kPi / 2;  // vertical: the flight does not end before t_stop
  v.launch.p0_radps = p0;
  v.launch.q0_radps = q0;
  return v;
}

/// Largest relative deviation of I(axis)·ω(axis) from its initial value over every row, and the
/// relative change of I itself (to show that the test exercises a changing inertia).
struct Momentum {
  double worst = 0.0, inertia_change = 0.0;
};

Momentum check(const FlightResult& r, const char* inertia_col, const char* rate_col) {
  const std::size_t ci = trajectory_column(inertia_col), cw = trajectory_column(rate_col);
  const double h0 = r.rows.front()[ci] * r.rows.front()[cw];
  Momentum m;
  for (const auto& row : r.rows) {
    m.worst = std::max(m.worst, std::abs(row[ci] * row[cw] - h0) / std::abs(h0));
    m.inertia_change = std::max(m.inertia_change, std::abs(row[ci] / r.rows.front()[ci] - 1.0));
  }
  return m;
}

/// CVODE at rtol 1e-12, atol 1e-12: the default atol 1e-8 alone is 2e-8 of q ≈ 0.5 rad/s.
RunOptions with(IntegratorKind k) {
  RunOptions o;
  o.integrator = k;
  o.cvode.rtol = 1e-12;
  o.cvode.atol = 1e-12;
  return o;
}

}  // namespace

BOOST_AUTO_TEST_CASE(spin_angular_momentum_is_constant_while_ixx_burns_down) {
  const SixDof sys(burning_body(0.5, 0.1, 2, Formulation::General, 2.0, 0.0));
  for (IntegratorKind k : {IntegratorKind::Cvode, IntegratorKind::Rk4}) {
    BOOST_TEST_CONTEXT(integrator_name(k)) {
      const FlightResult r = simulate(sys, with(k));
      BOOST_TEST(r.summary.status == "time_limit");
      const Momentum m = check(r, "ixx", "p");
      BOOST_TEST(m.inertia_change > 0.15);  // I_xx 0.0704 → 0.0500 kg m²: the term matters
      // CVODE at rtol 1e-12 and RK4 (h = 2 ms; the rates are smooth in the burn) keep p to
      // ~1e-10 relative; 1e-8 leaves room and is 1e7 times below a dropped term.
      BOOST_TEST(m.worst < 1e-8);
    }
  }
}

BOOST_AUTO_TEST_CASE(pitch_angular_momentum_is_constant_in_every_formulation) {
  for (Formulation f : {Formulation::General, Formulation::Axisymmetric, Formulation::Nonrolling}) {
    const SixDof sys(burning_body(1.5, 0.0, 1, f, 0.0, 0.3));
    for (IntegratorKind k : {IntegratorKind::Cvode, IntegratorKind::Rk4}) {
      BOOST_TEST_CONTEXT("formulation " << static_cast<int>(f) << ", " << integrator_name(k)) {
        const FlightResult r = simulate(sys, with(k));
        BOOST_TEST(r.summary.status == "time_limit");
        const Momentum m = check(r, "iyy", "q");
        BOOST_TEST(m.inertia_change > 0.15);  // the aft propellant's m Δx² burns away
        BOOST_TEST(m.worst < 1e-8);           // as above
        // The yaw rate stays 0: nothing couples into it (I diagonal, ω along y).
        for (const auto& row : r.rows) BOOST_TEST(std::abs(row[trajectory_column("r")]) < 1e-9);
      }
    }
  }
}
