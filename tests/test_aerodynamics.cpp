// Aerodynamic model (SM 1081 §2.4) against hand calculations and the listing's own
// moment formulas (AL, AM, AN after label 390), which are (2.4,13) written out for a
// cg offset (x_cg, y_cg, z_cg) in F_R.
#define BOOST_TEST_MODULE aerodynamics
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "balsim/physics/aerodynamics.hpp"

using namespace balsim;

namespace {

AeroSpec simple_spec() {
  AeroSpec s;
  s.ref_diameter_m = 0.07;
  s.ref_area_m2 = 0.25 * M_PI * 0.07 * 0.07;
  s.mach = {0.0, 1.0, 2.0};
  s.cd = {0.5, 0.9, 0.7};
  s.cn_alpha = {8.0, 9.0, 10.0};
  s.xcp_m = {0.9, 1.0, 1.1};
  s.clp = -5.0;
  s.cmq = -1000.0;
  s.cnr = -900.0;
  s.cl_delta = 2.0;
  s.fin_cant_rad = 0.01;
  return s;
}

}  // namespace

BOOST_AUTO_TEST_CASE(zero_airspeed_gives_exact_zero_not_nan) {
  const Aerodynamics a(simple_spec());
  AeroInput in;
  in.airspeed_B.setZero();
  in.w_B = Vec3(3.0, 1.0, -2.0);
  in.density = 1.2;
  AeroOutput out;
  a.evaluate(in, out);
  BOOST_TEST(out.force_B.norm() == 0.0);
  BOOST_TEST(out.moment_B.norm() == 0.0);
  BOOST_TEST(std::isfinite(out.alpha));
  BOOST_TEST(std::isfinite(out.beta));
}

BOOST_AUTO_TEST_CASE(forces_and_angles_by_hand) {
  const AeroSpec s = simple_spec();
  const Aerodynamics a(s);
  AeroInput in;
  const double u = 250.0, v = 5.0, w = -10.0;  // Mach ≈ 0.83: first table segment
  in.airspeed_B = Vec3(u, v, w);
  in.density = 1.0;
  in.sound_speed = 300.0;
  in.cg_R = Vec3(0.6, 0.0, 0.0);
  AeroOutput out;
  a.evaluate(in, out);
  const double V = std::sqrt(u * u + v * v + w * w);
  const double alpha = std::atan(w / u), beta = std::atan(v / std::sqrt(u * u + w * w));
  const double M = V / 300.0;
  const double cd = 0.5 + (0.9 - 0.5) * M, cna = 8.0 + 1.0 * M, xcp = 0.9 + 0.1 * M;
  const double qS = 0.5 * V * V * s.ref_area_m2;
  // 1e-13: a handful of rounding operations on O(1) quantities.
  BOOST_TEST(out.alpha == alpha, boost::test_tools::tolerance(1e-13));
  BOOST_TEST(out.beta == beta, boost::test_tools::tolerance(1e-13));
  BOOST_TEST(out.force_B.x() == -cd * qS, boost::test_tools::tolerance(1e-13));
  BOOST_TEST(out.force_B.y() == -cna * beta * qS, boost::test_tools::tolerance(1e-13));
  BOOST_TEST(out.force_B.z() == -cna * alpha * qS, boost::test_tools::tolerance(1e-13));
  // Static pitch moment: Z (x_cp − x_cg), restoring for a cp behind the cg (alpha < 0 → M < 0? no:
  // alpha < 0 gives Z > 0 and a positive (nose-up) moment that restores alpha towards 0).
  const double Z = -cna * alpha * qS;
  BOOST_TEST(out.moment_B.y() == Z * (xcp - 0.6), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(out.moment_B.y() > 0.0);
}

BOOST_AUTO_TEST_CASE(moments_match_listing_formulas_with_cg_offset) {
  // The listing: AL = CLP P QSVRF + CLDA DELTF QSREF B − FAY ZCG − FAZ YCG
  //              AM = FAZ (XCP − XCG) + CMQ Q QSVRF + FAX ZCG
  //              AN = −FAY (XCP − XCG) + CMQ R QSVRF + FAX YCG,  QSVRF = q S b² /(2V) (per rad).
  AeroSpec s = simple_spec();
  s.cnr = s.cmq;  // the listing uses CMQ for yaw damping
  const Aerodynamics a(s);
  AeroInput in;
  in.airspeed_B = Vec3(250.0, -7.0, 12.0);
  in.w_B = Vec3(60.0, 0.3, -0.2);
  in.density = 0.9;
  in.sound_speed = 320.0;
  const double xcg = 0.7, ycg = 0.004, zcg = -0.003;
  in.cg_R = Vec3(xcg, ycg, zcg);
  AeroOutput o;
  a.evaluate(in, o);
  const double V = in.airspeed_B.norm();
  const double qS = 0.5 * in.density * V * V * s.ref_area_m2;
  const double qsv = qS * s.ref_diameter_m * s.ref_diameter_m / (2 * V);
  const double FAX = o.force_B.x(), FAY = o.force_B.y(), FAZ = o.force_B.z(), XCP = o.xcp_m;
  const double AL = s.clp * in.w_B.x() * qsv + s.cl_delta * s.fin_cant_rad * qS * s.ref_diameter_m - FAY * zcg -
                    FAZ * ycg;
  const double AM = FAZ * (XCP - xcg) + s.cmq * in.w_B.y() * qsv + FAX * zcg;
  const double AN = -FAY * (XCP - xcg) + s.cmq * in.w_B.z() * qsv + FAX * ycg;
  // 1e-11 relative: same terms summed in another order (moments up to ~1e3 N·m).
  BOOST_TEST(o.moment_B.x() == AL, boost::test_tools::tolerance(1e-11));
  BOOST_TEST(o.moment_B.y() == AM, boost::test_tools::tolerance(1e-11));
  BOOST_TEST(o.moment_B.z() == AN, boost::test_tools::tolerance(1e-11));
}

BOOST_AUTO_TEST_CASE(factors_and_plume) {
  AeroSpec s = simple_spec();
  s.fxcd = 1.1;
  s.fxcn = 0.9;
  s.dxcp_m = 0.05;
  const Aerodynamics a(s);
  AeroInput in;
  in.airspeed_B = Vec3(0.0, 0.0, 0.0);
  in.airspeed_B = Vec3(150.0, 0.0, 3.0);
  in.density = 1.2;
  in.sound_speed = 300.0;  // Mach 0.5: cd = 0.7, cna = 8.5, xcp = 0.95 (hand interpolation)
  in.plume_drag = 0.8;
  in.plume_normal = 1.0;
  in.plume_cp = 1.0;
  AeroOutput o;
  a.evaluate(in, o);
  const double M = in.airspeed_B.norm() / 300.0;
  BOOST_TEST(o.cd == (0.5 + 0.4 * M) * 1.1 * 0.8, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(o.cn_alpha == (8.0 + M) * 0.9, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(o.xcp_m == 0.9 + 0.1 * M + 0.05, boost::test_tools::tolerance(1e-14));
}

BOOST_AUTO_TEST_CASE(pseudo_fin_by_hand) {
  AeroSpec s = simple_spec();
  s.pf_cl_alpha = 3.0;
  s.pf_cant_rad = 0.02;
  s.pf_phi_rad = M_PI / 6;
  s.pf_efficiency = 0.5;
  s.pf_x_m = 1.2;
  AeroSpec s0 = s;
  s0.pf_cl_alpha = 0.0;
  const Aerodynamics a(s), a0(s0);
  AeroInput in;
  in.airspeed_B = Vec3(200.0, 4.0, -6.0);
  in.density = 1.1;
  in.sound_speed = 330.0;
  in.cg_R = Vec3(0.7, 0.0, 0.0);
  AeroOutput o, o0;
  a.evaluate(in, o);
  a0.evaluate(in, o0);
  const double V = in.airspeed_B.norm(), qS = 0.5 * 1.1 * V * V * s.ref_area_m2;
  const double sf = std::sin(s.pf_phi_rad), cf = std::cos(s.pf_phi_rad);
  const double wfin = -6.0 * cf + 4.0 * sf, afin = std::atan(wfin / 200.0);               // (2.4,11–12)
  const double dY = qS * (-0.5 * 3.0 * sf * afin - 3.0 * 0.02 * sf);                     // (2.4,9a,10a)
  const double dZ = qS * (-0.5 * 3.0 * cf * afin - 3.0 * 0.02 * cf);                     // (2.4,9b,10b)
  BOOST_TEST(o.force_B.y() - o0.force_B.y() == dY, boost::test_tools::tolerance(1e-10));
  BOOST_TEST(o.force_B.z() - o0.force_B.z() == dZ, boost::test_tools::tolerance(1e-10));
  // (2.4,13b–c) pseudo-fin terms: +ΔZ (x_fin − x_cg), −ΔY (x_fin − x_cg).
  BOOST_TEST(o.moment_B.y() - o0.moment_B.y() == dZ * (1.2 - 0.7), boost::test_tools::tolerance(1e-9));
  BOOST_TEST(o.moment_B.z() - o0.moment_B.z() == -dY * (1.2 - 0.7), boost::test_tools::tolerance(1e-9));
}

// drag_axis: airspeed (a sphere): the C_D force is −C_D q S V_B/V, whatever the body attitude;
// with C_Nα = 0 and the cp at the cg there is no other force and no moment.
BOOST_AUTO_TEST_CASE(drag_along_airspeed_opposes_the_airspeed) {
  AeroSpec s;
  s.ref_diameter_m = 0.1524;
  s.ref_area_m2 = 0.018;
  s.mach = {0.0, 2.0};
  s.cd = {0.1, 0.1};
  s.cn_alpha = {0.0, 0.0};
  s.xcp_m = {0.0, 0.0};
  s.drag_axis = DragAxis::Airspeed;
  const Aerodynamics a(s);
  AeroInput in;
  in.airspeed_B = Vec3(-30.0, 40.0, 120.0);  // |V| = 130 m/s, mostly along +z_B, u < 0
  in.density = 0.5;
  in.sound_speed = 300.0;
  in.cg_R = Vec3(0.0, 0.0, 0.0);
  AeroOutput out;
  a.evaluate(in, out);
  const double qS = 0.5 * 0.5 * 130.0 * 130.0 * 0.018;
  // Tolerance 1e-12 relative: a handful of double operations on O(1) numbers.
  BOOST_TEST(out.drag_N == 0.1 * qS, boost::test_tools::tolerance(1e-12));
  const Vec3 expect = -0.1 * qS / 130.0 * in.airspeed_B;
  BOOST_TEST((out.force_B - expect).norm() <= 1e-12 * expect.norm());
  BOOST_TEST(out.moment_B.norm() <= 1e-12 * expect.norm());
  // The default (BALSIM's axial drag) puts the same magnitude along −x_B instead.
  s.drag_axis = DragAxis::Body;
  const Aerodynamics b(s);
  b.evaluate(in, out);
  BOOST_TEST((out.force_B - Vec3(-0.1 * qS, 0.0, 0.0)).norm() <= 1e-12 * qS);
  // At V = 0 the airspeed direction is undefined: the force is exactly zero, not NaN.
  in.airspeed_B.setZero();
  a.evaluate(in, out);
  BOOST_TEST(out.force_B.norm() == 0.0);
}
