// balsim — the legacy pass (legacy/legacy_pass.hpp): legacy_block() (statements 300–331) and
// evaluate_pass() (frozen block, CDRAG per pass, ATAN, IPASS, statement 402). docs/legacy.md.
#define BOOST_TEST_MODULE legacy_pass
#include <boost/test/unit_test.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <span>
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

namespace {

/// Bitwise equality of two doubles (+0 and −0 differ).
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_block(const FrozenBlock& a, const FrozenBlock& b, std::size_t ns) {
  bool same = same_bits(a.t, b.t) && a.motor_on == b.motor_on && same_bits(a.plume_drag, b.plume_drag) &&
              same_bits(a.mass.mass_kg, b.mass.mass_kg) && same_bits(a.mass.mass_dot_kgps, b.mass.mass_dot_kgps) &&
              same_bits(a.thrust.thrust_N, b.thrust.thrust_N);
  for (int k = 0; k < 3; ++k)
    same = same && same_bits(a.mass.cg_R[k], b.mass.cg_R[k]) && same_bits(a.mass.cg_dot_R[k], b.mass.cg_dot_R[k]) &&
           same_bits(a.thrust.force_B[k], b.thrust.force_B[k]) && same_bits(a.thrust.moment_B[k], b.thrust.moment_B[k]);
  for (int k = 0; k < 9; ++k)
    same = same && same_bits(a.mass.inertia_B(k), b.mass.inertia_B(k)) &&
           same_bits(a.mass.inertia_dot_B(k), b.mass.inertia_dot_B(k));
  for (std::size_t i = 0; i < ns; ++i) same = same && a.on[i] == b.on[i] && same_bits(a.flow_kgps[i], b.flow_kgps[i]);
  return same;
}

}  // namespace

// The loop computes each block into the previous one (legacy_block(…, b)), which keeps the
// mass properties when propellant and flows repeat bit for bit. Along a sequence of blocks —
// before ignition, burning (propellant falling), at burnout, coasting with the propellant
// left, and back to an earlier state — every block must equal a fresh legacy_block() bit for
// bit; a reuse of stale mass properties (the propellant changed) would show in mass or cg.
BOOST_AUTO_TEST_CASE(block_into_the_previous_equals_a_fresh_block) {
  const SixDof sys(aero_body());
  const StateLayout& S = sys.layout();
  const std::size_t ns = S.n_stages;
  std::vector<double> y = state(sys, 50.0, 1.0);
  const std::size_t mp = S.m_prop + 1;  // the motor's stage
  const double full = y[mp];
  struct Point { double t, prop; };
  const Point seq[] = {{0.0, full}, {0.1, full},          {0.3, full * 0.9}, {0.7, full * 0.5},
                       {0.7, full * 0.5}, {1.2, 0.0},     {1.5, 0.0},        {3.0, 0.0},
                       {3.0, 1e-26},  {3.5, 1e-26},       {0.3, full * 0.9}, {0.3, full * 0.9}};
  FrozenBlock into;
  int kept = 0;
  for (const Point& p : seq) {
    y[mp] = p.prop;
    const bool repeat = into.weighed && into.weighed_propellant_kg[1] == p.prop;
    legacy_block(sys, p.t, y, std::nan(""), into);
    const FrozenBlock fresh = legacy_block(sys, p.t, y);
    BOOST_TEST(same_block(into, fresh, ns), "t = " << p.t << ", propellant " << p.prop);
    kept += repeat;
  }
  BOOST_TEST(kept >= 4);  // the sequence exercises the reuse (the coast and the repeated points)
}

// The block leaves Propulsion::evaluate out when no stage's table reads "burning" (the same
// table_thrust test as stage_at's): its thrust and flows must still be what evaluate gives,
// bit for bit — before ignition, at ignition, burning, at burnout (exact and one ulp after) and
// coasting; with the listing's inclusive burnout too, whose boundary is the other test.
BOOST_AUTO_TEST_CASE(block_thrust_and_flows_are_propulsions) {
  for (const bool inclusive : {false, true}) {
    Vehicle v = aero_body();
    v.listing.burnout_inclusive = inclusive;
    const SixDof sys(v);
    const std::size_t ns = sys.layout().n_stages;
    const std::vector<double> y = state(sys, 50.0, 1.0);
    for (const double t : {0.0, 0.1, 0.2, 0.7, 1.2, std::nextafter(1.2, 2.0), 3.0}) {
      const FrozenBlock b = legacy_block(sys, t, y);
      ThrustOutput out;
      std::array<double, kMaxStages> flow{};
      sys.propulsion().evaluate(t, t, b.mass.cg_R, out, std::span<double>(flow.data(), ns));
      BOOST_TEST(same_bits(b.thrust.thrust_N, out.thrust_N), "t = " << t << ", inclusive " << inclusive);
      for (int k = 0; k < 3; ++k) {
        BOOST_TEST(same_bits(b.thrust.force_B[k], out.force_B[k]), "t = " << t << ", inclusive " << inclusive);
        BOOST_TEST(same_bits(b.thrust.moment_B[k], out.moment_B[k]), "t = " << t << ", inclusive " << inclusive);
      }
      BOOST_TEST(b.thrust.any_burning == out.any_burning);
      for (std::size_t i = 0; i < ns; ++i) BOOST_TEST(same_bits(b.flow_kgps[i], flow[i]), "t = " << t << ", stage " << i);
    }
    // The sequence covers both branches: thrust at 0.7 s, none at 3 s.
    BOOST_TEST(legacy_block(sys, 0.7, y).thrust.thrust_N > 0.0);
    BOOST_TEST(legacy_block(sys, 3.0, y).thrust.thrust_N == 0.0);
  }
}

// The loop's passes skip the output-only quantities (LegacyPass::outputs = false); the
// derivative and everything the loop reads (height, climb rate, q̄, Mach) must be the same
// bit for bit as with them, on the rail, in a burn and in a coast with an attitude far from 0.
BOOST_AUTO_TEST_CASE(pass_without_outputs_gives_the_same_derivative) {
  Vehicle v = aero_body();
  v.sim.attitude = AttitudeRep::Euler;
  v.sim.formulation = Formulation::Nonrolling;
  const SixDof sys(v);
  const StateLayout& S = sys.layout();
  for (const double t : {0.0, 0.5, 2.0}) {
    std::vector<double> y = state(sys, 120.0, 3.0);
    y[S.r_I + 2] = -150.0 * t;
    y[S.w_B] = 2.0;
    y[S.w_B + 1] = -0.3;
    y[S.att] = 0.7;
    y[S.att + 1] = 0.9;
    y[S.att + 2] = -0.4;
    const FrozenBlock b = legacy_block(sys, t, y);
    for (const int mode : {static_cast<int>(LaunchMode::Sliding), static_cast<int>(LaunchMode::Free)}) {
      Branch br;
      br.mode = mode;
      FlightPoint with, without;
      std::vector<double> yd_with(sys.size()), yd_without(sys.size());
      evaluate_pass(sys, t, y, br, with, yd_with, LegacyPass{&b, false, true, true});
      evaluate_pass(sys, t, y, br, without, yd_without, LegacyPass{&b, false, true, false});
      for (std::size_t i = 0; i < yd_with.size(); ++i)
        BOOST_TEST(same_bits(yd_with[i], yd_without[i]), "t = " << t << ", mode " << mode << ", component " << i);
      BOOST_TEST(same_bits(with.height_m, without.height_m));
      BOOST_TEST(same_bits(with.altitude_m, without.altitude_m));
      BOOST_TEST(same_bits(with.hdot_mps, without.hdot_mps));
      BOOST_TEST(same_bits(with.aero.qbar, without.aero.qbar));
      BOOST_TEST(same_bits(with.aero.mach, without.aero.mach));
      BOOST_TEST(with.euler.theta != 0.0);     // computed with outputs …
      BOOST_TEST(without.euler.theta == 0.0);  // … and left at its default without
    }
  }
}
