// Tests of Deck → SI Vehicle: each expected value is worked out by hand from the fixture's
// deck text and the exact factors (ft 0.3048, lb 0.45359237, slug·ft² 1.3558179483314004,
// lbf 4.4482216152605, deg π/180) and written as a decimal literal. Tolerance: 1e-12 relative
// (the literals carry 11+ significant digits; the products are rounded once or twice).
#define BOOST_TEST_MODULE deck_convert
#include <boost/test/unit_test.hpp>

#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "balsim/error.hpp"
#include "balsim/legacy/deck.hpp"
#include "deck_fixtures.hpp"

using namespace balsim;
namespace tt = boost::test_tools;

namespace {

using balsim::testing::fixture;
using balsim::testing::lines_of;

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& l : v) s += l + "\n";
  return s;
}

constexpr double kPi = std::numbers::pi;

}  // namespace

BOOST_AUTO_TEST_CASE(single_stage_units, *boost::unit_test::tolerance(1e-12)) {
  const Deck d = read_deck(fixture("single_stage.dat"));
  const Vehicle v = deck_to_vehicle(d);
  BOOST_TEST(v.name == "single_stage");
  BOOST_TEST(v.source == fixture("single_stage.dat"));
  BOOST_TEST((v.sim.formulation == Formulation::Axisymmetric));  // NOROL = 0
  BOOST_TEST(v.sim.dt_coast_s == 0.01);                           // DEL1
  BOOST_TEST(v.sim.dt_burn_s == 0.002);                           // DEL2
  BOOST_TEST(v.sim.t_stop_s == 60.0);
  BOOST_TEST(v.sim.sample_dt_s == 0.1);
  BOOST_TEST(v.launch.rail_length_m == 3.048);                    // 10 ft
  BOOST_TEST(v.launch.altitude_m == 30.48);                       // 100 ft
  BOOST_TEST(v.launch.theta0_rad == kPi / 9.0);                   // 20 deg
  BOOST_TEST(v.airframe.mass_kg == 4.218409041);                  // 9.30 lb
  BOOST_TEST(v.airframe.iyy_kgm2 == 0.050165264088261809);        // 0.037 slug ft²
  BOOST_TEST(v.airframe.izz_kgm2 == 0.050165264088261809);        // DIYZ = 0
  BOOST_TEST(v.airframe.ixx_kgm2 == 0.0029827994863290811);       // 0.0022 slug ft²
  BOOST_TEST(v.aero.ref_diameter_m == 0.0698501016);              // 0.229167 ft
  BOOST_TEST(v.aero.ref_area_m2 == 0.00383197169088);             // 0.041247 ft²
  BOOST_TEST(v.aero.cn_alpha.at(0) == 8.189858723599988);         // 0.14294 /deg
  BOOST_TEST(v.aero.cn_beta.empty());
  BOOST_TEST(v.aero.xcp_m.at(7) == 0.93320616);                   // 3.0617 ft
  BOOST_TEST(v.aero.cd.at(3) == 1.003);
  BOOST_TEST(v.aero.clp == -5.156620156177409);                   // -0.09 per deg of pb/2V
  BOOST_TEST(v.aero.cmq == -1059.971920992023);                   // -18.5 /deg
  BOOST_TEST(v.aero.cnr == v.aero.cmq);                           // the listing uses CMQ for r
  BOOST_TEST(v.aero.cl_delta == 2.864788975654116);               // 0.05 /deg
  BOOST_TEST(v.motor_types.size() == 1u);
  const MotorType& m = v.motor_types[0];
  BOOST_TEST(m.case_mass_kg == 2.9165989391);                     // 6.43 lb
  BOOST_TEST(m.propellant_mass_kg == 3.2749369114);               // 7.22 lb (Mk66: 3.275 kg)
  BOOST_TEST(m.isp_s == 203.0);
  BOOST_TEST(m.thrust.x.size() == 23u);
  BOOST_TEST(m.thrust.y.at(1) == 5801.8154527842698);             // 1304.3 lbf
  BOOST_TEST(m.thrust.x.at(22) == 1.113);
  const Stage& s = v.stages.at(0);
  BOOST_TEST(s.motor_type == 0);                                  // NTYPE 1 → index 0
  BOOST_TEST(s.thrust_point.x_m == 1.40019024);                   // 4.5938 ft
  BOOST_TEST(s.case_cg.x_m == 1.00138992);                        // 3.2854 ft
  BOOST_TEST(s.propellant_cg.x_m == 0.84819744);                  // 2.7828 ft
  BOOST_TEST(s.nozzle_torque_m == 0.0004572);                     // 0.0015 ft
  BOOST_TEST(s.plume_drag == 0.8);
  BOOST_TEST(!s.failed);
  BOOST_TEST(v.wind.alt_m.empty());
  BOOST_TEST(v.atmosphere.dev_alt_m.empty());
  BOOST_TEST((v.atmosphere.model == AtmosphereModel::Legacy1962));
  BOOST_TEST((v.gravity.model == GravityModel::InverseSquare));
  BOOST_TEST(v.gravity.g0_mps2 == 9.80667);                       // (2.9,6) as printed
  BOOST_TEST(v.gravity.r_earth_m == 6356765.8);                   // (2.9,5)
  BOOST_TEST(v.observer.x_m == 18500.0);
}

BOOST_AUTO_TEST_CASE(multi_motor_geometry, *boost::unit_test::tolerance(1e-12)) {
  const Vehicle v = deck_to_vehicle(read_deck(fixture("multi_motor.dat")));
  BOOST_TEST((v.sim.formulation == Formulation::General));        // NOROL = -1
  BOOST_TEST(v.launch.theta0_rad == kPi / 4.0);                   // 45 deg
  BOOST_TEST(v.launch.p0_radps == 2.0 * kPi);                     // 360 deg/s
  BOOST_TEST(v.aero.fin_cant_rad == kPi / 360.0);                 // DELTF 0.5 deg
  BOOST_TEST(v.aero.pf_phi_rad == kPi / 2.0);                     // PHFIN 90 deg
  BOOST_TEST(v.aero.pf_x_m == 0.97536);                           // CPFIN 3.2 ft
  BOOST_TEST(v.aero.dxcp_m == 0.01524);                           // DXCP 0.05 ft
  BOOST_TEST(v.aero.fxcd == 1.1);
  BOOST_TEST(v.airframe.cg.phi_rad == kPi / 4.0);                 // PCGTP 45 deg
  BOOST_TEST(v.airframe.izz_kgm2 == 1.01 * 0.050165264088261809); // (1 + DIYZ) iyy
  BOOST_TEST(v.payload.mass_kg == 0.90718474);                    // 2 lb
  BOOST_TEST(v.payload.cg.x_m == 0.1524);                         // 0.5 ft
  BOOST_TEST(v.motor_types.at(0).isp_s == 203.0);                 // "20300", implied point
  BOOST_TEST(v.motor_types.at(1).thrust_factor == 1.05);
  BOOST_TEST(v.motor_types.at(1).time_factor == 0.95);
  BOOST_TEST(v.stages.size() == 3u);
  BOOST_TEST(v.stages[1].motor_count == 2);
  BOOST_TEST(v.stages[2].motor_count == 3);
  BOOST_TEST(v.stages[2].motor_type == 1);                        // NTYPE 2 → index 1
  BOOST_TEST(v.stages[0].ignition_time_s == v.stages[1].ignition_time_s);
  BOOST_TEST(v.stages[1].thrust_point.phi_rad == kPi / 2.0);      // PTHR 90 deg
  BOOST_TEST(v.stages[1].thrust_delta_rad == kPi / 36.0);         // ATHR 5 deg → δ_TH
  BOOST_TEST(v.stages[2].thrust_theta_rad == kPi / 180.0);        // DTHR 1 deg → θ_TH
  BOOST_TEST(v.stages[1].thrust_point.r_m == 0.03048);            // RTHR 0.1 ft
  BOOST_TEST(v.stages[0].nozzle_torque_m == 0.0004572);           // "1.5D-3" ft
  BOOST_TEST(v.stages[2].plume_drag == 0.9);
  BOOST_TEST(v.atmosphere.dev_alt_m.empty());                     // NALTA = -1: none
}

BOOST_AUTO_TEST_CASE(wind_and_atmosphere, *boost::unit_test::tolerance(1e-12)) {
  const Vehicle v = deck_to_vehicle(read_deck(fixture("wind_atmos.dat")));
  BOOST_TEST((v.sim.formulation == Formulation::Nonrolling));     // NOROL = 1
  BOOST_TEST(v.sim.alt_stop_m == 15.24);                          // ALTST 50 ft
  BOOST_TEST(v.launch.x0_m == 30.48);
  BOOST_TEST(v.launch.y0_m == -15.24);
  BOOST_TEST(v.launch.altitude_m == 457.2);                       // 1500 ft
  BOOST_TEST(v.launch.psi0_rad == kPi / 18.0);                    // 10 deg
  BOOST_TEST(v.wind.alt_m.size() == 3u);
  BOOST_TEST(v.wind.alt_m.at(2) == 1524.0);                       // 5000 ft
  BOOST_TEST(v.wind.w1_mps.at(2) == 12.192);                      // 40 fps
  BOOST_TEST(v.wind.w2_mps.at(1) == 1.524);                       // 5 fps
  BOOST_TEST(v.wind.w3_mps.at(2) == -0.3048);
  BOOST_TEST(v.atmosphere.dev_alt_m.size() == 2u);
  BOOST_TEST(v.atmosphere.dev_alt_m.at(1) == 3048.0);             // 10000 ft
  BOOST_TEST(v.atmosphere.dev_temperature_pct.at(0) == 2.0);      // % as punched
  BOOST_TEST(v.atmosphere.dev_pressure_pct.at(0) == -1.5);
}

// NALTA = 1: the listing reads the row as absolute T [K] and p [lb/ft²] at ALTO. With ALTO = 0
// the (2.9,1–2) standard is 288.15 K, 101300 Pa; the row 293.913 K = 288.15·1.02 and
// 2094.5375 lb/ft² = 101300·0.99 Pa / 47.88025898 (to 8 digits) gives +2 %, −1 %.
BOOST_AUTO_TEST_CASE(single_atmosphere_row_is_absolute) {
  std::vector<std::string> c = lines_of("wind_atmos.dat");
  c.at(3) = "     100.0     -50.0       0.0";  // card 4: ALTO = 0
  c.at(31) = " 1";                            // card 32: NALTA = 1
  c.at(32) = "       0.0   293.913 2094.5375";  // card 33
  c.erase(c.begin() + 33);                    // card 34 goes
  const Deck d = parse_deck(join(c), "absolute.dat");
  const Vehicle v = deck_to_vehicle(d);
  BOOST_TEST(v.atmosphere.dev_alt_m.size() == 1u);
  // tolerance 1e-9 %: T1 is exact to the digits written
  BOOST_TEST(v.atmosphere.dev_temperature_pct.at(0) == 2.0, tt::tolerance(1e-9));
  // p1 rounded to 8 digits: 2e-8 relative → 2e-6 % ; allow 1e-5 % absolute (relative on 1.0)
  BOOST_TEST(v.atmosphere.dev_pressure_pct.at(0) == -1.0, tt::tolerance(1e-5));

  c.at(32) = "       0.0       5.0      -1.0";  // a % deviation where the listing wants kelvin
  try {
    deck_to_vehicle(parse_deck(join(c), "percent.dat"));
    BOOST_FAIL("expected an InputError");
  } catch (const InputError& e) {
    BOOST_TEST(e.key() == "TMPR(1)");
    BOOST_TEST(e.line() == 33);
    BOOST_TEST(e.column() == 11);
  }
}

BOOST_AUTO_TEST_CASE(per_degree_coefficients, *boost::unit_test::tolerance(1e-12)) {
  Deck d = read_deck(fixture("single_stage.dat"));
  d.norol = -1;  // a pseudo fin is an asymmetry: only the general formulation allows it
  d.mach[0].cnat = 0.1;
  d.clfin = 0.1;
  d.ddfin = 2.0;
  const Vehicle v = deck_to_vehicle(d);
  BOOST_TEST(v.aero.cn_alpha[0] == 5.7295779513082321);           // 0.1 /deg
  BOOST_TEST(v.aero.pf_cl_alpha == 5.7295779513082321);
  BOOST_TEST(v.aero.pf_cant_rad == kPi / 90.0);                   // 2 deg
  // The product the listing forms (CLFIN·DDFIN, per deg × deg) is unchanged: 0.2.
  BOOST_TEST(v.aero.pf_cl_alpha * v.aero.pf_cant_rad == 0.2);
}

BOOST_AUTO_TEST_CASE(validation_errors_name_the_deck) {
  Deck d = read_deck(fixture("single_stage.dat"));
  d.wtape = -1.0;  // a negative airframe weight must not validate
  try {
    deck_to_vehicle(d);
    BOOST_FAIL("expected an InputError");
  } catch (const InputError& e) {
    BOOST_TEST(e.file() == fixture("single_stage.dat"));
    BOOST_TEST(std::string(e.what()).find("deck converted to SI") != std::string::npos);
  }
}

BOOST_AUTO_TEST_CASE(provenance_comment) {
  const std::string path = fixture("single_stage.dat");
  const std::string c = deck_provenance_comment(read_deck(path), path);
  BOOST_TEST(!c.empty());
  BOOST_TEST(c.back() == '\n');
  std::size_t start = 0;
  while (start < c.size()) {  // every line is a "# " comment
    BOOST_TEST(c.compare(start, 2, "# ") == 0);
    start = c.find('\n', start) + 1;
  }
  for (const char* s : {"single_stage.dat", "cards read: 55", "NOROL = 0", "NCOUT = 11",
                        "NFIN = 1", "0.3048", "0.45359237", "32.174", "1.5e-6",
                        "1.3558179483314004", "4.4482216152605", "9.80667", "6.3567658e6"})
    BOOST_TEST(c.find(s) != std::string::npos, "missing " << s);
}
