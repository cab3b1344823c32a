// Aerodynamic damping with one reference length per term and the optional cross terms
// (physics/aerodynamics.hpp, docs/vehicle-format.md): hand calculations, the default lengths
// (= reference_diameter_m, bit for bit the single-length form), V → 0, and the file keys.
#define BOOST_TEST_MODULE damping
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <sstream>

#include "balsim/physics/aerodynamics.hpp"
#include "vehicle_yaml_fixture.hpp"

using namespace balsim;

namespace {
/// No static forces (every table coefficient 0): only the damping moments remain.
AeroSpec damping_only() {
  AeroSpec a;
  a.ref_diameter_m = 0.1;
  a.ref_area_m2 = 0.01;
  a.mach = {0.0, 5.0};
  a.cd = {0.0, 0.0};
  a.cn_alpha = {0.0, 0.0};
  a.xcp_m = {0.0, 0.0};
  a.clp = -2.0;
  a.cmq = -30.0;
  a.cnr = -25.0;
  return a;
}
AeroInput flow(double V) {
  AeroInput in;
  in.airspeed_B = Vec3(V, 0.0, 0.0);
  in.w_B = Vec3(2.0, 0.5, -1.0);  // p, q, r [rad/s]
  in.density = 1.2;
  return in;
}
}  // namespace

BOOST_AUTO_TEST_CASE(each_term_has_its_own_reference_length_and_cross_terms_add) {
  AeroSpec a = damping_only();
  a.clp_length_m = 0.5;   // span
  a.cmq_length_m = 0.2;   // chord
  a.cnr_length_m = 0.4;   // span of the vertical surfaces
  a.clr = 0.3;
  a.cnp = -0.1;
  AeroOutput out;
  Aerodynamics(a).evaluate(flow(100.0), out);
  // By hand, C (rate l / 2V) q̄ S l with q̄ = ½ 1.2 100² = 6000 Pa, S = 0.01 m², V = 100 m/s:
  //   L = (−2 · 2 + 0.3 · (−1)) (0.5 / 200) 6000 · 0.01 · 0.5 = −4.3 · 0.075   = −0.3225 N·m
  //   M = −30 · 0.5 · (0.2 / 200) · 6000 · 0.01 · 0.2        = −15 · 0.012     = −0.18 N·m
  //   N = (−25 · (−1) − 0.1 · 2) (0.4 / 200) 6000 · 0.01 · 0.4 = 24.8 · 0.048  = 1.1904 N·m
  // 1e-15 N·m: a few roundings of products of order 1.
  BOOST_TEST(std::abs(out.moment_B.x() - (-0.3225)) <= 1e-15);
  BOOST_TEST(std::abs(out.moment_B.y() - (-0.18)) <= 1e-15);
  BOOST_TEST(std::abs(out.moment_B.z() - 1.1904) <= 1e-15);
  BOOST_TEST(out.force_B.norm() == 0.0);
}

BOOST_AUTO_TEST_CASE(omitted_lengths_are_the_reference_diameter_bit_for_bit) {
  // Old files keep their meaning: no length given ≡ every length = b, to the last bit.
  AeroSpec a = damping_only(), b = damping_only();
  b.clp_length_m = b.cmq_length_m = b.cnr_length_m = b.ref_diameter_m;
  AeroOutput oa, ob;
  Aerodynamics(a).evaluate(flow(250.0), oa);
  Aerodynamics(b).evaluate(flow(250.0), ob);
  BOOST_TEST((oa.moment_B.array() == ob.moment_B.array()).all());
  // and = ¼ ρ V S b² C rate, the single-length form (V = 250: ¼·1.2·250·0.01·0.01 = 7.5e-3).
  BOOST_TEST(std::abs(oa.moment_B.y() - 7.5e-3 * -30.0 * 0.5) <= 1e-16);
}

BOOST_AUTO_TEST_CASE(damping_vanishes_linearly_as_the_airspeed_goes_to_zero) {
  // No division by V: no guard threshold is needed; the moment is proportional to V.
  AeroSpec a = damping_only();
  a.cmq_length_m = 0.3;
  const Aerodynamics aero(a);
  AeroOutput o1, o2, o0;
  aero.evaluate(flow(1e-3), o1);
  aero.evaluate(flow(2e-3), o2);
  aero.evaluate(flow(0.0), o0);
  BOOST_TEST(std::abs(o2.moment_B.y() / o1.moment_B.y() - 2.0) <= 1e-15);  // exact doubling up to rounding
  BOOST_TEST(o0.moment_B.norm() == 0.0);
}

BOOST_AUTO_TEST_CASE(file_keys_read_write_and_checks) {
  const std::string text = fixture::edit(fixture::kMinimal, "  cmq: -500\n",
                                         "  cmq: -500\n  clp_length_m: 0.6\n  cmq_length_m: 0.25\n"
                                         "  cnr_length_m: 0.5\n  clr: 0.2\n  cnp: -0.05\n");
  const Vehicle v = parse_vehicle_yaml(text, "v.yaml", "");
  BOOST_TEST(*v.aero.clp_length_m == 0.6);
  BOOST_TEST(*v.aero.cmq_length_m == 0.25);
  BOOST_TEST(*v.aero.cnr_length_m == 0.5);
  BOOST_TEST(v.aero.clr == 0.2);
  BOOST_TEST(v.aero.cnp == -0.05);
  std::ostringstream w;
  write_vehicle_yaml(v, w);
  fixture::same_vehicle(v, parse_vehicle_yaml(w.str(), "w.yaml", ""));
  // Without the keys: no length stored (the reference diameter serves), no cross terms.
  const Vehicle old = parse_vehicle_yaml(fixture::kMinimal, "old.yaml", "");
  BOOST_TEST(!old.aero.clp_length_m.has_value());
  BOOST_TEST(old.aero.clr == 0.0);
  // A length must be > 0.
  BOOST_CHECK_THROW(parse_vehicle_yaml(fixture::edit(fixture::kMinimal, "  cmq: -500\n", "  cmq: -500\n  cmq_length_m: 0\n"),
                                       "bad.yaml", ""),
                    InputError);
}
