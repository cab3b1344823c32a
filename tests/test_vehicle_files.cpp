// The shipped vehicles (vehicles/*.yaml) and thrust files: every file loads, round-trips,
// is statically stable with at least one calibre of margin in every mass state; the Mk66
// data are the published numbers; the thrust readers follow the documented conventions.
#define BOOST_TEST_MODULE vehicle_files
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <sstream>

#include "balsim/io/rasp_eng.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "vehicle_yaml_fixture.hpp"

using namespace balsim;
namespace fs = std::filesystem;

namespace {
const fs::path kVehicles = fs::path(BALSIM_SOURCE_DIR) / "vehicles";

std::vector<fs::path> vehicle_files() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kVehicles))
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

/// x of the centre of mass in F_R with propellant fraction f[i] left in stage i.
double x_cg(const Vehicle& v, const std::vector<double>& f) {
  double m = v.airframe.mass_kg + v.payload.mass_kg;
  double mx = v.airframe.mass_kg * v.airframe.cg.x_m + v.payload.mass_kg * v.payload.cg.x_m;
  for (std::size_t i = 0; i < v.stages.size(); ++i) {
    const Stage& s = v.stages[i];
    const MotorType& t = v.motor_types[static_cast<std::size_t>(s.motor_type)];
    const double n = s.motor_count, mp = n * t.propellant_mass_kg * f[i];
    m += n * t.case_mass_kg + mp;
    mx += n * t.case_mass_kg * s.case_cg.x_m + mp * s.propellant_cg.x_m;
  }
  return mx / m;
}
}  // namespace

BOOST_AUTO_TEST_CASE(every_vehicle_file_loads_and_round_trips) {
  const auto files = vehicle_files();
  std::set<std::string> names;
  for (const auto& p : files) names.insert(p.filename().string());
  for (const char* need : {"mk66.yaml", "robot9.yaml", "crv7_bats.yaml"})
    BOOST_TEST(names.count(need) == 1u, need << " missing from vehicles/");
  for (const auto& p : files) {
    BOOST_TEST_CONTEXT(p.filename().string()) {
      const Vehicle v = load_vehicle_yaml(p.string());
      BOOST_TEST(!v.name.empty());
      BOOST_TEST(v.source == p.string());
      std::ostringstream out;
      write_vehicle_yaml(v, out);
      fixture::same_vehicle(parse_vehicle_yaml(out.str(), "rt.yaml", ""), v);
    }
  }
}

BOOST_AUTO_TEST_CASE(every_vehicle_is_statically_stable_by_at_least_one_calibre) {
  for (const auto& p : vehicle_files()) {
    BOOST_TEST_CONTEXT(p.filename().string()) {
      const Vehicle v = load_vehicle_yaml(p.string());
      const double b = v.aero.ref_diameter_m;
      // Ignition groups in time order; within a group's burn the cg moves monotonically
      // between "group full" and "group empty", so those end states bound it.
      std::vector<std::size_t> order(v.stages.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) {
        return v.stages[a].ignition_time_s < v.stages[c].ignition_time_s;
      });
      std::vector<double> f(v.stages.size(), 1.0);
      auto check = [&](double plume_cp, const char* state) {
        const double xcg = x_cg(v, f);
        for (std::size_t k = 0; k < v.aero.mach.size(); ++k) {
          const double xcp = (v.aero.xcp_m[k] + v.aero.dxcp_m) * plume_cp;
          BOOST_TEST((xcp - xcg) / b >= 1.0, state << ", M " << v.aero.mach[k] << ": margin "
                                                    << (xcp - xcg) / b << " cal");
        }
      };
      check(1.0, "before ignition");
      for (std::size_t i : order) {
        check(v.stages[i].plume_cp, "stage ignites");
        f[i] = 0.0;
        check(v.stages[i].plume_cp, "stage burnt out (still burning)");
        check(1.0, "stage burnt out");
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(mk66_eng_file_is_the_published_curve) {
  const ThrustCurve c = read_thrust_file((kVehicles / "data/mk66/Mk66.eng").string());
  BOOST_TEST(c.name == "Mk66");
  BOOST_TEST(c.diameter_m == 0.070);
  BOOST_TEST(c.length_m == 1.060);
  BOOST_TEST(c.propellant_mass_kg == 3.275);
  BOOST_TEST(c.total_mass_kg == 6.192);
  BOOST_TEST(c.maker == "Navy");
  BOOST_REQUIRE_EQUAL(c.t_s.size(), 23u);  // 22 points + the prepended (0, 0)
  BOOST_TEST(c.prepended_origin);
  BOOST_TEST(c.t_s[0] == 0.0);
  BOOST_TEST(c.thrust_N[0] == 0.0);
  BOOST_TEST(c.t_s[1] == 0.012);
  BOOST_TEST(c.thrust_N[1] == 5801.8);
  BOOST_TEST(c.t_s.back() == 1.113);
  BOOST_TEST(c.thrust_N.back() == 0.0);
  // Data README: "total impulse about 6.52 kN*s" — 3 significant digits, so ±5 N·s.
  BOOST_TEST(std::abs(total_impulse(c.t_s, c.thrust_N) - 6520.0) <= 5.0);
}

BOOST_AUTO_TEST_CASE(mk66_vehicle_has_the_converted_public_numbers) {
  const Vehicle v = load_vehicle_yaml((kVehicles / "mk66.yaml").string());
  const double lb = 0.45359237, in = 0.0254;
  // Written to 5 significant digits in the file: relative tolerance 1e-4.
  BOOST_TEST(v.airframe.mass_kg == (15.73 - 6.43) * lb, boost::test_tools::tolerance(1e-4));
  BOOST_TEST(v.motor_types[0].case_mass_kg == 6.43 * lb, boost::test_tools::tolerance(1e-4));
  BOOST_TEST(v.motor_types[0].propellant_mass_kg == (13.65 - 6.43) * lb, boost::test_tools::tolerance(1e-4));
  BOOST_TEST(v.stages[0].thrust_point.x_m == 55.125 * in, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(v.stages[0].case_cg.x_m == (55.125 - 15.70) * in, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(v.aero.ref_area_m2 == std::numbers::pi / 4 * 0.07 * 0.07);  // the loader's default
  BOOST_TEST(v.aero.cmq < 0);                                             // damping is negative
  BOOST_TEST(v.aero.xcp_m[0] == 36.82 * in, boost::test_tools::tolerance(1e-5));  // 5 digits
  BOOST_TEST(v.launch.theta0_rad == std::numbers::pi / 6, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(v.motor_types[0].thrust.x.size() == 23u);
  // Isp chosen so the propellant is used up exactly with the curve: I/(Isp g0) = m_p,
  // to the 5 digits of isp_s (relative 1e-4).
  const auto& m = v.motor_types[0];
  BOOST_TEST(total_impulse(m.thrust.x, m.thrust.y) / (m.isp_s * kIspG0) == m.propellant_mass_kg,
             boost::test_tools::tolerance(1e-4));
}

BOOST_AUTO_TEST_CASE(crv7_class_motor_is_about_twice_the_mk66_burnout_speed) {
  // Design check of the assumed CRV7-class motor (vehicles/README.md): ideal rocket-equation
  // Δv with the Mk66 vehicle's warhead, CRV7-class vs Mk66. "Roughly twice": 1.7 .. 2.3.
  const Vehicle mk = load_vehicle_yaml((kVehicles / "mk66.yaml").string());
  const Vehicle bats = load_vehicle_yaml((kVehicles / "crv7_bats.yaml").string());
  const MotorType &a = mk.motor_types[0], &c = bats.motor_types[0];
  const double w = mk.airframe.mass_kg;
  auto dv = [&](const MotorType& t) {
    return t.isp_s * kIspG0 * std::log((w + t.case_mass_kg + t.propellant_mass_kg) / (w + t.case_mass_kg));
  };
  BOOST_TEST(dv(c) / dv(a) >= 1.7);
  BOOST_TEST(dv(c) / dv(a) <= 2.3);
  // crv7_bats takes the motor masses from the .eng header: 10.52 - 6.92 kg (one rounding).
  BOOST_TEST(c.case_mass_kg == 3.6, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(c.propellant_mass_kg == 6.92);
}

BOOST_AUTO_TEST_CASE(thrust_readers_follow_the_documented_conventions) {
  // .eng starting at t = 0: nothing prepended; comments after data; CRLF line ends.
  std::istringstream eng("; c\r\nX 29 100 5-7 0.1 0.2 Some Maker ; trailing\r\n0 0\r\n0.5 10 ; c\r\n1 0\r\n");
  const ThrustCurve e = parse_rasp_eng(eng, "x.eng");
  BOOST_TEST(!e.prepended_origin);
  BOOST_TEST(e.t_s == std::vector<double>({0, 0.5, 1}));
  BOOST_TEST(e.delays == "5-7");
  BOOST_TEST(e.maker == "Some Maker");
  BOOST_TEST(total_impulse(e.t_s, e.thrust_N) == 5.0);  // exact in binary: 0.5·10·0.5·2
  // CSV with a header row, comments, spaces.
  std::istringstream csv("# thrust\nt_s, thrust_N\n0, 0\n0.25, 100 # peak\n0.5, 0\n");
  const ThrustCurve c = parse_thrust_csv(csv, "x.csv");
  BOOST_TEST(c.t_s == std::vector<double>({0, 0.25, 0.5}));
  BOOST_TEST(c.thrust_N == std::vector<double>({0, 100, 0}));
  BOOST_TEST(!c.has_masses());
  // A CSV file used from a vehicle file.
  fixture::write_file("files_ok.csv", "t_s,thrust_N\n0,0\n0.1,5000\n1.0,5000\n1.1,0\n");
  const std::string t = fixture::edit(fixture::kMinimal,
      "    thrust:\n      - [0, 0]\n      - [0.1, 5000]\n      - [1.0, 5000]\n      - [1.1, 0]\n",
      "    thrust_file: files_ok.csv\n");
  const Vehicle v = parse_vehicle_yaml(t, "csv.yaml", fixture::scratch_dir());
  const Vehicle w = parse_vehicle_yaml(fixture::kMinimal, "inline.yaml", "");
  BOOST_TEST(v.motor_types[0].thrust.x == w.motor_types[0].thrust.x);
  BOOST_TEST(v.motor_types[0].thrust.y == w.motor_types[0].thrust.y);
  BOOST_CHECK_THROW(read_thrust_file("thrust.txt"), InputError);  // unknown extension
}
