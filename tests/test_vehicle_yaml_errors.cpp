// Bad vehicle files: one test case per class of error. Each checks the InputError's file,
// its 1-based line (found by searching the edited text, so the expectation is independent
// of the code under test), the key path and what was expected.
#define BOOST_TEST_MODULE vehicle_yaml_errors
#include <boost/test/unit_test.hpp>

#include <string>

#include "balsim/io/vehicle_yaml.hpp"
#include "vehicle_yaml_fixture.hpp"

using fixture::edit;
using fixture::expect_error;
using fixture::kMinimal;
using fixture::line_of;

namespace {
/// kMinimal with `from` replaced by `to`; the error is expected on the line of `at`.
void bad(const std::string& from, const std::string& to, const std::string& at,
         std::initializer_list<std::string> parts) {
  const std::string t = edit(kMinimal, from, to);
  expect_error(t, line_of(t, at), parts);
}
}  // namespace

BOOST_AUTO_TEST_CASE(yaml_syntax_error_is_an_input_error_with_its_mark) {
  bad("  cg: {x_m: 0.8}", "  cg: {x_m: 0.8", "  ixx_kgm2", {"YAML syntax error"});
  bad("  - motor: m1\n", "  - motor: m1\n   bad indent: 1\n", "bad indent", {"YAML syntax error"});
}

BOOST_AUTO_TEST_CASE(unknown_key_suggests_the_closest_known_key) {
  bad("  mass_kg: 10", "  mas_kg: 10", "mas_kg",
      {"airframe.mas_kg", "unknown key 'mas_kg'", "did you mean 'mass_kg'?", "expected one of:"});
  bad("    ignition_time_s: 0", "    ignition_time: 0", "ignition_time",
      {"stages[0].ignition_time", "did you mean 'ignition_time_s'?"});
  bad("name: minimal", "name: minimal\nlaunh: {}", "launh", {"launh", "did you mean 'launch'?"});
  bad("    columns: [mach, cd, cn_alpha, xcp_m]", "    columns: [mach, cd, cn_alfa, xcp_m]",
      "cn_alfa", {"aerodynamics.mach_table.columns[2]", "did you mean 'cn_alpha'?"});
}

BOOST_AUTO_TEST_CASE(missing_required_key_names_the_section) {
  bad("  mass_kg: 10\n", "", "airframe:", {"airframe.mass_kg", "missing required key 'mass_kg'",
                                           "expected a mass [kg]"});
  bad("  elevation_deg: 45\n", "", "launch:", {"launch.elevation_deg", "an elevation angle [deg]"});
  bad("    isp_s: 220\n", "", "  m1:", {"motors.m1.isp_s", "a specific impulse [s]"});
  bad("    thrust_point: {x_m: 2.0}", "    thrust_point: {r_m: 0.0}", "thrust_point",
      {"stages[0].thrust_point.x_m", "missing required key 'x_m'"});
  const std::string t = kMinimal.substr(kMinimal.find("launch:"));  // no name
  expect_error(t, 1, {"name", "missing required key 'name'"});
}

BOOST_AUTO_TEST_CASE(wrong_type_says_what_was_expected) {
  bad("  mass_kg: 10", "  mass_kg: ten", "mass_kg: ten", {"airframe.mass_kg", "'ten'", "expected a mass"});
  bad("  mass_kg: 10", "  mass_kg: \"10\"", "mass_kg", {"airframe.mass_kg", "(quoted)"});
  bad("  mass_kg: 10", "  mass_kg: [10]", "mass_kg", {"airframe.mass_kg", "a list", "expected a mass"});
  bad("  mass_kg: 10", "  mass_kg:", "mass_kg", {"airframe.mass_kg", "has no value"});
  bad("  cg: {x_m: 0.8}", "  cg: 0.8", "cg: 0.8", {"airframe.cg", "expected a mapping"});
  bad("    ignition_time_s: 0", "    ignition_time_s: 0\n    count: 2.5", "count",
      {"stages[0].count", "'2.5'", "an integer number of motors"});
  bad("    ignition_time_s: 0", "    ignition_time_s: 0\n    failed: maybe", "failed",
      {"stages[0].failed", "expected true or false"});
  bad("      - [0.1, 5000]", "      - [0.1, 5000, 3]", "[0.1, 5000, 3]",
      {"motors.m1.thrust[1]", "a row of 3 values", "expected a row of 2 numbers [t_s, thrust_N]"});
}

BOOST_AUTO_TEST_CASE(nan_and_infinity_are_rejected) {
  bad("  ixx_kgm2: 0.02", "  ixx_kgm2: .nan", "ixx_kgm2", {"airframe.ixx_kgm2", "not NaN or infinity"});
  bad("      - [2.0, 0.6, 9.0, 1.6]", "      - [2.0, 0.6, -.inf, 1.6]", "-.inf",
      {"aerodynamics.mach_table.rows[1].cn_alpha", "finite"});
  bad("  p_dps: 360", "  p_dps: 1e999", "p_dps", {"launch.p_dps", "finite"});
}

BOOST_AUTO_TEST_CASE(non_increasing_tables_are_rejected) {
  bad("      - [2.0, 0.6, 9.0, 1.6]", "      - [0.0, 0.6, 9.0, 1.6]", "[0.0, 0.6",
      {"aerodynamics.mach_table.rows[1]", "strictly increasing mach"});
  bad("      - [1.0, 5000]", "      - [0.05, 5000]", "[0.05, 5000]",
      {"motors.m1.thrust[2]", "strictly increasing time"});
  const std::string t = edit(kMinimal, "name: minimal", "name: minimal\nenvironment:\n  wind:\n"
                                                        "    - [100, 1, 0, 0]\n    - [100, 2, 0, 0]");
  expect_error(t, line_of(t, "[100, 2"), {"environment.wind[1]", "strictly increasing altitude"});
}

BOOST_AUTO_TEST_CASE(too_short_tables_are_rejected) {
  bad("      - [2.0, 0.6, 9.0, 1.6]\n", "", "    rows:",
      {"aerodynamics.mach_table.rows", "has 1 row(s); expected at least 2"});
  bad("      - [0.1, 5000]\n      - [1.0, 5000]\n      - [1.1, 0]\n", "", "    thrust:",
      {"motors.m1.thrust", "has 1 row(s); expected at least 2"});
}

BOOST_AUTO_TEST_CASE(thrust_table_must_start_at_zero) {
  bad("      - [0, 0]\n", "", "[0.1, 5000]", {"motors.m1.thrust[0]", "starts at t = 0.1 s",
                                              "expected a thrust table starting at t = 0"});
}

BOOST_AUTO_TEST_CASE(zero_or_negative_sizes_are_rejected) {
  bad("  mass_kg: 10", "  mass_kg: 0", "mass_kg", {"airframe.mass_kg", "got 0", "expected a mass > 0"});
  bad("    case_mass_kg: 2.0", "    case_mass_kg: -2.0", "case_mass_kg",
      {"motors.m1.case_mass_kg", "expected a mass >= 0"});  // 0 is accepted (a motor without case)
  bad("    isp_s: 220", "    isp_s: 0", "isp_s", {"motors.m1.isp_s", "a specific impulse > 0"});
  bad("  reference_diameter_m: 0.1", "  reference_diameter_m: 0", "reference_diameter_m",
      {"aerodynamics.reference_diameter_m", "a diameter > 0"});
  bad("  clp: -10", "  clp: -10\n  reference_area_m2: -1", "reference_area_m2",
      {"aerodynamics.reference_area_m2", "an area > 0"});
  bad("  iyy_kgm2: 2.0", "  iyy_kgm2: 2.0\n  izz_kgm2: 0", "izz_kgm2",
      {"airframe.izz_kgm2", "a moment of inertia > 0"});
  bad("      - [1.0, 5000]", "      - [1.0, -5]", "[1.0, -5]", {"motors.m1.thrust[2]", "thrust >= 0"});
}

BOOST_AUTO_TEST_CASE(motor_count_outside_1_to_3_is_rejected) {
  bad("    ignition_time_s: 0", "    ignition_time_s: 0\n    count: 4", "count",
      {"stages[0].count", "got 4", "expected 1, 2 or 3"});
  bad("    ignition_time_s: 0", "    ignition_time_s: 0\n    count: 0", "count", {"stages[0].count", "got 0"});
}

BOOST_AUTO_TEST_CASE(burn_fraction_outside_0_to_1_is_rejected) {
  bad("    ignition_time_s: 0", "    ignition_time_s: 0\n    burn_fraction: 1.5", "burn_fraction",
      {"stages[0].burn_fraction", "got 1.5", "expected a fraction of the burn in (0, 1]"});
  bad("    ignition_time_s: 0", "    ignition_time_s: 0\n    burn_fraction: 0", "burn_fraction",
      {"stages[0].burn_fraction", "got 0", "a burn of 0 is a failed stage"});
}

BOOST_AUTO_TEST_CASE(more_than_ten_stages_is_rejected) {
  std::string stage = kMinimal.substr(kMinimal.find("  - motor: m1"));
  std::string t = kMinimal;
  for (int i = 0; i < 10; ++i) t += stage;
  expect_error(t, line_of(t, "stages:"), {"stages", "has 11 stages; expected at most 10"});
}

BOOST_AUTO_TEST_CASE(stage_naming_an_unknown_motor_is_rejected) {
  bad("  - motor: m1", "  - motor: m2", "motor: m2",
      {"stages[0].motor", "unknown motor 'm2'", "did you mean 'm1'?", "expected a motor defined under motors: m1"});
}

BOOST_AUTO_TEST_CASE(unknown_enum_strings_are_rejected) {
  bad("name: minimal", "name: minimal\nsimulation: {formulation: axisymetric}", "simulation",
      {"simulation.formulation", "'axisymetric'", "did you mean 'axisymmetric'?",
       "expected one of: general, axisymmetric, nonrolling"});
  bad("name: minimal", "name: minimal\nenvironment:\n  atmosphere: us1962", "us1962",
      {"environment.atmosphere", "expected one of: us1976, legacy1962"});
}

BOOST_AUTO_TEST_CASE(duplicate_keys_and_conflicting_thrust_sources_are_rejected) {
  bad("  ixx_kgm2: 0.02", "  ixx_kgm2: 0.02\n  ixx_kgm2: 0.03", "ixx_kgm2: 0.03",
      {"airframe.ixx_kgm2", "duplicate key"});
  bad("    thrust:\n", "    thrust_file: x.eng\n    thrust:\n", "thrust_file",
      {"motors.m1.thrust_file", "expected exactly one of them"});
  bad("    thrust:\n      - [0, 0]\n      - [0.1, 5000]\n      - [1.0, 5000]\n      - [1.1, 0]\n",
      "    thrust_file: no_such.eng\n", "thrust_file", {"motors.m1.thrust_file", "not found"});
  bad("    thrust:\n      - [0, 0]\n      - [0.1, 5000]\n      - [1.0, 5000]\n      - [1.1, 0]\n",
      "", "  m1:", {"motors.m1.thrust", "missing thrust table"});
}

BOOST_AUTO_TEST_CASE(formulation_symmetry_is_checked) {
  bad("  iyy_kgm2: 2.0", "  iyy_kgm2: 2.0\n  izz_kgm2: 2.1\nsimulation: {formulation: axisymmetric}",
      "izz_kgm2", {"airframe.izz_kgm2", "needs an axisymmetric vehicle", "izz_kgm2 == iyy_kgm2"});
  bad("name: minimal", "name: minimal\nsimulation: {formulation: nonrolling}", "case_cg: {x_m: 1.6",
      {"stages[0].case_cg.r_m", "nonrolling", "expected r_m = 0"});
}

BOOST_AUTO_TEST_CASE(errors_inside_thrust_files_name_that_file_and_line) {
  const std::string eng = fixture::write_file("errs_bad.eng",
      "; comment\nM1 70 1000 0 3.0 5.0 maker\n0.1 100\n0.2 abc\n");
  const std::string t = edit(kMinimal, "    thrust:\n      - [0, 0]\n      - [0.1, 5000]\n"
                                       "      - [1.0, 5000]\n      - [1.1, 0]\n",
                             "    thrust_file: errs_bad.eng\n");
  expect_error(t, 4, {"thrust_N", "'abc' is not a number",
                      "[thrust_file of motors.m1, bad.yaml:" + std::to_string(line_of(t, "thrust_file")) + "]"},
               eng);
  fixture::write_file("errs_bad.eng", "M1 70 1000 0 3.0 5.0 maker\n0.1 100\n0.1 200\n");
  expect_error(t, 3, {"t_s", "expected strictly increasing times"}, eng);
  fixture::write_file("errs_bad.eng", "M1 70 1000 0 3.0\n0.1 100\n");
  expect_error(t, 1, {"header", "expected 7"}, eng);
  fixture::write_file("errs_bad.eng", "M1 70 1000 0 3.0 5.0 maker\n0.1 100\nM2 70 1000 0 3 5 x\n");
  expect_error(t, 3, {"second motor"}, eng);
  const std::string csv = fixture::write_file("errs_bad.csv", "t_s,thrust_N\n0.1,100\n0.2,0\n");
  expect_error(edit(t, "errs_bad.eng", "errs_bad.csv"), 2, {"expected a thrust table starting at t = 0"}, csv);
}

BOOST_AUTO_TEST_CASE(format_version_and_duplicate_motor_names_are_checked) {
  bad("name: minimal", "format_version: 2\nname: minimal", "format_version",
      {"format_version", "unsupported version; expected 1"});
  const std::string list = edit(kMinimal, "motors:\n  m1:\n", "motors:\n  - name: m1\n");
  const std::string body = list.substr(list.find("  - name: m1"), list.find("stages:") - list.find("  - name: m1"));
  const std::string t = edit(list, "stages:", body + "stages:");
  const std::string second = t.substr(t.rfind("  - name: m1"));  // the duplicate entry
  expect_error(t, line_of(t, second), {"motors[1].name", "'m1' is used twice", "unique motor names"});
}
