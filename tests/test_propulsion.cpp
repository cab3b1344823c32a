// Tests of balsim::Propulsion and the motor layout (SM 1081 §2.5–2.6, Appendix 2).
// Expected values are hand calculations, closed forms or the printed Appendix 2 formulas.
#define BOOST_TEST_MODULE propulsion
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "balsim/physics/motor_layout.hpp"
#include "balsim/physics/propulsion.hpp"

using namespace balsim;
using boost::test_tools::tolerance;

namespace {

const double g0 = kIspG0;

MotorType motor(std::string name, std::vector<double> tau, std::vector<double> thrust,
                double isp, double prop_kg, double cthr = 1.0, double cthrt = 1.0) {
  MotorType m;
  m.name = std::move(name);
  m.case_mass_kg = 1.0;
  m.propellant_mass_kg = prop_kg;
  m.isp_s = isp;
  m.thrust_factor = cthr;
  m.time_factor = cthrt;
  m.thrust = {std::move(tau), std::move(thrust)};
  return m;
}

Stage stage(int type, int count, double t_ig, Cylindrical point = {}, double theta = 0.0,
            double delta = 0.0) {
  Stage s;
  s.motor_type = type;
  s.motor_count = count;
  s.ignition_time_s = t_ig;
  s.thrust_point = point;
  s.case_cg = point;
  s.propellant_cg = point;
  s.thrust_theta_rad = theta;
  s.thrust_delta_rad = delta;
  return s;
}

/// (A2,1) exactly as printed: L_BTH maps F_TH components to F_B components.
Eigen::Matrix3d L_BTH(double p, double t, double d) {
  const double cp = std::cos(p), sp = std::sin(p), ct = std::cos(t), st = std::sin(t),
               cd = std::cos(d), sd = std::sin(d);
  Eigen::Matrix3d L;
  L << -cd * ct, sd * ct, -st,                                               //
      cd * st * sp + sd * cp, -sd * st * sp + cd * cp, -ct * sp,             //
      cd * st * cp - sd * sp, -sd * st * cp - cd * sp, -ct * cp;
  return L;
}

constexpr double kConstT = 1000.0;

}  // namespace

BOOST_AUTO_TEST_CASE(direction_along_the_axis_when_not_canted) {
  for (double phi : {0.0, 0.37, 2.0, -1.3}) {
    const Eigen::Vector3d e = thrust_direction_B(phi, 0.0, 0.0);
    BOOST_TEST(e.x() == 1.0);  // cos 0 · cos 0 exactly
    BOOST_TEST(e.y() == 0.0);  // products with sin 0 = 0 exactly
    BOOST_TEST(e.z() == 0.0);
  }
}

BOOST_AUTO_TEST_CASE(small_cant_lateral_signs_by_hand) {
  const double a = 0.01, s = std::sin(0.01);
  // θ only, φ = 0: e = (cos θ, 0, −sin θ); φ = 90°: e = (cos θ, −sin θ, −sin θ cos 90°).
  // 1e-17: cos(π/2) = 6e-17 times sin θ = 0.01 leaves ~6e-19.
  Eigen::Vector3d e = thrust_direction_B(0.0, a, 0.0);
  BOOST_TEST(e.y() == 0.0);
  BOOST_TEST(e.z() == -s);
  e = thrust_direction_B(std::numbers::pi / 2, a, 0.0);
  BOOST_TEST(e.y() == -s, tolerance(1e-15));
  BOOST_TEST(std::abs(e.z()) < 1e-17);
  // δ only, φ = 0: e_y = −sin δ; φ = 90°: e_z = +sin δ.
  e = thrust_direction_B(0.0, 0.0, a);
  BOOST_TEST(e.y() == -s);
  BOOST_TEST(e.z() == 0.0);
  e = thrust_direction_B(std::numbers::pi / 2, 0.0, a);
  BOOST_TEST(e.z() == s, tolerance(1e-15));
  BOOST_TEST(std::abs(e.y()) < 1e-17);
}

BOOST_AUTO_TEST_CASE(unit_length_and_printed_A2_formulas) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-std::numbers::pi, std::numbers::pi);
  for (int k = 0; k < 200; ++k) {
    const double p = u(rng), t = u(rng) / 2, d = u(rng) / 2;
    const Eigen::Vector3d e = thrust_direction_B(p, t, d);
    BOOST_TEST(std::abs(e.norm() - 1.0) < 4e-16);  // a few ulps of the sum of squares
    // (A2,1) as printed is a rotation (checks the OCR reading of the matrix) …
    const Eigen::Matrix3d L = L_BTH(p, t, d);
    BOOST_TEST((L.transpose() * L - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-15);
    BOOST_TEST(std::abs(L.determinant() - 1.0) < 1e-15);
    // … and (A2,2): T^TH = (−T, 0, 0) gives e_B = L_BTH (−1, 0, 0) = (A2,4)/T.
    BOOST_TEST((e - L * Eigen::Vector3d(-1, 0, 0)).norm() < 1e-15);
    // (A2,4a–c) written out as printed.
    const double cp = std::cos(p), sp = std::sin(p), ct = std::cos(t), st = std::sin(t),
                 cd = std::cos(d), sd = std::sin(d);
    BOOST_TEST(std::abs(e.x() - cd * ct) < 1e-16);
    BOOST_TEST(std::abs(e.y() + (cd * st * sp + sd * cp)) < 1e-16);
    BOOST_TEST(std::abs(e.z() + (cd * st * cp - sd * sp)) < 1e-16);
  }
}

BOOST_AUTO_TEST_CASE(single_offset_motor_moments_match_A2_9) {
  // One motor at F_R (2.0, r = 0.06, φ = 0.8), θ = 0.03, δ = −0.02, 1000 N, cg off the axis.
  const double r = 0.06, p = 0.8, t = 0.03, d = -0.02;
  Vehicle v;
  v.motor_types = {motor("c", {0.0, 1.0}, {kConstT, kConstT}, 200.0, 0.51)};
  v.stages = {stage(0, 1, 0.0, {2.0, r, p}, t, d)};
  const Propulsion prop(v);
  const Eigen::Vector3d cg(1.1, 0.004, -0.003);
  ThrustOutput out;
  prop.evaluate(0.5, 0.5, cg, out, {});
  const double cp = std::cos(p), sp = std::sin(p), ct = std::cos(t), st = std::sin(t),
               cd = std::cos(d), sd = std::sin(d);
  const double dx = 2.0 - cg.x(), dy = r * cp - cg.y(), dz = r * sp - cg.z();  // F_R
  const double Y = cd * st * sp + sd * cp, Z = cd * st * cp - sd * sp;
  // (A2,9a), (A2,9b) as printed; (A2,9c) with sin φ in its last term (printed "cos φ" is a
  // misprint: the term is −(x_TH − x_cg)·Y_TB, Y_TB from (A2,4b)).
  const double L = -dz * kConstT * Y - dy * kConstT * Z;
  const double M = -dz * kConstT * cd * ct - dx * kConstT * Z;
  const double N = -dy * kConstT * cd * ct + dx * kConstT * Y;
  // 1e-12 N·m: moments are O(10) N·m, rounding of a 3-term sum ~1e-14.
  BOOST_TEST(std::abs(out.moment_B.x() - L) < 1e-12);
  BOOST_TEST(std::abs(out.moment_B.y() - M) < 1e-12);
  BOOST_TEST(std::abs(out.moment_B.z() - N) < 1e-12);
  BOOST_TEST(std::abs(out.force_B.y() + kConstT * Y) < 1e-12);  // (A2,4b)
  BOOST_TEST(out.thrust_N == kConstT);
}

BOOST_AUTO_TEST_CASE(mirrored_canted_pair_cancels_lateral_and_adds_roll) {
  const double r = 0.05, t = 0.02, d = 0.03, T = kConstT;
  Vehicle v;
  v.motor_types = {motor("c", {0.0, 1.0}, {T, T}, 200.0, 1.02)};
  v.stages = {stage(0, 2, 0.0, {2.0, r, 0.4}, t, d)};
  const Propulsion prop(v);
  ThrustOutput out;
  prop.evaluate(0.5, 0.5, Eigen::Vector3d(1.2, 0.0, 0.0), out, {});
  // Lateral forces and pitch/yaw moments cancel (exact mirror; 1e-12 allows rounding of ~20 N
  // lateral components and ~16 N·m moments).
  BOOST_TEST(std::abs(out.force_B.y()) < 1e-12);
  BOOST_TEST(std::abs(out.force_B.z()) < 1e-12);
  BOOST_TEST(std::abs(out.moment_B.y()) < 1e-12);
  BOOST_TEST(std::abs(out.moment_B.z()) < 1e-12);
  BOOST_TEST(out.force_B.x() == 2 * T * std::cos(d) * std::cos(t), tolerance(1e-15));
  // Roll: per motor (A2,9a) with y = r cos φ, z = r sin φ reduces to −T r cos δ sin θ
  // (independent of φ); the pair doubles it. The listing drops this term.
  BOOST_TEST(out.moment_B.x() == -2 * T * r * std::cos(d) * std::sin(t), tolerance(1e-13));
  BOOST_TEST(out.thrust_N == 2 * T);

  // 3 motors: the third adds T along +x_B and nothing else.
  v.stages[0].motor_count = 3;
  const Propulsion three(v);
  three.evaluate(0.5, 0.5, Eigen::Vector3d(1.2, 0.0, 0.0), out, {});
  BOOST_TEST(out.force_B.x() == T * (2 * std::cos(d) * std::cos(t) + 1), tolerance(1e-15));
  BOOST_TEST(out.moment_B.x() == -2 * T * r * std::cos(d) * std::sin(t), tolerance(1e-13));
  BOOST_TEST(std::abs(out.moment_B.y()) < 1e-12);
  BOOST_TEST(out.thrust_N == 3 * T);
}

BOOST_AUTO_TEST_CASE(nozzle_torque_about_the_thrust_axis) {
  Vehicle v;
  v.motor_types = {motor("c", {0.0, 1.0}, {kConstT, kConstT}, 200.0, 0.51)};
  v.stages = {stage(0, 1, 0.0, {2.0, 0.0, 0.0})};
  v.stages[0].nozzle_torque_m = 0.002;
  ThrustOutput out;
  Propulsion(v).evaluate(0.5, 0.5, Eigen::Vector3d(1.0, 0.0, 0.0), out, {});
  // On the axis, along the axis: only (A2,5a) L = TORQL·T = 2 N·m.
  BOOST_TEST(out.moment_B.x() == 2.0, tolerance(1e-15));
  BOOST_TEST(out.moment_B.y() == 0.0);
  BOOST_TEST(out.moment_B.z() == 0.0);
  // Canted mirrored pair on the axis of the cg's x (x_TH = x_cg, r = 0 → no r × T): the
  // torque vectors TORQL·T·e add along x (A2,5a: 2·TORQL·T cos δ cos θ) and cancel laterally.
  v.stages = {stage(0, 2, 0.0, {1.0, 0.0, 0.3}, 0.05, 0.04)};
  v.stages[0].nozzle_torque_m = 0.002;
  Propulsion(v).evaluate(0.5, 0.5, Eigen::Vector3d(1.0, 0.0, 0.0), out, {});
  BOOST_TEST(out.moment_B.x() == 2 * 0.002 * kConstT * std::cos(0.04) * std::cos(0.05),
             tolerance(1e-15));
  BOOST_TEST(std::abs(out.moment_B.y()) < 1e-15);
  BOOST_TEST(std::abs(out.moment_B.z()) < 1e-15);
  // Single canted motor: (A2,5b) M_nz = −TORQL·T·(cos δ sin θ sin φ + sin δ cos φ).
  v.stages[0].motor_count = 1;
  Propulsion(v).evaluate(0.5, 0.5, Eigen::Vector3d(1.0, 0.0, 0.0), out, {});
  const double Y = std::cos(0.04) * std::sin(0.05) * std::sin(0.3) + std::sin(0.04) * std::cos(0.3);
  BOOST_TEST(out.moment_B.y() == -0.002 * kConstT * Y, tolerance(1e-14));
}

namespace {
// Table (0, 0), (0.5, 2000), (2, 1500), (3, 0): ∫ = 500 + 2625 + 750 = 3875 N·s (trapezoids).
// CTHR = 1.1, CTHRT = 1.25, Isp = 220 s, 1.8 kg per motor (3875/(220 g0) = 1.79612 kg: −0.2 %).
Vehicle ramp_vehicle() {
  Vehicle v;
  v.motor_types = {motor("ramp", {0.0, 0.5, 2.0, 3.0}, {0.0, 2000.0, 1500.0, 0.0}, 220.0, 1.8,
                         1.1, 1.25)};
  v.stages = {stage(0, 2, 1.0)};
  return v;
}
}  // namespace

BOOST_AUTO_TEST_CASE(thrust_and_flow_follow_the_table_with_factors) {
  const Propulsion p(ramp_vehicle());
  BOOST_TEST(p.warnings().empty());
  BOOST_TEST(p.ignition_time(0) == 1.0);
  BOOST_TEST(p.burnout_time(0) == 1.0 + 1.25 * 3.0);
  BOOST_TEST(std::isinf(p.exhaustion_time(0)));
  // t = 2.25 → τ = 1: T_table = 2000 − 500·(0.5/1.5) = 1833.33 N.
  const StageState s = p.stage_at(0, 2.25, 2.25);
  const double Tt = 2000.0 - 500.0 / 3.0;
  BOOST_TEST(s.burning);
  BOOST_TEST(s.thrust_N == 2 * 1.1 * Tt, tolerance(1e-14));              // n·CTHR·T_table
  BOOST_TEST(s.flow_kgps == 2 * Tt / (220.0 * g0 * 1.25), tolerance(1e-14));  // (2.5,4)/CTHRT
  BOOST_TEST(!p.stage_at(0, 0.999, 0.999).burning);
  BOOST_TEST(!p.burning(0.999));
  BOOST_TEST(p.burning(1.0));
  BOOST_TEST(!p.burning(4.75));
  // evaluate() reports the same flow and thrust.
  std::vector<double> flow(1, -1.0);
  ThrustOutput out;
  p.evaluate(2.25, 2.25, Eigen::Vector3d::Zero(), out, flow);
  BOOST_TEST(flow[0] == s.flow_kgps);
  BOOST_TEST(out.thrust_N == s.thrust_N, tolerance(1e-15));
  BOOST_TEST(out.any_burning);
}

BOOST_AUTO_TEST_CASE(one_sided_evaluation_at_a_breakpoint_and_at_burnout) {
  const Propulsion p(ramp_vehicle());
  // Breakpoint τ = 0.5 ↔ t = 1.625. At t = 1.635 (τ = 0.508) the left piece (slope 4000 N per
  // table-second) gives 2032 N, the right piece (slope −333.33) 1997.33 N (per motor, ×CTHR).
  const double tb = 1.0 + 1.25 * 0.5;
  BOOST_TEST(p.stage_at(0, tb - 1e-3, tb + 0.01).thrust_N == 2 * 1.1 * 2032.0, tolerance(1e-12));
  BOOST_TEST(p.stage_at(0, tb + 1e-3, tb + 0.01).thrust_N == 2 * 1.1 * (2000.0 - 0.008 * 1000.0 / 3),
             tolerance(1e-12));
  // A table ending at full thrust: the jump at burnout t_bo = 0.5 + 2·1 = 2.5.
  Vehicle v;
  v.motor_types = {motor("c", {0.0, 1.0}, {kConstT, kConstT}, 200.0, 0.51, 1.0, 2.0)};
  v.stages = {stage(0, 1, 0.5)};
  const Propulsion q(v);
  BOOST_TEST(q.burnout_time(0) == 2.5);
  BOOST_TEST(q.stage_at(0, 2.5 - 1e-6, 2.5).thrust_N == kConstT);  // left limit
  BOOST_TEST(q.stage_at(0, 2.5 - 1e-6, 2.5).burning);
  BOOST_TEST(q.stage_at(0, 2.5 + 1e-6, 2.5).thrust_N == 0.0);      // right limit
  BOOST_TEST(!q.stage_at(0, 2.5 + 1e-6, 2.5).burning);
  BOOST_TEST(!q.stage_at(0, std::numeric_limits<double>::quiet_NaN(), 2.5).burning);  // NaN → t
  // And at ignition t = 0.5.
  BOOST_TEST(q.stage_at(0, 0.5 - 1e-6, 0.5).thrust_N == 0.0);
  BOOST_TEST(q.stage_at(0, 0.5 + 1e-6, 0.5).thrust_N == kConstT);
}

BOOST_AUTO_TEST_CASE(consumed_propellant_equals_integrated_flow) {
  const Propulsion p(ramp_vehicle());
  // Simpson's rule on each piece between discontinuities (one-sided, midpoint branch) is exact
  // for linear pieces, so only rounding remains: 1e-12 relative.
  const auto times = p.discontinuity_times();
  double mass = 0.0, impulse = 0.0;
  for (std::size_t k = 0; k + 1 < times.size(); ++k) {
    const double a = times[k], b = times[k + 1], m = 0.5 * (a + b);
    const auto fa = p.stage_at(0, m, a), fm = p.stage_at(0, m, m), fb = p.stage_at(0, m, b);
    mass += (b - a) / 6 * (fa.flow_kgps + 4 * fm.flow_kgps + fb.flow_kgps);
    impulse += (b - a) / 6 * (fa.thrust_N + 4 * fm.thrust_N + fb.thrust_N);
  }
  const double expected_mass = 2 * 3875.0 / (220.0 * g0);  // n·∫T_table dτ/(Isp g0)
  BOOST_TEST(mass == expected_mass, tolerance(1e-12));
  BOOST_TEST(p.propellant_consumed(0) == expected_mass, tolerance(1e-12));
  BOOST_TEST(impulse == 2 * 1.1 * 1.25 * 3875.0, tolerance(1e-12));
  BOOST_TEST(p.total_impulse(0) == 2 * 1.1 * 1.25 * 3875.0, tolerance(1e-12));
  BOOST_TEST(p.loaded_propellant(0) == 3.6);
  BOOST_TEST(p.propellant_remaining(0, 0.5) == 3.6);
  BOOST_TEST(p.propellant_remaining(0, 10.0) == 3.6 - expected_mass, tolerance(1e-10));
  // Mid-burn, closed form: to τ = 1, ∫ = 500 + (2000 + 1833.33)/2·0.5 = 1458.33 N·s per motor.
  BOOST_TEST(p.propellant_remaining(0, 2.25) == 3.6 - 2 * (500.0 + 0.25 * (2000.0 + (2000.0 - 500.0 / 3))) /
                                                          (220.0 * g0),
             tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(exhaustion_time_closed_forms) {
  // Constant table 1000 N for 10 s, Isp 200 s, 3 kg, CTHRT 1.5, t_ig 2: the table would burn
  // 10000/(200 g0) = 5.10 kg, so flow stops at t_ex = t_ig + m Isp g0 CTHRT / T_table.
  Vehicle v;
  v.motor_types = {motor("const", {0.0, 10.0}, {kConstT, kConstT}, 200.0, 3.0, 1.2, 1.5),
                   motor("ramp", {0.0, 10.0}, {0.0, kConstT}, 200.0, 1.0)};
  v.stages = {stage(0, 1, 2.0), stage(1, 2, 0.0)};
  const Propulsion p(v);
  const double t_ex = 2.0 + 3.0 * 200.0 * g0 * 1.5 / kConstT;
  BOOST_TEST(p.exhaustion_time(0) == t_ex, tolerance(1e-14));  // one root, a few roundings
  BOOST_TEST(p.burnout_time(0) == 17.0);
  BOOST_TEST(p.stage_at(0, t_ex - 1e-6, t_ex).flow_kgps == kConstT / (200.0 * g0 * 1.5),
             tolerance(1e-14));
  const StageState after = p.stage_at(0, t_ex + 1e-6, t_ex + 1.0);
  BOOST_TEST(after.flow_kgps == 0.0);
  BOOST_TEST(after.thrust_N == 1.2 * kConstT);  // thrust keeps following the table
  BOOST_TEST(p.propellant_consumed(0) == 3.0);
  BOOST_TEST(p.propellant_remaining(0, 16.0) == 0.0);
  BOOST_TEST(p.total_impulse(0) == 1.2 * 1.5 * 10000.0, tolerance(1e-15));
  // Ramp T = 100 τ: ∫_0^τ = 50 τ² = m Isp g0 → τ_ex = √(1·200·g0/50) = 6.263 s (quadratic piece).
  BOOST_TEST(p.exhaustion_time(1) == std::sqrt(200.0 * g0 / 50.0), tolerance(1e-14));
  // Both mismatch by > 1 %: two warnings.
  BOOST_TEST(p.warnings().size() == 2u);
  // The discontinuities include the exhaustion times.
  const auto t = p.discontinuity_times();
  const std::vector<double> expected{0.0, 2.0, std::sqrt(200.0 * g0 / 50.0), 10.0, t_ex, 17.0};
  BOOST_REQUIRE_EQUAL(t.size(), expected.size());
  for (std::size_t k = 0; k < t.size(); ++k) BOOST_TEST(t[k] == expected[k], tolerance(1e-14));
  // ∫flow over stage 0 equals the loaded propellant exactly (piecewise constant flow).
  const double integrated = (t_ex - 2.0) * p.stage_at(0, 3.0, 3.0).flow_kgps;
  BOOST_TEST(integrated == 3.0, tolerance(1e-13));
}

BOOST_AUTO_TEST_CASE(one_percent_mismatch_warning) {
  // 1000 N for 1 s → 1000 N·s. Isp chosen so that impulse/(Isp g0) = 5.2, 5.02 and 4.9 kg.
  Vehicle v;
  v.motor_types = {motor("over", {0.0, 1.0}, {kConstT, kConstT}, 1000.0 / (5.2 * g0), 5.0),
                   motor("close", {0.0, 1.0}, {kConstT, kConstT}, 1000.0 / (5.02 * g0), 5.0),
                   motor("under", {0.0, 1.0}, {kConstT, kConstT}, 1000.0 / (4.9 * g0), 5.0)};
  v.stages = {stage(0, 1, 0.0)};
  const Propulsion p(v);
  BOOST_REQUIRE_EQUAL(p.warnings().size(), 2u);  // +4 % and −2 % warn, +0.4 % does not
  const std::string& w0 = p.warnings()[0];
  const std::string& w1 = p.warnings()[1];
  BOOST_TEST(w0.find("'over'") != std::string::npos);
  BOOST_TEST(w0.find("5 kg") != std::string::npos);    // loaded
  BOOST_TEST(w0.find("5.2 kg") != std::string::npos);  // impulse/(Isp g0)
  BOOST_TEST(w0.find("exhaustion") != std::string::npos);
  BOOST_TEST(w1.find("'under'") != std::string::npos);
  BOOST_TEST(w1.find("4.9 kg") != std::string::npos);
  BOOST_TEST(w1.find("remainder") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(failed_stage_never_thrusts) {
  Vehicle v;
  v.motor_types = {motor("c", {0.0, 1.0}, {kConstT, kConstT}, 200.0, 0.51)};
  v.stages = {stage(0, 2, 1.0, {2.0, 0.05, 0.0})};
  v.stages[0].failed = true;
  const Propulsion p(v);
  for (double t : {0.0, 1.0, 1.5, 2.0}) {
    const StageState s = p.stage_at(0, t, t);
    BOOST_TEST(!s.burning);
    BOOST_TEST(s.thrust_N == 0.0);
    BOOST_TEST(s.flow_kgps == 0.0);
    BOOST_TEST(!p.burning(t));
    ThrustOutput out;
    std::vector<double> flow(1, -1.0);
    p.evaluate(t, t, Eigen::Vector3d::Zero(), out, flow);
    BOOST_TEST(out.force_B.norm() == 0.0);
    BOOST_TEST(out.moment_B.norm() == 0.0);
    BOOST_TEST(!out.any_burning);
    BOOST_TEST(flow[0] == 0.0);
  }
  BOOST_TEST(std::isinf(p.ignition_time(0)));
  BOOST_TEST(p.total_impulse(0) == 0.0);
  BOOST_TEST(p.propellant_consumed(0) == 0.0);
  BOOST_TEST(p.propellant_remaining(0, 5.0) == 1.02);  // still loaded (mass model keeps it)
  BOOST_TEST(p.discontinuity_times().empty());
}

BOOST_AUTO_TEST_CASE(discontinuity_times_and_plume_factors) {
  Vehicle v = ramp_vehicle();  // stage 0: t = 1, 1.625, 3.5, 4.75
  v.motor_types.push_back(motor("c", {0.0, 1.0}, {kConstT, kConstT}, 200.0, 0.51));
  v.stages.push_back(stage(1, 1, 3.5));   // 3.5 (coincides with a breakpoint), 4.5
  v.stages.push_back(stage(1, 1, 2.0));   // failed: excluded
  v.stages.back().failed = true;
  v.stages.push_back(stage(1, 1, 3.5));   // same ignition as stage 1: a tie, listed last
  v.stages[0].plume_drag = 0.8;
  v.stages[1].plume_drag = 0.6;
  v.stages[2].plume_drag = 0.1;
  v.stages[3].plume_drag = 0.7;
  v.stages[3].plume_normal = 0.9;
  v.stages[3].plume_cp = 1.05;
  const Propulsion p(v);
  const std::vector<double> expected{1.0, 1.625, 3.5, 4.5, 4.75};
  const auto t = p.discontinuity_times();
  BOOST_REQUIRE_EQUAL(t.size(), expected.size());
  for (std::size_t k = 0; k < t.size(); ++k) BOOST_TEST(t[k] == expected[k]);  // exact sums
  ThrustOutput out;
  p.evaluate(2.0, 2.0, Eigen::Vector3d::Zero(), out, {});
  BOOST_TEST(out.plume_drag == 0.8);   // only stage 0 burns
  p.evaluate(4.0, 4.0, Eigen::Vector3d::Zero(), out, {});
  BOOST_TEST(out.plume_drag == 0.7);   // stages 1 and 3 ignited last, at 3.5; 3 is listed last
  BOOST_TEST(out.plume_normal == 0.9);
  BOOST_TEST(out.plume_cp == 1.05);
  p.evaluate(4.6, 4.6, Eigen::Vector3d::Zero(), out, {});
  BOOST_TEST(out.plume_drag == 0.8);   // 1 and 3 burnt out at 4.5
  p.evaluate(5.0, 5.0, Eigen::Vector3d::Zero(), out, {});
  BOOST_TEST(!out.any_burning);
  BOOST_TEST(out.plume_drag == 1.0);
  BOOST_TEST(out.plume_normal == 1.0);
  BOOST_TEST(out.plume_cp == 1.0);
}
