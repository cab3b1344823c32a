// Tests of balsim::MassModel (SM 1081 §2.5, (2.5,1)–(2.5,7), convention (2.2,18a)).
// Expected values are hand calculations or closed forms written out below, never output
// of the code under test. Coordinates: F_R (x rearward, y = r cos φ, z = r sin φ);
// inertia entries in F_B about the cg, p_B = (−x_R, y_R, −z_R).
#define BOOST_TEST_MODULE mass_properties
#include <boost/test/unit_test.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "balsim/physics/mass_properties.hpp"
#include "balsim/physics/motor_layout.hpp"

using namespace balsim;
using boost::test_tools::tolerance;

namespace {

constexpr double kEps = 2.220446049250313e-16;

MotorType motor(double case_kg, double prop_kg) {
  MotorType m;
  m.case_mass_kg = case_kg;
  m.propellant_mass_kg = prop_kg;
  m.isp_s = 200.0;
  m.thrust = {{0.0, 1.0}, {1000.0, 1000.0}};
  return m;
}

Stage stage(int type, int count, Cylindrical case_cg, Cylindrical prop_cg) {
  Stage s;
  s.motor_type = type;
  s.motor_count = count;
  s.case_cg = case_cg;
  s.propellant_cg = prop_cg;
  s.thrust_point = case_cg;
  return s;
}

MassProperties eval(const MassModel& mm, std::vector<double> prop, std::vector<double> flow) {
  MassProperties mp;
  mm.evaluate(prop, flow, mp);
  return mp;
}

}  // namespace

BOOST_AUTO_TEST_CASE(total_mass_is_the_sum_of_the_components) {
  Vehicle v;
  v.airframe.mass_kg = 10.0;
  v.payload.mass_kg = 2.0;
  v.motor_types = {motor(1.5, 3.0), motor(0.7, 1.2)};
  v.stages = {stage(0, 2, {2.0, 0.1, 0.3}, {2.0, 0.1, 0.3}),
              stage(1, 3, {1.0, 0.05, 1.0}, {1.1, 0.05, 1.0})};
  v.stages[1].failed = true;  // a failed stage keeps its cases and propellant
  const MassModel mm(v);
  // Loaded: 2 × 3.0 and 3 × 1.2 kg. Exact in binary to < 1 ulp: 1e-15 relative.
  BOOST_REQUIRE_EQUAL(mm.loaded_propellant_kg().size(), 2u);
  BOOST_TEST(mm.loaded_propellant_kg()[0] == 6.0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(mm.loaded_propellant_kg()[1] == 3.6, boost::test_tools::tolerance(1e-15));
  // Full: 10 + 2 + 2·1.5 + 3·0.7 + 6 + 3.6 = 26.7 kg; a sum of 8 terms: 1e-14 relative.
  const auto full = eval(mm, {6.0, 3.6}, {0.0, 0.0});
  BOOST_TEST(full.mass_kg == 26.7, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(full.mass_dot_kgps == 0.0);
  // Partly burnt: 10 + 2 + 3 + 2.1 + 4.0 + 0.5 = 21.6 kg, ṁ = −(1.0 + 2.0) (2.5,5).
  const auto part = eval(mm, {4.0, 0.5}, {1.0, 2.0});
  BOOST_TEST(part.mass_kg == 21.6, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(part.mass_dot_kgps == -3.0, boost::test_tools::tolerance(1e-15));
}

BOOST_AUTO_TEST_CASE(cg_of_a_three_point_layout_by_hand) {
  Vehicle v;
  v.airframe = {4.0, {1.0, 0.0, 0.0}, 0.0, 0.0, 0.0};
  v.payload = {2.0, {0.5, 0.1, std::numbers::pi / 2}};  // y ≈ 0, z = 0.1
  v.motor_types = {motor(1.0, 7.0)};
  v.stages = {stage(0, 1, {2.0, 0.2, 0.0}, {3.0, 0.0, 0.0})};  // case at y = 0.2; propellant on axis
  const MassModel mm(v);
  // No propellant: x = (4·1 + 2·0.5 + 1·2)/7 = 1, y = 1·0.2/7, z = 2·0.1/7.
  // Tolerance 1e-15 m: a few roundings of O(1) numbers (cos(π/2) ≈ 6e-17 adds 2e-17 to y).
  const auto a = eval(mm, {0.0}, {0.0});
  BOOST_TEST(a.mass_kg == 7.0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(std::abs(a.cg_R.x() - 1.0) < 1e-15);
  BOOST_TEST(std::abs(a.cg_R.y() - 0.2 / 7.0) < 1e-15);
  BOOST_TEST(std::abs(a.cg_R.z() - 0.2 / 7.0) < 1e-15);
  // Full (7 kg at x = 3 on the axis): x = (7 + 21)/14 = 2, y = z = 0.2/14.
  const auto b = eval(mm, {7.0}, {0.0});
  BOOST_TEST(std::abs(b.cg_R.x() - 2.0) < 1e-15);
  BOOST_TEST(std::abs(b.cg_R.y() - 0.2 / 14.0) < 1e-15);
  BOOST_TEST(std::abs(b.cg_R.z() - 0.2 / 14.0) < 1e-15);
}

BOOST_AUTO_TEST_CASE(inertia_of_two_point_masses_by_hand_with_products) {
  // m1 = 2 kg at F_R (1, 0.3, 0), m2 = 1 kg at F_R (2, 0, 0.2). About the common cg the
  // tensor is μ(|d|²1 − d dᵀ) with μ = m1 m2/(m1 + m2) = 2/3 and d = p1,B − p2,B =
  // (−1 + 2, 0.3, 0 + 0.2) = (1, 0.3, 0.2):
  //   I_xx = μ(0.09 + 0.04) = 0.26/3, I_yy = μ(1 + 0.04) = 2.08/3, I_zz = μ(1 + 0.09) = 2.18/3,
  //   entries (x,y) = −μ·0.3 = −0.2, (x,z) = −μ·0.2 = −0.4/3, (y,z) = −μ·0.06 = −0.04.
  // Read in F_R coordinates: (x,y) = +μ Δx_R Δy_R (x_B = −x_R), (y,z) = −μ Δy_R Δz_R (z_B = −z_R).
  Vehicle v;
  v.airframe = {0.0, {}, 0.0, 0.0, 0.0};
  v.payload = {2.0, {1.0, 0.3, 0.0}};
  v.motor_types = {motor(1.0, 0.5)};
  v.stages = {stage(0, 1, {2.0, 0.2, std::numbers::pi / 2}, {5.0, 0.0, 0.0})};
  const MassModel mm(v);
  const auto mp = eval(mm, {0.0}, {0.0});
  const Eigen::Matrix3d& I = mp.inertia_B;
  // Tolerance 1e-14 kg·m²: O(1) terms (|p|² ≤ 4.1, m ≤ 3) cancel in J − Q/m, rounding ~10 ε·12.
  const double tol = 1e-14;
  BOOST_TEST(std::abs(I(0, 0) - 0.26 / 3) < tol);
  BOOST_TEST(std::abs(I(1, 1) - 2.08 / 3) < tol);
  BOOST_TEST(std::abs(I(2, 2) - 2.18 / 3) < tol);
  BOOST_TEST(std::abs(I(0, 1) + 0.2) < tol);
  BOOST_TEST(std::abs(I(0, 2) + 0.4 / 3) < tol);
  BOOST_TEST(std::abs(I(1, 2) + 0.04) < tol);
  BOOST_TEST(std::abs(I(1, 0) - I(0, 1)) < tol);  // symmetric
  BOOST_TEST(std::abs(I(2, 0) - I(0, 2)) < tol);
  BOOST_TEST(std::abs(I(2, 1) - I(1, 2)) < tol);
  BOOST_TEST(mp.inertia_dot_B.norm() == 0.0);  // no flow: exactly zero
}

BOOST_AUTO_TEST_CASE(parallel_axis_theorem_and_translation_invariance) {
  // Airframe 5 kg at F_R (1.2, 0.05, 0.3 rad), own inertia (0.1, 2.0, 2.2); payload 1 kg at
  // x = 0.4 on the axis. About the F_R origin (F_B coordinates, p_a = (−1.2, ya, −za),
  // p_p = (−0.4, 0, 0)), written out component by component:
  const double ya = 0.05 * std::cos(0.3), za = 0.05 * std::sin(0.3);
  Eigen::Matrix3d I_O;
  I_O << 0.1 + 5 * (ya * ya + za * za), -5 * (-1.2 * ya), -5 * (-1.2 * -za),  //
      -5 * (-1.2 * ya), 2.0 + 5 * (1.44 + za * za) + 0.16, -5 * (ya * -za),     //
      -5 * (-1.2 * -za), -5 * (ya * -za), 2.2 + 5 * (1.44 + ya * ya) + 0.16;
  Vehicle v;
  v.airframe = {5.0, {1.2, 0.05, 0.3}, 0.1, 2.0, 2.2};
  v.payload = {1.0, {0.4, 0.0, 0.0}};
  const MassModel mm(v);
  const auto mp = eval(mm, {}, {});
  // Parallel axis: I_O = I_cg + m(|c|²1 − c cᵀ), c = L_RB cg_R. 1e-13: terms up to ~10 kg·m².
  const Eigen::Vector3d c = R_to_B(mp.cg_R);
  const Eigen::Matrix3d shifted =
      mp.inertia_B + mp.mass_kg * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  BOOST_TEST((shifted - I_O).cwiseAbs().maxCoeff() < 1e-13);

  // The airframe alone: the tensor about the cg is its own inertia (1e-14: O(7) terms cancel).
  Vehicle alone = v;
  alone.payload.mass_kg = 0.0;
  const auto one = eval(MassModel(alone), {}, {});
  Eigen::Matrix3d own = Eigen::Vector3d(0.1, 2.0, 2.2).asDiagonal();
  BOOST_TEST((one.inertia_B - own).cwiseAbs().maxCoeff() < 1e-14);

  // Moving everything 3 m rearward changes the cg by 3 m and not the tensor (1e-13: the
  // origin terms grow to ~100 kg·m² and cancel).
  Vehicle moved = v;
  moved.airframe.cg.x_m += 3.0;
  moved.payload.cg.x_m += 3.0;
  const auto mv = eval(MassModel(moved), {}, {});
  BOOST_TEST(std::abs(mv.cg_R.x() - mp.cg_R.x() - 3.0) < 1e-14);
  BOOST_TEST((mv.inertia_B - mp.inertia_B).cwiseAbs().maxCoeff() < 1e-13);
}

BOOST_AUTO_TEST_CASE(every_derivative_matches_central_differences) {
  Vehicle v;
  v.airframe = {20.0, {1.5, 0.01, 0.2}, 0.05, 8.0, 8.5};
  v.payload = {3.0, {0.3, 0.02, 2.0}};
  v.motor_types = {motor(2.0, 6.0), motor(0.8, 1.5), motor(0.5, 0.6)};
  v.stages = {stage(0, 1, {2.5, 0.05, 1.0}, {2.4, 0.04, -0.7}),
              stage(1, 2, {1.8, 0.1, 0.4}, {1.7, 0.09, 0.9}),
              stage(2, 3, {1.0, 0.07, -2.0}, {1.1, 0.06, 2.5})};
  const MassModel mm(v);
  // Propellant trajectory P_i(t) = P0_i − F_i t (dP/dt = −flow), evaluated around t0 = 0.7.
  const std::array<double, 3> P0{6.0, 3.0, 1.8}, F{3.0, 1.0, 0.5};
  const auto at = [&](double t) {
    return eval(mm, {P0[0] - F[0] * t, P0[1] - F[1] * t, P0[2] - F[2] * t}, {F[0], F[1], F[2]});
  };
  // Pack (m, cg_R, I_B) into 13 numbers.
  const auto pack = [](const MassProperties& p) {
    std::array<double, 13> q{p.mass_kg, p.cg_R.x(), p.cg_R.y(), p.cg_R.z()};
    for (int k = 0; k < 9; ++k) q[4 + k] = p.inertia_B(k / 3, k % 3);
    return q;
  };
  const auto pack_dot = [](const MassProperties& p) {
    std::array<double, 13> q{p.mass_dot_kgps, p.cg_dot_R.x(), p.cg_dot_R.y(), p.cg_dot_R.z()};
    for (int k = 0; k < 9; ++k) q[4 + k] = p.inertia_dot_B(k / 3, k % 3);
    return q;
  };
  const double t0 = 0.7, h = 1e-3;
  const auto exact = pack_dot(at(t0));
  const auto f = [&](double t) { return pack(at(t)); };
  const auto fp1 = f(t0 + h), fm1 = f(t0 - h), fp2 = f(t0 + 2 * h), fm2 = f(t0 - 2 * h);
  // Mass scale for rounding: m·L² with L = 2.5 m the largest coordinate.
  const double scale = 34.0 * 2.5 * 2.5;
  for (std::size_t k = 0; k < 13; ++k) {
    const double d1 = (fp1[k] - fm1[k]) / (2 * h);
    const double d2 = (fp2[k] - fm2[k]) / (4 * h);
    // Central difference D(h) = f' + h² f'''/6 + O(h⁴), so D(2h) − D(h) ≈ 3·(D(h) − f'):
    // |D(h) − f'| ≈ |D(2h) − D(h)|/3; we allow 2·|D(2h) − D(h)| (6× that estimate) plus the
    // rounding of the difference quotient, ≤ 100 ε·scale/h (scale ≥ every |term| summed).
    // Here ṁ/m ≈ 0.13/s makes the truncation ~1e-10 while the derivatives are O(0.01–10).
    const double tol = 2.0 * std::abs(d2 - d1) + 100 * kEps * scale / h;
    BOOST_TEST_CONTEXT("component " << k) {
      BOOST_TEST(std::abs(exact[k] - d1) <= tol);
      BOOST_TEST(tol < 1e-6);  // the check is meaningful: far below |İ|, |ċ| ~ 1e-3–10
    }
  }
  BOOST_TEST(std::abs(exact[0] + 4.5) < 1e-15);  // ṁ = −(3 + 1 + 0.5), flows are stage totals
  // The y-z and x-y products are nonzero here (off-axis single motor), so all 9 entries matter.
  BOOST_TEST(std::abs(exact[4 + 1]) > 1e-4);
  BOOST_TEST(std::abs(exact[4 + 5]) > 1e-5);
}

BOOST_AUTO_TEST_CASE(mirrored_two_motor_stage_cg_on_axis_and_products) {
  // Airframe on the axis; 2 motors: case 1 kg at (2, 0.1, φ = 0.5), propellant at
  // (1.9, 0.08, φ = 1.1), 2 kg loaded per motor; evaluated with 3 kg left (1.5 per motor).
  Vehicle v;
  v.airframe = {10.0, {1.0, 0.0, 0.0}, 0.02, 3.0, 3.0};
  v.motor_types = {motor(1.0, 2.0)};
  v.stages = {stage(0, 2, {2.0, 0.1, 0.5}, {1.9, 0.08, 1.1})};
  const MassModel mm(v);
  const auto mp = eval(mm, {3.0}, {2.0});
  // The mirror is built by exact negation, so the lateral sums cancel exactly; allow 1e-17 m.
  BOOST_TEST(std::abs(mp.cg_R.y()) < 1e-17);
  BOOST_TEST(std::abs(mp.cg_R.z()) < 1e-17);
  BOOST_TEST(std::abs(mp.cg_dot_R.y()) < 1e-17);
  BOOST_TEST(std::abs(mp.cg_dot_R.z()) < 1e-17);
  // Products with x cancel pairwise (x y − x y); 1e-15 kg·m² for rounding of O(0.1) terms.
  BOOST_TEST(std::abs(mp.inertia_B(0, 1)) < 1e-15);
  BOOST_TEST(std::abs(mp.inertia_B(0, 2)) < 1e-15);
  BOOST_TEST(std::abs(mp.inertia_dot_B(0, 1)) < 1e-15);
  BOOST_TEST(std::abs(mp.inertia_dot_B(0, 2)) < 1e-15);
  // The y-z product does NOT cancel: (y,z) entry = −Σ m y_B z_B = Σ m y_R z_R
  // = 2 m r² sinφ cosφ = m r² sin 2φ per pair (cg on the axis: no parallel-axis term).
  const double yz = 1.0 * 0.01 * std::sin(1.0) + 1.5 * 0.0064 * std::sin(2.2);
  BOOST_TEST(std::abs(mp.inertia_B(1, 2) - yz) < 1e-15);
  // Its rate: only the propellant changes, dP/dt = −2 → −2·0.0064·sin 2.2 / 2.
  BOOST_TEST(std::abs(mp.inertia_dot_B(1, 2) + 0.0064 * std::sin(2.2)) < 1e-15);
  // I_xx = 0.02 + 2·1·0.1² + 3·0.08² = 0.0592 (about the axis, which holds the cg).
  BOOST_TEST(std::abs(mp.inertia_B(0, 0) - 0.0592) < 1e-15);
}

BOOST_AUTO_TEST_CASE(three_motor_layout) {
  // 3 motors: case 0.5 kg at key (1.2, 0.06, 0.7), propellant 0.4 kg at (1.3, 0.05, 0.7);
  // motor 2 mirrored, motor 3 on the axis at x = 1.2 (case) and 1.3 (propellant).
  Stage st = stage(0, 3, {1.2, 0.06, 0.7}, {1.3, 0.05, 0.7});
  const StageLayout lay = expand_stage(st);
  BOOST_REQUIRE_EQUAL(lay.count, 3u);
  const Eigen::Vector3d mirrored = to_cartesian_R({1.2, 0.06, 0.7 + std::numbers::pi});
  BOOST_TEST((lay.motors[1].case_cg_R - mirrored).norm() < 1e-17);  // φ + π, cos/sin rounding
  BOOST_TEST((lay.motors[2].case_cg_R - Eigen::Vector3d(1.2, 0, 0)).norm() == 0.0);
  BOOST_TEST((lay.motors[2].propellant_cg_R - Eigen::Vector3d(1.3, 0, 0)).norm() == 0.0);

  Vehicle v;
  v.airframe = {6.0, {0.8, 0.0, 0.0}, 0.01, 1.0, 1.0};
  v.motor_types = {motor(0.5, 0.4)};
  v.stages = {st};
  const MassModel mm(v);
  const auto mp = eval(mm, {1.2}, {0.0});
  // m = 6 + 1.5 + 1.2 = 8.7; x_cg = (4.8 + 1.8 + 1.56)/8.7 = 8.16/8.7.
  const double xc = 8.16 / 8.7;
  BOOST_TEST(std::abs(mp.mass_kg - 8.7) < 1e-14);
  BOOST_TEST(std::abs(mp.cg_R.x() - xc) < 1e-15);
  BOOST_TEST(std::abs(mp.cg_R.y()) < 1e-17);
  BOOST_TEST(std::abs(mp.cg_R.z()) < 1e-17);
  // I_xx = 0.01 + 2·0.5·0.06² + 2·0.4·0.05² (the on-axis motor adds nothing).
  BOOST_TEST(std::abs(mp.inertia_B(0, 0) - (0.01 + 0.0036 + 0.002)) < 1e-15);
  // I_yy = 1 + Σ m (Δx² + z²): airframe, 3 cases, 3 propellant points.
  const double zc = 0.06 * std::sin(0.7), zp = 0.05 * std::sin(0.7);
  const double iyy = 1.0 + 6 * std::pow(0.8 - xc, 2) + 1.5 * std::pow(1.2 - xc, 2) +
                     1.2 * std::pow(1.3 - xc, 2) + 2 * 0.5 * zc * zc + 2 * 0.4 * zp * zp;
  BOOST_TEST(std::abs(mp.inertia_B(1, 1) - iyy) < 1e-14);  // O(1) terms, a few ε
  // (y,z) entry = Σ m r² sin2φ over the off-axis pair only.
  BOOST_TEST(std::abs(mp.inertia_B(1, 2) - (0.5 * 0.0036 + 0.4 * 0.0025) * std::sin(1.4)) < 1e-16);
}

BOOST_AUTO_TEST_CASE(axisymmetry_check) {
  Vehicle v;
  v.airframe = {10.0, {1.0, 0.0, 0.0}, 0.05, 5.0, 5.0};
  v.motor_types = {motor(1.0, 0.0)};
  v.stages = {stage(0, 1, {1.0, 0.0, 0.0}, {1.0, 0.0, 0.0})};
  BOOST_TEST(MassModel(v).is_axisymmetric(1e-12));  // everything on the axis, Iyy = Izz
  BOOST_TEST(MassModel(v).asymmetry(std::vector<double>{0.0}) == 0.0);

  // A pair at φ = 0, r = 0.1 (x = 1, the cg): I_zz − I_yy = 2·1·0.1² = 0.02, I_zz = 5.02:
  // relative asymmetry 0.02/5.02 = 3.98e-3, products 0, cg on the axis.
  v.stages = {stage(0, 2, {1.0, 0.1, 0.0}, {1.0, 0.1, 0.0})};
  BOOST_TEST(MassModel(v).asymmetry(std::vector<double>{0.0}) == 0.02 / 5.02, tolerance(1e-12));
  BOOST_TEST(MassModel(v).is_axisymmetric(4.1e-3));
  BOOST_TEST(!MassModel(v).is_axisymmetric(3.9e-3));

  // Off-axis propellant of a single motor: symmetric when empty, not when full.
  v.motor_types = {motor(0.0, 2.0)};
  v.stages = {stage(0, 1, {1.0, 0.0, 0.0}, {1.0, 0.05, 0.0})};
  BOOST_TEST(!MassModel(v).is_axisymmetric(1e-3));
  BOOST_TEST(MassModel(v).asymmetry(std::vector<double>{0.0}) < 1e-17);  // empty: all on axis

  // Two single-motor stages with 2 kg of propellant each at y = ±0.05 (x = 1). Full:
  // I_zz − I_yy = 2·2·0.05² = 0.01 → 0.01/5.01 = 2.0e-3; empty: 0. After the first burns
  // (reduced mass μ = 10·2/12, d = 0.05) the cg is 0.1/12 m off the axis and the gyration
  // radius is √((5 + μ d²)/12): defect (0.1/12)/√((5 + 0.05²·20/12)/12) = 1.29e-2.
  v.stages = {stage(0, 1, {1.0, 0.0, 0.0}, {1.0, 0.05, 0.0}),
              stage(0, 1, {1.0, 0.0, 0.0}, {1.0, 0.05, std::numbers::pi})};
  v.stages[1].ignition_time_s = 5.0;
  const MassModel two(v);
  BOOST_TEST(two.is_axisymmetric(2.1e-3));
  BOOST_TEST(!two.is_axisymmetric(1.9e-3));
  const double coast = (0.1 / 12) / std::sqrt((5.0 + 0.0025 * 20.0 / 12) / 12);
  BOOST_TEST(two.max_staging_asymmetry() == coast, tolerance(1e-12));  // rounding only
  // Igniting together they empty together: the sequence has only full and empty states.
  v.stages[1].ignition_time_s = 0.0;
  BOOST_TEST(MassModel(v).max_staging_asymmetry() == 0.01 / 5.01, tolerance(1e-12));
  // A failed second stage stays full: the end state is the coast state above.
  v.stages[1].failed = true;
  BOOST_TEST(!MassModel(v).is_axisymmetric(1e-2));
  BOOST_TEST(MassModel(v).max_staging_asymmetry() == coast, tolerance(1e-12));
}
