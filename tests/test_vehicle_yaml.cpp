// The YAML vehicle format: SI values of a minimal file, defaults, write → parse round trip,
// the reserved cases: list. Bad input: tests/test_vehicle_yaml_errors.cpp.
#define BOOST_TEST_MODULE vehicle_yaml
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>
#include <sstream>

#include "balsim/io/vehicle_yaml.hpp"
#include "vehicle_yaml_fixture.hpp"

using namespace balsim;
using fixture::edit;
using fixture::kMinimal;

namespace {
constexpr double kPi = std::numbers::pi;

Vehicle round_trip(const Vehicle& v, std::string* text = nullptr) {
  std::ostringstream out;
  write_vehicle_yaml(v, out, "written by test_vehicle_yaml\nsecond line");
  if (text) *text = out.str();
  return parse_vehicle_yaml(out.str(), "roundtrip.yaml", fixture::scratch_dir());
}
}  // namespace

BOOST_AUTO_TEST_CASE(minimal_file_loads_with_si_values_and_defaults) {
  const Vehicle v = parse_vehicle_yaml(kMinimal, "minimal.yaml", "");
  BOOST_TEST(v.name == "minimal");
  BOOST_TEST(v.source == "minimal.yaml");
  // Degrees → radians: deg · (π/180) in double; π/4 and 2π are within one rounding of it.
  BOOST_TEST(v.launch.theta0_rad == kPi / 4, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(v.launch.p0_radps == 2 * kPi, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(v.launch.theta0_rad == deg_to_rad(45.0));  // exactly the documented arithmetic
  BOOST_TEST(v.stages[0].case_cg.phi_rad == kPi / 2, boost::test_tools::tolerance(1e-15));
  // SI values pass through unchanged (exact).
  BOOST_TEST(v.airframe.mass_kg == 10.0);
  BOOST_TEST(v.airframe.cg.x_m == 0.8);
  BOOST_TEST(v.airframe.ixx_kgm2 == 0.02);
  BOOST_TEST(v.aero.ref_diameter_m == 0.1);
  BOOST_TEST(v.aero.mach == std::vector<double>({0.0, 2.0}));
  BOOST_TEST(v.aero.cd == std::vector<double>({0.5, 0.6}));
  BOOST_TEST(v.aero.cn_alpha == std::vector<double>({10.0, 9.0}));
  BOOST_TEST(v.aero.xcp_m == std::vector<double>({1.5, 1.6}));
  BOOST_TEST(v.aero.cn_beta.empty());
  BOOST_TEST(v.aero.clp == -10.0);
  BOOST_TEST(v.aero.cmq == -500.0);
  BOOST_REQUIRE_EQUAL(v.motor_types.size(), 1u);
  BOOST_TEST(v.motor_types[0].name == "m1");
  BOOST_TEST(v.motor_types[0].isp_s == 220.0);
  BOOST_TEST(v.motor_types[0].thrust.x == std::vector<double>({0, 0.1, 1.0, 1.1}));
  BOOST_TEST(v.motor_types[0].thrust.y == std::vector<double>({0, 5000, 5000, 0}));
  BOOST_REQUIRE_EQUAL(v.stages.size(), 1u);
  BOOST_TEST(v.stages[0].motor_type == 0);
  BOOST_TEST(v.stages[0].case_cg.r_m == 0.01);
  // Documented defaults.
  BOOST_TEST(v.airframe.izz_kgm2 == v.airframe.iyy_kgm2);  // izz defaults to iyy
  BOOST_TEST(v.aero.cnr == v.aero.cmq);                    // cnr defaults to cmq
  BOOST_TEST(v.aero.ref_area_m2 == kPi / 4 * 0.1 * 0.1);   // same expression as the loader
  BOOST_TEST(v.aero.fxcd == 1.0);
  BOOST_TEST((v.aero.drag_axis == DragAxis::Body));  // BALSIM's axial drag by default
  BOOST_TEST(v.aero.pf_efficiency == 0.0);  // no pseudo_fin block → no pseudo fin
  BOOST_TEST(v.stages[0].name == "stage1");
  BOOST_TEST(v.stages[0].motor_count == 1);
  BOOST_TEST(v.stages[0].plume_drag == 1.0);
  BOOST_TEST(!v.stages[0].failed);
  BOOST_TEST(v.launch.rail_length_m == 0.0);
  BOOST_TEST((v.sim.formulation == Formulation::General));
  BOOST_TEST((v.sim.attitude == AttitudeRep::Quaternion));
  BOOST_TEST(v.sim.t_stop_s == 300.0);
  BOOST_TEST(v.sim.dt_burn_s == 0.002);
  BOOST_TEST((v.atmosphere.model == AtmosphereModel::US1976));
  BOOST_TEST((v.gravity.model == GravityModel::InverseSquare));
  BOOST_TEST(v.observer.x_m == 18500.0);
}

BOOST_AUTO_TEST_CASE(every_section_and_option_is_read) {
  std::string t = edit(kMinimal, "name: minimal\n", R"(format_version: 1
name: "full"
simulation: {formulation: general, attitude: euler, t_stop_s: 50, alt_stop_m: 10,
             sample_dt_s: 0.05, dt_burn_s: 0.001, dt_coast_s: 0.004}
environment:
  atmosphere: legacy1962
  atmosphere_deviations: [[0, 1.5, -2.0], [10000, 3.0, -4.0]]
  gravity: constant
  g0_mps2: 9.81
  earth_radius_m: 6371000
  wind: [[0, 1, 2, 3], [5000, 4, 5, 6]]
observer: {x_m: 100, y_m: 200, z_m: -300, heading_deg: 90}
payload: {mass_kg: 1.5, cg: {x_m: 0.3, r_m: 0.02, phi_deg: 180}}
)");
  t = edit(t, "    columns: [mach, cd, cn_alpha, xcp_m]\n    rows:\n      - [0.0, 0.5, 10.0, 1.5]\n      - [2.0, 0.6, 9.0, 1.6]",
           "    columns: [xcp_m, mach, cn_beta, cd, cn_alpha]\n    rows:\n      - [1.5, 0.0, 9.5, 0.5, 10.0]\n      - [1.6, 2.0, 8.5, 0.6, 9.0]");
  t = edit(t, "  cmq: -500\n", "  cmq: -500\n  cnr: -510\n  fxcd: 1.1\n  fxcn: 0.9\n  dxcp_m: 0.05\n"
              "  cl_delta: 2.0\n  fin_cant_deg: 0.5\n  pseudo_fin: {cl_alpha: 0.3, x_m: 1.9}\n"
              "  drag_axis: airspeed\n");
  t = edit(t, "    thrust:\n", "    thrust_factor: 1.02\n    time_factor: 0.98\n    thrust:\n");
  t = edit(t, "    propellant_cg: {x_m: 1.5}\n", "    propellant_cg: {x_m: 1.5}\n    count: 3\n"
              "    theta_deg: 1\n    delta_deg: 2\n    nozzle_torque_m: 0.001\n    plume_drag: 0.8\n"
              "    plume_normal: 0.9\n    plume_cp: 1.01\n    failed: true\n    burn_fraction: 0.4\n    name: kick\n");
  const Vehicle v = parse_vehicle_yaml(t, "full.yaml", "");
  BOOST_TEST((v.sim.attitude == AttitudeRep::Euler));
  BOOST_TEST(v.sim.dt_coast_s == 0.004);
  BOOST_TEST((v.atmosphere.model == AtmosphereModel::Legacy1962));
  BOOST_TEST(v.atmosphere.dev_pressure_pct == std::vector<double>({-2.0, -4.0}));
  BOOST_TEST((v.gravity.model == GravityModel::Constant));
  BOOST_TEST(v.gravity.r_earth_m == 6371000.0);
  BOOST_TEST(v.wind.w3_mps == std::vector<double>({3, 6}));
  BOOST_TEST(v.observer.psi_rad == kPi / 2, boost::test_tools::tolerance(1e-15));  // one rounding
  BOOST_TEST(v.payload.cg.phi_rad == kPi, boost::test_tools::tolerance(1e-15));     // one rounding
  BOOST_TEST(v.aero.mach == std::vector<double>({0.0, 2.0}));  // columns in any order
  BOOST_TEST(v.aero.cn_beta == std::vector<double>({9.5, 8.5}));
  BOOST_TEST(v.aero.xcp_m == std::vector<double>({1.5, 1.6}));
  BOOST_TEST(v.aero.cnr == -510.0);
  BOOST_TEST((v.aero.drag_axis == DragAxis::Airspeed));
  BOOST_TEST(v.aero.pf_efficiency == 1.0);  // documented default inside a pseudo_fin block
  BOOST_TEST(v.aero.pf_cant_rad == 0.0);
  BOOST_TEST(v.motor_types[0].time_factor == 0.98);
  BOOST_TEST(v.stages[0].motor_count == 3);
  BOOST_TEST(v.stages[0].failed);
  BOOST_TEST(v.stages[0].burn_fraction == 0.4);
  BOOST_TEST(v.stages[0].name == "kick");
  BOOST_TEST(v.stages[0].thrust_delta_rad == deg_to_rad(2.0));
  // ... and all of it survives write → parse unchanged.
  fixture::same_vehicle(round_trip(v), v);
}

BOOST_AUTO_TEST_CASE(write_then_parse_gives_an_identical_vehicle) {
  const Vehicle v = parse_vehicle_yaml(kMinimal, "minimal.yaml", "");
  std::string text;
  const Vehicle w = round_trip(v, &text);
  fixture::same_vehicle(w, v);
  BOOST_TEST(text.rfind("# written by test_vehicle_yaml\n# second line\n", 0) == 0);
  // The writer is deterministic: writing the re-read vehicle gives the same text.
  std::string text2;
  round_trip(w, &text2);
  BOOST_TEST(text2 == text);
}

BOOST_AUTO_TEST_CASE(angles_round_trip_exactly_through_degrees) {
  // Angles that came from degrees come back bit-identical (the writer searches the degree
  // value whose conversion reproduces the radian value).
  Vehicle v = parse_vehicle_yaml(kMinimal, "minimal.yaml", "");
  for (double d : {0.1, 1.0 / 3.0, 12.345678901234567, -89.99, 1e-7, 179.5}) {
    v.launch.psi0_rad = deg_to_rad(d);
    BOOST_TEST(round_trip(v).launch.psi0_rad == v.launch.psi0_rad, "deg " << d);
  }
  // A radian value no degree double maps to exactly: within one ulp (nearest is chosen).
  v.launch.psi0_rad = 0.1;
  const double back = round_trip(v).launch.psi0_rad;
  BOOST_TEST(std::abs(back - 0.1) <= std::nextafter(0.1, 1.0) - 0.1);
}

BOOST_AUTO_TEST_CASE(cases_list_is_reserved_and_kept_verbatim) {
  const std::string t = kMinimal + "cases:\n  - name: hot\n    launch: {elevation_deg: 30}\n"
                                   "  - name: cold\n    environment: {atmosphere: legacy1962}\n";
  const VehicleFile f = parse_vehicle_file(t, "cases.yaml", "");
  BOOST_REQUIRE_EQUAL(f.cases.size(), 2u);
  BOOST_TEST(f.cases[0].name == "hot");
  BOOST_TEST(f.cases[0].line == fixture::line_of(t, "- name: hot"));
  BOOST_TEST(f.cases[0].overrides_yaml.find("elevation_deg: 30") != std::string::npos);
  BOOST_TEST(f.cases[0].overrides_yaml.find("name") == std::string::npos);
  BOOST_TEST(f.cases[1].overrides_yaml.find("legacy1962") != std::string::npos);
  // Overrides are not applied to the vehicle.
  BOOST_TEST(f.vehicle.launch.theta0_rad == deg_to_rad(45.0));
  // A case needs a name.
  const std::string nameless = kMinimal + "cases:\n  - launch: {elevation_deg: 30}\n";
  fixture::expect_error(nameless, fixture::line_of(nameless, "- launch"),
                        {"cases[0].name", "missing required key 'name'"});
}

BOOST_AUTO_TEST_CASE(motors_as_a_list_equal_motors_as_a_map) {
  // "  - name: m1" puts the item's keys in column 5, where the map form has them.
  const std::string t = edit(kMinimal, "motors:\n  m1:\n", "motors:\n  - name: m1\n");
  fixture::same_vehicle(parse_vehicle_yaml(t, "list.yaml", ""),
                        parse_vehicle_yaml(kMinimal, "map.yaml", ""));
}

BOOST_AUTO_TEST_CASE(validate_reports_key_paths_for_a_vehicle_built_in_code) {
  Vehicle v = parse_vehicle_yaml(kMinimal, "minimal.yaml", "");
  validate(v);  // valid as loaded
  v.stages[0].motor_type = 3;
  try {
    validate(v);
    BOOST_ERROR("validate accepted a stage naming motor type 3 of 1");
  } catch (const InputError& e) {
    BOOST_TEST(e.key() == "stages[0].motor");
    BOOST_TEST(e.file().empty());
    BOOST_TEST(std::string(e.what()).find("expected 0..0") != std::string::npos);
  }
  v.stages[0].motor_type = 0;
  v.sim.dt_coast_s = 0;
  BOOST_CHECK_THROW(validate(v), InputError);
}
