// balsim — the legacy pass (legacy/legacy_pass.hpp): legacy_block() (statements 300–331) and
// evaluate_pass() (frozen block, CDRAG per pass, ATAN, IPASS, statement 402). docs/legacy.md.
#define BOOST_TEST_MODULE legacy_pass
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <vector>

#include "balsim/legacy/legacy_pass.hpp"
#include "closed_form_vehicles.hpp"

using namespace balsim;
using balsim::testing::add_constant_motor;
using balsim::testing::inert_body;

namespace {

/// An aerodynamic body with a motor burning 0.2 … 1.2 s, TCCD = 0.8, TCCL = 1.5, TCCP = 1.1.
Vehicle aero_body() {
  Vehicle v = inert_body(10.0);
  v.aero.cd = {0.5, 0.5};
  v.aero.cn_alpha = {8.0, 8.0};
  add_constant_motor(v, 400.0, 1.0, 200.0, 0.2);
  v.stages[1].plume_drag = 0.8;
  v.stages[1].plume_normal = 1.5;
  v.stages[1].plume_cp = 1.1;
  return v;
}

std::vector<double> state(const SixDof& sys, double u, double w) {
  std::vector<double> y = sys.initial_state();
  y[sys.layout().v_B] = u;
  y[sys.layout().v_B + 2] = w;
  return y;
}

}  // namespace

BOOST_AUTO_TEST_CASE(plume_drag_only_on_block_passes_tccl_tccp_unused) {
  const SixDof sys(aero_body());
  const auto y = state(sys, 100.0, 5.0);
  const FrozenBlock b = legacy_block(sys, 0.5, y);
  BOOST_TEST(b.motor_on);
  BOOST_TEST(b.plume_drag == 0.8);
  FlightPoint on, off, std_fp;
  std::vector<double> yd(sys.size());
  evaluate_pass(sys, 0.5, y, Branch{}, on, yd, LegacyPass{&b, false, true});
  evaluate_pass(sys, 0.5, y, Branch{}, off, yd, LegacyPass{&b, false, false});
  sys.evaluate(0.5, y, Branch{}, std_fp);
  BOOST_TEST(on.aero.cd == 0.5 * 0.8);   // CDRAG = TCCD inside the block
  BOOST_TEST(off.aero.cd == 0.5);        // CDRAG = 1.0 on the other passes
  BOOST_TEST(on.aero.cn_alpha == 8.0);   // TCCL unused by the listing
  BOOST_TEST(on.aero.xcp_m == 0.5);      // TCCP unused
  BOOST_TEST(std_fp.aero.cn_alpha == 8.0 * 1.5);  // balsim's own model applies them
}

BOOST_AUTO_TEST_CASE(alpha_is_atan_and_zero_on_the_first_pass) {
  const SixDof sys(aero_body());
  const auto y = state(sys, -100.0, 10.0);  // airspeed pointing backwards (a tail wind, tumbling)
  const FrozenBlock b = legacy_block(sys, 0.0, y);
  FlightPoint lg, first, std_fp;
  std::vector<double> yd(sys.size());
  evaluate_pass(sys, 0.0, y, Branch{}, lg, yd, LegacyPass{&b, false, false});
  evaluate_pass(sys, 0.0, y, Branch{}, first, yd, LegacyPass{&b, true, false});
  sys.evaluate(0.0, y, Branch{}, std_fp);
  BOOST_TEST(lg.aero.alpha == std::atan(10.0 / -100.0));    // 912: ATAN(WRL/URL)
  // balsim: the angle between the flow and the axis line, atan2(w, |u|) — continuous through
  // ±180° (docs/models/flight-limits.md); the listing's ATAN has the opposite sign for u < 0.
  // Formed as atan(10/100) (include/balsim/physics/flow_angle.hpp): within 2.5 ulp, 6e-16 relative.
  BOOST_TEST(std_fp.aero.alpha == std::atan2(10.0, 100.0), boost::test_tools::tolerance(6e-16));
  BOOST_TEST(first.aero.alpha == 0.0);                       // 913: IPASS = 0
  BOOST_TEST(first.aero.beta == 0.0);
}

BOOST_AUTO_TEST_CASE(frozen_block_values_are_used) {
  const SixDof sys(aero_body());
  auto y = state(sys, 100.0, 0.0);
  const FrozenBlock b = legacy_block(sys, 0.5, y);  // burning
  FlightPoint fp;
  std::vector<double> yd(sys.size());
  evaluate_pass(sys, 1.5, y, Branch{}, fp, yd, LegacyPass{&b, false, false});  // after burnout
  BOOST_TEST(fp.thrust.thrust_N == 400.0);
  BOOST_TEST(fp.mass.mass_kg == b.mass.mass_kg);
  BOOST_TEST(yd[sys.layout().m_prop + 1] == -400.0 / (200.0 * kIspG0));
  // The motor is "on" at both ends of its burn (302/304), where balsim's burning() is not.
  BOOST_TEST(legacy_block(sys, 1.2, y).on[1]);
  BOOST_TEST(!sys.propulsion().burning(1.2));
  BOOST_TEST(legacy_block(sys, 0.2, y).on[1]);
  BOOST_TEST(!legacy_block(sys, 1.2000001, y).motor_on);
}

// Statement 402 (NOROL = 1): QD = (TM − Q·XIDY)/XIY, RD = (TN − R·XIDY)/XIY — (2.3,29b–c) as
// printed, without balsim's gyroscopic terms ∓ I_xx p r', ± I_xx p q'.
BOOST_AUTO_TEST_CASE(nonrolling_uses_the_printed_equations) {
  Vehicle v = inert_body(10.0);
  v.sim.formulation = Formulation::Nonrolling;
  const SixDof sys(v);
  auto y = sys.initial_state();
  const StateLayout& S = sys.layout();
  y[S.w_B] = 10.0;       // spin p
  y[S.w_B + 1] = 0.5;    // q'
  y[S.w_B + 2] = -1.0;   // r'
  const FrozenBlock b = legacy_block(sys, 0.0, y);
  FlightPoint fp;
  std::vector<double> yd_lg(sys.size()), yd(sys.size());
  evaluate_pass(sys, 0.0, y, Branch{}, fp, yd_lg, LegacyPass{&b, false, true});
  sys.evaluate(0.0, y, Branch{}, fp, yd);
  const double Ixx = b.mass.inertia_B(0, 0), Iyy = b.mass.inertia_B(1, 1);
  // No moments at rest in vacuum-like air (no coefficients): the difference is the gyroscopic term.
  BOOST_TEST(yd_lg[S.w_B + 1] == 0.0);
  BOOST_TEST(yd_lg[S.w_B + 2] == 0.0);
  BOOST_TEST(yd[S.w_B + 1] == -Ixx * 10.0 * -1.0 / Iyy, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(yd[S.w_B + 2] == Ixx * 10.0 * 0.5 / Iyy, boost::test_tools::tolerance(1e-14));
}
