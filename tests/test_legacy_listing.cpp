// balsim — `physics: listing1983` (legacy/listing_physics.hpp, legacy/listing1983.hpp,
// docs/legacy.md §5): each switch against the listing's own formula, and each switch's effect on
// tests/fixtures/two_stage.dat, a deck that exercises all of them (two stages with thrust
// misalignment and an off-axis thrust point, an off-axis cg with a pseudo fin, spin, wind and
// atmosphere deviations whose tables end below the apogee, a Mach table ending below the top
// speed, 0.15 % less propellant than the thrust table burns). Also: decks the listing accepts
// (negative SGUID, zero motor masses), the legacy loop's Euler default and `--physics` on the
// command line, the `physics:` key of a vehicle file.
#define BOOST_TEST_MODULE legacy_listing
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "balsim/error.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/legacy/deck.hpp"
#include "balsim/legacy/legacy_loop.hpp"
#include "balsim/legacy/legacy_pass.hpp"
#include "balsim/legacy/listing1983.hpp"
#include "balsim/physics/aerodynamics.hpp"
#include "balsim/physics/atmosphere.hpp"
#include "balsim/physics/propulsion.hpp"
#include "balsim/physics/wind.hpp"
#include "cli_helpers.hpp"
#include "closed_form_vehicles.hpp"
#include "integrator_toys.hpp"  // printable Status

using namespace balsim;
namespace tt = boost::test_tools;

namespace {

const std::string kFixtures = std::string(BALSIM_SOURCE_DIR) + "/tests/fixtures/";
constexpr double kFt = 0.3048;

Vehicle two_stage() { return deck_to_vehicle(read_deck(kFixtures + "two_stage.dat")); }

/// A legacy run of `v` (Euler attitude, as `--integrator legacy`): its totals and final state.
struct Flown {
  LegacyTotals tot;
  std::vector<double> y;
  std::size_t m_prop = 0;  ///< index of stage 1's propellant in y
  double max_abs_phi = 0.0;
};
Flown fly(Vehicle v) {
  v.sim.attitude = AttitudeRep::Euler;
  const SixDof sys(v);
  Flown f;
  const auto r = integrate_legacy(sys, LegacySettings{}, [&](const Record& x) {
    f.max_abs_phi = std::max(f.max_abs_phi, std::abs(x.y[sys.layout().att]));
  }, &f.tot);
  BOOST_TEST_REQUIRE(r.status != Status::SolverFailure, r.message);
  f.y = r.y_final;
  f.m_prop = sys.layout().m_prop;
  return f;
}

/// The largest relative difference of the OUTAB summary quantities.
double worst_summary_change(const LegacyTotals& a, const LegacyTotals& b) {
  double w = 0.0;
  const std::pair<double, double> q[] = {{a.range_x_m, b.range_x_m}, {a.flight_time_s, b.flight_time_s},
                                         {a.apogee_m, b.apogee_m}, {a.max_mach, b.max_mach},
                                         {a.max_qbar_pa, b.max_qbar_pa}};
  for (const auto& [x, y] : q) w = std::max(w, std::abs(x - y) / std::abs(y));
  return w;
}

}  // namespace

// (A2,4) as the listing codes it: CFY = −cos D·sin A·sin P − sin D·cos P with D = DTHR, A = ATHR.
BOOST_AUTO_TEST_CASE(thrust_angles_swapped_gives_the_listing_direction) {
  Vehicle v = two_stage();
  const Stage& st = v.stages[0];
  const double P = st.thrust_point.phi_rad, D = st.thrust_theta_rad, A = st.thrust_delta_rad;  // PTHR, DTHR, ATHR
  BOOST_TEST_REQUIRE(D != A);
  const Eigen::Vector3d listing(std::cos(D) * std::cos(A), -std::cos(D) * std::sin(A) * std::sin(P) - std::sin(D) * std::cos(P),
                                -std::cos(D) * std::sin(A) * std::cos(P) + std::sin(D) * std::sin(P));
  ThrustOutput out;
  const Eigen::Vector3d cg(1.0, 0.0, 0.0);
  Vehicle lv = v;
  lv.listing.thrust_angles_swapped = true;
  Propulsion(lv).evaluate(0.5, 0.5, cg, out, {});
  const Eigen::Vector3d e = out.force_B / out.thrust_N;
  for (int k = 0; k < 3; ++k) BOOST_TEST(e[k] == listing[k], tt::tolerance(1e-15));  // same products, reordered
  Propulsion(v).evaluate(0.5, 0.5, cg, out, {});
  // balsim (Appendix 2's roles): with PTHR = 45° the pitch-plane component changes sign.
  BOOST_TEST(out.force_B.z() / out.thrust_N * listing.z() < 0.0);
}

// ATMOS: PN = PN*(1.+DT/100.) — the temperature deviation scales the pressure.
BOOST_AUTO_TEST_CASE(pressure_scaled_by_the_temperature_deviation) {
  AtmosphereSpec s;
  s.model = AtmosphereModel::Legacy1962;
  s.dev_alt_m = {0.0, 1000.0};
  s.dev_temperature_pct = {5.0, 5.0};
  s.dev_pressure_pct = {-3.0, -3.0};
  ListingPhysics sw;
  sw.pressure_by_temperature_deviation = true;
  const Atmosphere std_atm(AtmosphereSpec{AtmosphereModel::Legacy1962, {}, {}, {}});
  const double p0 = std_atm.at(500.0).pressure_Pa;
  BOOST_TEST(Atmosphere(s, sw).at(500.0).pressure_Pa == p0 * 1.05, tt::tolerance(1e-15));
  BOOST_TEST(Atmosphere(s).at(500.0).pressure_Pa == p0 * 0.97, tt::tolerance(1e-15));
}

// ATMOS in its own units (ft, slug/ft³, ft/s), computed here as the listing does.
BOOST_AUTO_TEST_CASE(imperial_atmosphere_matches_atmos_in_its_units) {
  ListingPhysics sw;
  sw.imperial_atmosphere = true;
  const Atmosphere atm(AtmosphereSpec{AtmosphereModel::Legacy1962, {}, {}, {}}, sw);
  for (double alt_ft : {0.0, 5000.0, 30000.0}) {
    const double R = 20855531. / (alt_ft + 20855531.);
    const double H = .3048 * alt_ft * R;
    const double TK = 288.15 - 0.0065 * H;
    const double PN = 101300. * std::pow(TK / 288.15, 5.255);
    const double RHO = 6.75976E-6 * PN / TK, VS = 65.7688 * std::sqrt(TK);
    const AtmosphereState a = atm.at(alt_ft * kFt);
    // 1e-13: the same formulas with ALT = h/0.3048 rounded once (the exponent 5.255 amplifies it).
    BOOST_TEST(a.temperature_K == TK, tt::tolerance(1e-13));
    BOOST_TEST(a.pressure_Pa == PN, tt::tolerance(1e-13));
    BOOST_TEST(a.density_kgpm3 == RHO * 14.593902937206 / (kFt * kFt * kFt), tt::tolerance(1e-13));
    BOOST_TEST(a.sound_speed_mps == VS * kFt, tt::tolerance(1e-13));
  }
  // The report's SI density constant is 2.0e-4 above the listing's (the table).
  const double r = Atmosphere(AtmosphereSpec{AtmosphereModel::Legacy1962, {}, {}, {}}).at(0.0).density_kgpm3 /
                   atm.at(0.0).density_kgpm3;
  BOOST_TEST(r - 1.0 == 2.0e-4, tt::tolerance(0.05));  // 5 %: the two constants agree to 2 digits in their ratio
  // Gravity: G = 32.1741·R² with RE = 20855531 ft.
  Vehicle v = two_stage();
  apply_listing1983(v);
  BOOST_TEST(v.gravity.g0_mps2 == 32.1741 * kFt);
  BOOST_TEST(v.gravity.r_earth_m == 20855531.0 * kFt);
}

// (A2,9a): the listing's roll moment of thrust is THR·TORQL·CFX only.
BOOST_AUTO_TEST_CASE(no_roll_moment_from_the_thrust_point_arm) {
  Vehicle v = two_stage();
  const Eigen::Vector3d cg(1.0, 0.0, 0.0);
  ThrustOutput bal, lis;
  Propulsion(v).evaluate(0.5, 0.5, cg, bal, {});
  Vehicle lv = v;
  lv.listing.no_thrust_offset_roll = true;
  Propulsion(lv).evaluate(0.5, 0.5, cg, lis, {});
  BOOST_TEST(lis.moment_B.x() == v.stages[0].nozzle_torque_m * lis.force_B.x(), tt::tolerance(1e-15));
  BOOST_TEST(std::abs(bal.moment_B.x() - lis.moment_B.x()) > 1e-3 * std::abs(lis.moment_B.x()));
  BOOST_TEST(bal.moment_B.y() == lis.moment_B.y());  // pitch and yaw unchanged, bit for bit
  BOOST_TEST(bal.moment_B.z() == lis.moment_B.z());
}

// CNVGR = 0.017453, CNVRG = 57.296, GRVO = 32.174 inside the run.
BOOST_AUTO_TEST_CASE(five_digit_constants_rescale_what_the_listing_converts) {
  const Vehicle v = two_stage();
  Vehicle lv = v;
  apply_listing1983(lv);
  const Deck d = read_deck(kFixtures + "two_stage.dat");
  // 1e-15: one rescaling of an exactly converted value.
  BOOST_TEST(lv.launch.theta0_rad == d.theto * 0.017453, tt::tolerance(1e-15));
  BOOST_TEST(lv.launch.p0_radps == d.po * 0.017453, tt::tolerance(1e-15));
  // 1e-13: the slug in kg, 14.593902937206, is written here to 14 digits (2.5e-14 relative).
  BOOST_TEST(lv.airframe.mass_kg == d.wtape / 32.174 * 14.593902937206, tt::tolerance(1e-13));
  BOOST_TEST(lv.aero.cn_alpha[1] == d.mach[1].cnat * 57.296, tt::tolerance(1e-15));
  BOOST_TEST(lv.aero.clp == d.clp * 57.296, tt::tolerance(1e-15));
  // The mass flow T/(Isp·g0) becomes the listing's WTSD/GRVO: (THR/SPIMP)/32.174 slug/s.
  const double flow = 1000.0 / (lv.motor_types[0].isp_s * kIspG0);
  BOOST_TEST(flow == 1000.0 / 4.4482216152605 / d.motors[0].spimp / 32.174 * 14.593902937206, tt::tolerance(1e-13));
  Vehicle twice = lv;
  apply_listing1983(twice);  // a second application changes nothing
  BOOST_TEST(twice.airframe.mass_kg == lv.airframe.mass_kg);
}

// AL has no pseudo-fin term: r_fin × ΔF's roll part (an off-axis cg) is dropped.
BOOST_AUTO_TEST_CASE(no_pseudo_fin_roll_arm) {
  const Vehicle v = two_stage();
  AeroInput in;
  in.airspeed_B = Vec3(200.0, 3.0, 5.0);
  in.density = 1.1;
  in.cg_R = Vec3(1.0, 0.01, 0.02);  // off the axis
  AeroOutput bal, lis;
  ListingPhysics sw;
  sw.no_fin_roll_arm = true;
  Aerodynamics(v.aero).evaluate(in, bal);
  Aerodynamics(v.aero, sw).evaluate(in, lis);
  AeroSpec nofin = v.aero;
  nofin.pf_cl_alpha = 0.0;
  AeroOutput bare;
  Aerodynamics(nofin).evaluate(in, bare);
  BOOST_TEST(lis.moment_B.x() == bare.moment_B.x(), tt::tolerance(1e-14));  // the fin adds no roll
  BOOST_TEST(std::abs(bal.moment_B.x() - bare.moment_B.x()) > 1e-6);
  BOOST_TEST(lis.moment_B.y() == bal.moment_B.y());
}

// INTEQ extrapolates linearly beyond both ends (Mach, wind, atmosphere deviations).
BOOST_AUTO_TEST_CASE(tables_extrapolated_linearly) {
  ListingPhysics sw;
  sw.table_extrapolation = true;
  WindSpec w{{0.0, 1000.0}, {10.0, 20.0}, {0.0, 0.0}, {0.0, 0.0}};
  BOOST_TEST(Wind(w, sw).at_I(3000.0).x() == 40.0, tt::tolerance(1e-14));
  BOOST_TEST(Wind(w).at_I(3000.0).x() == 20.0);
  AtmosphereSpec a{AtmosphereModel::Legacy1962, {0.0, 1000.0}, {0.0, 1.0}, {0.0, 0.0}};
  const double T0 = Atmosphere(AtmosphereSpec{AtmosphereModel::Legacy1962, {}, {}, {}}).at(2000.0).temperature_K;
  BOOST_TEST(Atmosphere(a, sw).at(2000.0).temperature_K == T0 * 1.02, tt::tolerance(1e-14));
  const Vehicle v = two_stage();  // Mach table 0, 0.8, 1.5
  AeroInput in;
  in.airspeed_B = Vec3(2.2 * 340.0, 0.0, 0.0);
  in.sound_speed = 340.0;
  in.density = 1.0;
  AeroOutput lin, held;
  Aerodynamics(v.aero, sw).evaluate(in, lin);
  Aerodynamics(v.aero).evaluate(in, held);
  const auto& cd = v.aero.cd;
  BOOST_TEST(held.cd == cd[2]);
  BOOST_TEST(lin.cd == cd[2] + (cd[2] - cd[1]) * (2.2 - 1.5) / (1.5 - 0.8), tt::tolerance(1e-14));
}

// Each switch alone changes the deck's OUTAB summary; all of them make `physics: listing1983`.
// The printed numbers are the docs/legacy.md §5 table.
BOOST_AUTO_TEST_CASE(each_switch_acts_on_the_two_stage_deck) {
  const Vehicle base = two_stage();
  const Flown ref = fly(base);
  Vehicle all = base;
  apply_listing1983(all);
  const Flown lis = fly(all);
  BOOST_TEST_MESSAGE("listing1983 vs balsim physics, worst summary change: " << worst_summary_change(lis.tot, ref.tot));
  using M = bool ListingPhysics::*;
  const std::map<std::string, M> switches = {
      {"thrust_angles_swapped", &ListingPhysics::thrust_angles_swapped},
      {"pressure_by_temperature_deviation", &ListingPhysics::pressure_by_temperature_deviation},
      {"no_thrust_offset_roll", &ListingPhysics::no_thrust_offset_roll},
      {"imperial_atmosphere", &ListingPhysics::imperial_atmosphere},
      {"five_digit_constants", &ListingPhysics::five_digit_constants},
      {"no_fin_roll_arm", &ListingPhysics::no_fin_roll_arm},
      {"negative_propellant", &ListingPhysics::negative_propellant},
      {"wrap_phi", &ListingPhysics::wrap_phi},
      {"table_extrapolation", &ListingPhysics::table_extrapolation}};
  for (const auto& [name, m] : switches) {
    ListingPhysics one;
    one.*m = true;
    Vehicle v = base;
    apply_listing1983(v, one);
    const Flown f = fly(v);
    const double change = worst_summary_change(f.tot, ref.tot);
    BOOST_TEST_MESSAGE("switch " << name << " alone: worst summary change " << change);
    // Every switch must act on this deck. wrap_phi only re-expresses the roll angle: its effect
    // is the round-off of sin/cos of φ and φ − 2πk (> 0, far below the others).
    BOOST_TEST(change > 0.0, name);
    if (name == "wrap_phi") {
      BOOST_TEST_MESSAGE("largest |phi| of the rows [rad]: wrapped " << f.max_abs_phi << ", balsim " << ref.max_abs_phi);
      BOOST_TEST(f.max_abs_phi < 6.28318531, name);     // AMOD keeps |φ| below 2π
      BOOST_TEST(ref.max_abs_phi > 2 * 6.28318531, name);  // unwrapped, the deck turns more than twice
    }
    if (name == "negative_propellant") {
      const std::size_t mp = f.m_prop;
      BOOST_TEST_MESSAGE("final propellant [kg]: listing " << f.y[mp] << ", balsim " << ref.y[mp]);
      // The table burns 7.6016 lb, 7.59 lb are loaded: the listing burns on to −0.0116 lb
      // (−5.3e-3 kg); balsim's flow stops at exhaustion (its state is then off 0 by the Riemann
      // sum's error, at most one frozen flow × h/2 ≈ 3 kg/s × 1e-3 s).
      BOOST_TEST(f.y[mp] < -3e-3, name);
      BOOST_TEST(f.y[mp] < ref.y[mp] - 1e-3, name);
    }
  }
}

namespace {

/// tests/fixtures/single_stage.dat with cards (1-based) replaced.
Vehicle single_stage_with(const std::map<int, std::string>& cards) {
  std::ifstream f(kFixtures + "single_stage.dat");
  std::string s, line;
  for (int n = 1; std::getline(f, line); ++n) s += (cards.count(n) ? cards.at(n) : line) + "\n";
  return deck_to_vehicle(parse_deck(s, "single_stage_edited.dat"));
}

/// Every pass's launch mode of a legacy run: how many passes statement 202 constrained.
long constrained_rows(const Vehicle& v, double* first_u_dot = nullptr) {
  const SixDof sys(v);
  long n = 0;
  std::vector<double> y0;
  integrate_legacy(sys, LegacySettings{}, [&](const Record& x) {
    if (x.mode == static_cast<int>(LaunchMode::Sliding)) ++n;
    if (y0.empty()) y0.assign(x.y.begin(), x.y.end());
  });
  if (first_u_dot != nullptr) *first_u_dot = y0.empty() ? 0.0 : y0[sys.layout().v_B];
  return n;
}

}  // namespace

// `IF(S-SGUID) 202,202,230`: SGUID = 0 still constrains the pass at s = 0; SGUID < 0 none.
BOOST_AUTO_TEST_CASE(negative_sguid_is_no_launcher) {
  const Vehicle zero = single_stage_with({{3, "       0.0       0.0"}});
  const Vehicle neg = single_stage_with({{3, "      -1.0       0.0"}});
  BOOST_TEST(neg.launch.rail_length_m == -0.3048);  // kept negative: "no launcher"
  // SGUID = 0: the t = 0 row is under statement 202 (s = 0 ≤ 0), and stays so while the thrust
  // is below the weight (UD clamped at 0: the vehicle does not move, s stays 0).
  BOOST_TEST(constrained_rows(zero) >= 1);
  BOOST_TEST(constrained_rows(neg) == 0);
  // balsim's integrators: any rail length <= 0 is free flight from t = 0.
  BOOST_TEST(static_cast<int>(SixDof(neg).initial_mode()) == static_cast<int>(LaunchMode::Free));
}

// A deck with zero motor case and propellant weights converts and flies: a coasting round
// (UO = 2000 ft/s, the motor's ignition after TSTOP).
BOOST_AUTO_TEST_CASE(zero_case_and_propellant_masses_fly) {
  const Vehicle v = single_stage_with({{5, "    2000.0       0.0       0.0"},
                                       {23, "       0.0       0.0     203.0       1.0       1.0"},
                                       {50, "     100.0    4.5938       0.0       0.0       0.0       0.0"}});
  BOOST_TEST(v.motor_types[0].case_mass_kg == 0.0);
  BOOST_TEST(v.motor_types[0].propellant_mass_kg == 0.0);
  Vehicle e = v;
  e.sim.attitude = AttitudeRep::Euler;
  const SixDof sys(e);
  LegacyTotals tot;
  const auto r = integrate_legacy(sys, LegacySettings{}, [](const Record&) {}, &tot);
  BOOST_TEST(r.status != Status::SolverFailure, r.message);
  BOOST_TEST(tot.flight_time_s > 0.0);
  BOOST_TEST(r.y_final[sys.layout().m_prop] == 0.0);  // balsim: no propellant, no flow
}

// The command line: `--integrator legacy` integrates Euler angles unless told otherwise, and
// `--physics listing1983` gives the library's listing1983 numbers; `physics:` in a vehicle file.
BOOST_AUTO_TEST_CASE(cli_attitude_default_and_physics_option) {
  namespace fs = std::filesystem;
  const fs::path d = balsim::testing::fresh_dir("legacy_listing", "cli");
  const std::string deck = kFixtures + "two_stage.dat";
  const auto summary = [&](const std::string& name) {
    return nlohmann::json::parse(balsim::testing::slurp(d / name / "summary.json"));
  };
  const auto run = [&](const std::string& args, const std::string& name) {
    return balsim::testing::run_balsim("run '" + deck + "' --integrator legacy -q --output-dir '" +
                                       (d / name).string() + "' " + args, d / "log");
  };
  BOOST_TEST_REQUIRE(run("", "euler") == 0);
  BOOST_TEST_REQUIRE(run("--attitude quaternion", "quat") == 0);
  BOOST_TEST_REQUIRE(run("--physics listing1983", "listing") == 0);
  BOOST_TEST(summary("euler")["settings"]["attitude"] == "euler");
  BOOST_TEST(summary("quat")["settings"]["attitude"] == "quaternion");
  BOOST_TEST(!summary("euler")["settings"].contains("physics"));
  BOOST_TEST(summary("listing")["settings"]["physics"] == "listing1983");
  Vehicle all = two_stage();
  apply_listing1983(all);
  const Flown lib = fly(all);
  // The CLI's summary holds OUTAB's values of the same run: equal to the last bit.
  BOOST_TEST(summary("listing")["apogee_m"].get<double>() == lib.tot.apogee_m);
  BOOST_TEST(summary("listing")["range_m"].get<double>() == lib.tot.range_x_m);
  BOOST_TEST(summary("euler")["apogee_m"].get<double>() == fly(two_stage()).tot.apogee_m);
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(vehicle_file_physics_key) {
  const std::string dir = std::string(BALSIM_SOURCE_DIR) + "/vehicles";
  const std::string text = balsim::testing::slurp(dir + "/mk66.yaml");
  const Vehicle plain = parse_vehicle_yaml(text, "mk66.yaml", dir);
  const Vehicle lis = parse_vehicle_yaml("physics: listing1983\n" + text, "mk66.yaml", dir);
  BOOST_TEST(!plain.listing.any());
  BOOST_TEST((lis.listing == ListingPhysics::all()));
  BOOST_TEST(lis.launch.theta0_rad == plain.launch.theta0_rad * (0.017453 / (std::numbers::pi / 180.0)));
  BOOST_TEST((lis.atmosphere.model == AtmosphereModel::Legacy1962));  // the listing's troposphere
  try {
    parse_vehicle_yaml("physics: listing1982\n" + text, "mk66.yaml", dir);
    BOOST_FAIL("expected an InputError");
  } catch (const InputError& e) {
    BOOST_TEST(std::string(e.what()).find("physics") != std::string::npos, e.what());
    BOOST_TEST(e.line() == 1);
  }
}

// --- The switches found by the parity with the compiled listing (docs/legacy.md §7) ---

namespace {

/// The worst OUTAB summary change of a legacy run of `base` when only switch `m` is added to
/// ListingPhysics::all() minus it (so that the switch is seen in the listing's own physics).
double effect_of(const Vehicle& base, bool ListingPhysics::*m) {
  ListingPhysics without = ListingPhysics::all();
  without.*m = false;
  Vehicle a = base, b = base;
  apply_listing1983(a, ListingPhysics::all());
  apply_listing1983(b, without);
  return worst_summary_change(fly(a).tot, fly(b).tot);
}

}  // namespace

// INTPL: the first segment J with (X−TX(J))(X−TX(J+1)) − 1e-4 ≤ 0. single_stage's table starts
// 0 → 1304.3 lbf over 12 ms, then 1304.3 → 1400 lbf over 25 ms.
BOOST_AUTO_TEST_CASE(intpl_bracket_tolerance_extrapolates_past_a_breakpoint) {
  const Vehicle v = deck_to_vehicle(read_deck(kFixtures + "single_stage.dat"));
  Vehicle lv = v;
  lv.listing.intpl_bracket_tolerance = true;
  const double lbf = 4.4482216152605;
  // τ = 13 ms: 0.013·0.001 = 1.3e-5 ≤ 1e-4 → the first segment, extrapolated.
  BOOST_TEST(Propulsion(lv).stage_at(0, 0.013, 0.013).thrust_N == 1304.3 * 0.013 / 0.012 * lbf, tt::tolerance(1e-13));
  BOOST_TEST(Propulsion(v).stage_at(0, 0.013, 0.013).thrust_N ==
                 (1304.3 + (1400.0 - 1304.3) * 0.001 / 0.025) * lbf, tt::tolerance(1e-13));
  // τ = 18 ms: 0.018·0.006 = 1.08e-4 > 1e-4 → the second segment, as balsim.
  BOOST_TEST(Propulsion(lv).stage_at(0, 0.018, 0.018).thrust_N ==
                 Propulsion(v).stage_at(0, 0.018, 0.018).thrust_N, tt::tolerance(1e-13));
  const double change = effect_of(v, &ListingPhysics::intpl_bracket_tolerance);
  BOOST_TEST_MESSAGE("intpl_bracket_tolerance on single_stage.dat: worst summary change " << change);
  BOOST_TEST(change > 1e-5);  // the parity run measured 6e-4 on range (THETO 45°); 20x margin
}

// 304 is inclusive: at TIME = TIG + CTHRT·τ_last exactly the stage thrusts with the last value.
BOOST_AUTO_TEST_CASE(burnout_inclusive_thrusts_at_the_last_table_point) {
  // tests/fixtures/burnout_inclusive.dat: single_stage.dat with a table ending at 1.125 s on
  // 146.6 lbf and dyadic steps (1/128, 1/256 s), so that TIME reaches 1.125 exactly (every half
  // step is exact in binary). The deck is in the ctest listing1983_parity (docs/legacy.md §7).
  const Vehicle v = deck_to_vehicle(read_deck(kFixtures + "burnout_inclusive.dat"));
  Vehicle lv = v;
  lv.listing.burnout_inclusive = true;
  const double tbo = 1.125, lbf = 4.4482216152605;
  BOOST_TEST(Propulsion(lv).stage_at(0, tbo, tbo).thrust_N == 146.6 * lbf, tt::tolerance(1e-14));
  BOOST_TEST(Propulsion(v).stage_at(0, tbo, tbo).thrust_N == 0.0);  // balsim: the right limit
  BOOST_TEST(Propulsion(lv).stage_at(0, std::nextafter(tbo, 2.0), std::nextafter(tbo, 2.0)).thrust_N == 0.0);
  const double change = effect_of(v, &ListingPhysics::burnout_inclusive);
  BOOST_TEST_MESSAGE("burnout_inclusive on burnout_inclusive.dat: worst summary change " << change);
  BOOST_TEST(change > 0.0);
}

// The listing's cg term of the thrust roll moment (NOROL = −1): EML − FEZ·YCGT − FEY·ZCGT.
BOOST_AUTO_TEST_CASE(no_thrust_offset_roll_keeps_the_cg_term) {
  Vehicle lv = two_stage();
  lv.listing.no_thrust_offset_roll = true;
  const Eigen::Vector3d cg(1.0, 0.01, 0.02);  // F_R, off the axis
  ThrustOutput out;
  Propulsion(lv).evaluate(0.5, 0.5, cg, out, {});
  // F_B cg = (−x, y, −z)_R: YCGT = 0.01, ZCGT = 0.02 in F_R; FEY, FEZ the F_B force.
  const double expect = lv.stages[0].nozzle_torque_m * out.force_B.x() - out.force_B.z() * 0.01 - out.force_B.y() * 0.02;
  BOOST_TEST(out.moment_B.x() == expect, tt::tolerance(1e-12));  // sums of three products, reordered
  BOOST_TEST(std::abs(out.force_B.z() * 0.01 + out.force_B.y() * 0.02) > 1e-3 * std::abs(expect));  // the term matters
}

// FSMOT recomputed for burning stages only; no products from NMOT ≠ 1 stages.
BOOST_AUTO_TEST_CASE(multi_motor_simplifications) {
  Vehicle v = deck_to_vehicle(read_deck(kFixtures + "multi_motor.dat"));
  // multi_motor.dat: stage 1 (1 motor, TIG 0, burns to 1.113 s), stage 2 (2 motors, TIG 0, to
  // 0.45·0.95 s), stage 3 (3 motors, TIG 2.5 s, to 2.5 + 0.4275 s).
  Vehicle lv = v;
  lv.listing.multi_motor_simplifications = true;
  const Propulsion prop(lv);
  const double third = 2.0 / 3.0;
  const std::map<double, std::array<double, 3>> expect = {
      {0.1, {1.0, 1.0, 1.0}},       // stage 3 not burning: stage 2's value
      {2.0, {1.0, 1.0, 1.0}},       // nothing burns: the last to burn was stage 1
      {2.6, {third, third, third}}, // stage 3 burns; stages 1, 2 carry the previous pass's 2/3
      {5.0, {third, third, third}}};
  for (const auto& [t, e] : expect) {
    std::array<double, 3> f{};
    prop.listing_fsmot(t, f);
    for (int i = 0; i < 3; ++i) BOOST_TEST(f[i] == e[i], "t = " << t << " stage " << i + 1);
  }
  // Stage 3's propellant summed with FSMOT 1 instead of 2/3 at t = 0.1: ΔI_xx = P·r²·(1 − 2/3)
  // (its key motor at r = RPROP; the third motor on the axis).
  const SixDof sys(v), lsys(lv);
  std::vector<double> P = sys.mass_model().loaded_propellant_kg(), flow(3, 0.0);
  MassProperties exact, listing;
  sys.mass_model().evaluate(P, flow, exact);
  std::array<double, 3> f{};
  prop.listing_fsmot(0.1, f);
  lsys.mass_model().evaluate(P, flow, listing, f);
  const double r3 = lv.stages[2].propellant_cg.r_m;
  BOOST_TEST(listing.inertia_B(0, 0) - exact.inertia_B(0, 0) == P[2] * r3 * r3 / 3.0, tt::tolerance(1e-9));  // a difference of sums ≈ 4e-3 of them
  // A mirrored pair off both axes has I_yz = −Σ m y z ≠ 0; the listing adds none.
  Vehicle pair = v;
  pair.stages[1].propellant_cg.phi_rad = std::numbers::pi / 4;
  pair.stages[1].case_cg.phi_rad = std::numbers::pi / 4;
  Vehicle lpair = pair;
  lpair.listing.multi_motor_simplifications = true;
  const SixDof ps(pair), lps(lpair);
  const std::array<double, 3> ones{1.0, 1.0, 1.0};
  ps.mass_model().evaluate(P, flow, exact);
  lps.mass_model().evaluate(P, flow, listing, ones);
  const Vehicle& pv = pair;
  const auto yz = [](const Cylindrical& c) { return c.r_m * c.r_m * std::cos(c.phi_rad) * std::sin(c.phi_rad); };
  const double pair_yz = 2.0 * pv.motor_types[1].propellant_mass_kg * yz(pv.stages[1].propellant_cg) +
                         2.0 * pv.motor_types[1].case_mass_kg * yz(pv.stages[1].case_cg);
  BOOST_TEST(std::abs(exact.inertia_B(1, 2) - listing.inertia_B(1, 2)) == std::abs(pair_yz), tt::tolerance(1e-9));
  const double change = effect_of(v, &ListingPhysics::multi_motor_simplifications);
  BOOST_TEST_MESSAGE("multi_motor_simplifications on multi_motor.dat: worst summary change " << change);
  BOOST_TEST(change > 0.0);
}

// FSMOT is a static of MAIN, set at 304 by a burning stage only: the value a block pass sums a
// stage with is the one the previous block pass left, not one found from TIME. multi_motor.dat
// coasts with DEL1 = 0.01 s before stage 3 (3 motors, FSMOT 2/3) ignites at 2.5 s: the block
// passes are 2.499 (half step, nothing burning: FSMOT stays stage 1's 1) and 2.504 (stage 3 on).
BOOST_AUTO_TEST_CASE(multi_motor_fsmot_carried_from_the_previous_block_pass) {
  Vehicle v = deck_to_vehicle(read_deck(kFixtures + "multi_motor.dat"));
  v.listing.multi_motor_simplifications = true;
  const Propulsion prop(v);
  const double third = 2.0 / 3.0;
  std::array<double, 3> f{};
  // Loop 500 leaves the last stage's value (NaN: no pass yet); stage 3 not burning at 0.1.
  BOOST_TEST(prop.listing_fsmot_pass(0.1, std::nan(""), f) == 1.0);  // stage 1 burns: 1
  BOOST_TEST(prop.listing_fsmot_pass(2.499, 1.0, f) == 1.0);         // nothing burns: kept
  BOOST_TEST(prop.listing_fsmot_pass(2.499, third, f) == third);
  BOOST_TEST(prop.listing_fsmot_pass(2.504, 1.0, f) == third);       // stage 3 sets it, last
  BOOST_TEST((f == std::array<double, 3>{1.0, 1.0, third}));         // stages 1, 2: the carry
  prop.listing_fsmot(2.504, f);  // the function of TIME: the latest burner before 2.504 is stage 3
  BOOST_TEST((f == std::array<double, 3>{third, third, third}));
  // The loop's block at 2.504 after the one at 2.499 sums stage 2's pair with 1: I_xx larger
  // than a block that had seen stage 3 burn (after 2.503) by stage 2's P·r²·(1 − 2/3).
  const SixDof sys(v);
  std::vector<double> y = sys.initial_state();
  const std::size_t m2 = sys.layout().m_prop + 1;
  y[sys.layout().m_prop] = 0.0;  // stage 1 burnt out; stage 2 keeps what it has (a coast)
  FrozenBlock after_coast, after_burn;
  legacy_block(sys, 0.5, y, std::nan(""), after_coast);  // stage 1 burning: FSMOT = 1
  BOOST_TEST(after_coast.fsmot_left == 1.0);
  legacy_block(sys, 2.499, y, std::nan(""), after_coast);
  legacy_block(sys, 2.504, y, std::nan(""), after_coast);
  legacy_block(sys, 2.503, y, std::nan(""), after_burn);
  legacy_block(sys, 2.504, y, std::nan(""), after_burn);
  BOOST_TEST(after_coast.weighed_fsmot[1] == 1.0);
  BOOST_TEST(after_burn.weighed_fsmot[1] == third);
  BOOST_TEST(after_coast.fsmot_left == third);  // both leave stage 3's value for the next pass
  BOOST_TEST(after_burn.fsmot_left == third);
  const double r2 = v.stages[1].propellant_cg.r_m;
  BOOST_TEST(after_coast.mass.inertia_B(0, 0) - after_burn.mass.inertia_B(0, 0) == y[m2] * r2 * r2 / 3.0,
             tt::tolerance(1e-9));  // a difference of two sums that agree to ~1e-2
}

// `balsim import-deck` writes NALTA = 1's factors (environment.listing_density_factor,
// listing_sound_factor): the converted vehicle file flown with physics listing1983 gives the
// deck's numbers. Tolerance 1e-12: the file holds every number in its shortest round-trip form,
// so the two runs should agree bit for bit; 1e-12 leaves room for nothing but round-off.
BOOST_AUTO_TEST_CASE(nalta1_factors_survive_the_vehicle_file) {
  const Vehicle deck = deck_to_vehicle(read_deck(kFixtures + "atmos_abs.dat"));
  std::ostringstream out;
  write_vehicle_yaml(deck, out);
  const std::string text = out.str();
  BOOST_TEST(text.find("listing_density_factor: ") != std::string::npos);
  Vehicle from_deck = deck, from_file = parse_vehicle_yaml(text, "atmos_abs.yaml", "");
  BOOST_TEST(from_file.atmosphere.listing_density_factor == deck.atmosphere.listing_density_factor);
  BOOST_TEST(from_file.atmosphere.listing_sound_factor == deck.atmosphere.listing_sound_factor);
  // The factors the file gave before: none (the deviation rows only).
  Vehicle without = from_file;
  without.atmosphere.listing_density_factor = without.atmosphere.listing_sound_factor = 0.0;
  for (Vehicle* v : {&from_deck, &from_file, &without}) apply_listing1983(*v);
  const Flown a = fly(from_deck), b = fly(from_file), c = fly(without);
  BOOST_TEST(worst_summary_change(b.tot, a.tot) <= 1e-12);
  for (std::size_t i = 0; i < a.y.size(); ++i)
    BOOST_TEST(std::abs(b.y[i] - a.y[i]) <= 1e-12 * std::max(1.0, std::abs(a.y[i])), "state " << i);
  const double lost = worst_summary_change(c.tot, a.tot);
  BOOST_TEST_MESSAGE("atmos_abs.dat flown without NALTA = 1's factors: worst summary change " << lost);
  BOOST_TEST(lost > 1e-3);  // measured 4.8e-2 (max q̄): what the file lost before it carried them
  // Both or neither, each > 0.
  const std::size_t at = text.find("  listing_sound_factor: ");
  const std::string alone = text.substr(0, at) + text.substr(text.find('\n', at) + 1);
  BOOST_CHECK_EXCEPTION(parse_vehicle_yaml(alone, "alone.yaml", ""), InputError, [](const InputError& e) {
    return e.key().find("listing_density_factor") != std::string::npos;
  });
  std::string zero = text;
  zero.replace(zero.find("listing_sound_factor: ") + 22, 1, "-");
  BOOST_CHECK_EXCEPTION(parse_vehicle_yaml(zero, "zero.yaml", ""), InputError, [](const InputError& e) {
    return e.key().find("listing_sound_factor") != std::string::npos;
  });
}

// NALTA = 1: RHFCT, VSFCT from ATMOS at ALTO (tests/fixtures/atmos_abs.dat: 295 K, 2050 lb/ft²).
BOOST_AUTO_TEST_CASE(nalta1_constant_factors) {
  const Vehicle v = deck_to_vehicle(read_deck(kFixtures + "atmos_abs.dat"));
  const double alt = 100.0;  // ALTO [ft]
  const double R = 20855531. / (alt + 20855531.), TK = 288.15 - 0.0065 * (.3048 * alt * R);
  const double PP = 0.020885 * 101300. * std::pow(TK / 288.15, 5.255);
  BOOST_TEST(v.atmosphere.listing_density_factor == 2050.0 * TK / (PP * 295.0), tt::tolerance(1e-15));
  BOOST_TEST(v.atmosphere.listing_sound_factor == std::sqrt(295.0 / TK), tt::tolerance(1e-15));
  ListingPhysics sw;
  sw.imperial_atmosphere = sw.nalta1_factors = true;
  AtmosphereSpec bare = v.atmosphere;
  bare.dev_alt_m.clear(), bare.dev_temperature_pct.clear(), bare.dev_pressure_pct.clear();
  bare.listing_density_factor = bare.listing_sound_factor = 0.0;
  for (double h : {0.0, 3000.0}) {
    const AtmosphereState a = Atmosphere(v.atmosphere, sw).at(h), s = Atmosphere(bare, sw).at(h);
    BOOST_TEST(a.density_kgpm3 == s.density_kgpm3 * v.atmosphere.listing_density_factor, tt::tolerance(1e-15));
    BOOST_TEST(a.sound_speed_mps == s.sound_speed_mps * v.atmosphere.listing_sound_factor, tt::tolerance(1e-15));
  }
  const double change = effect_of(v, &ListingPhysics::nalta1_factors);
  BOOST_TEST_MESSAGE("nalta1_factors on atmos_abs.dat: worst summary change " << change);
  BOOST_TEST(change > 0.0);
}
