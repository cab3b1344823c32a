// Bad `dispersions:` input (src/io/dispersion_yaml.cpp): every error is an InputError naming
// file:line:column, the key path and what was expected.
#define BOOST_TEST_MODULE dispersion_yaml
#include <boost/test/unit_test.hpp>

#include "balsim/error.hpp"
#include "balsim/io/dispersion_yaml.hpp"
#include "balsim/io/vehicle_yaml.hpp"

using namespace balsim;

namespace {

const Vehicle& robot9() {
  static const Vehicle v =
      load_vehicle_file(std::string(BALSIM_SOURCE_DIR) + "/vehicles/robot9.yaml").vehicle;  // no wind
  return v;
}

/// The message of the InputError that parsing `yaml` throws ("" if none).
std::string error_of(const std::string& yaml) {
  try {
    parse_dispersions(yaml, "d.yaml", robot9());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect(const std::string& yaml, const std::string& where, const std::string& what) {
  const std::string m = error_of(yaml);
  BOOST_TEST_CONTEXT(yaml) {
    BOOST_TEST(m.find(where) != std::string::npos, "'" << m << "' lacks '" << where << "'");
    BOOST_TEST(m.find(what) != std::string::npos, "'" << m << "' lacks '" << what << "'");
  }
}

const std::string kHead = "dispersions:\n  parameters:\n";

}  // namespace

BOOST_AUTO_TEST_CASE(good_input_parses) {
  BOOST_TEST(error_of(kHead + "    - {path: \"motors[0].isp_s\", normal: {sigma: 0.01}, apply: relative}\n").empty());
  BOOST_TEST(error_of(kHead + "    - {path: motors.crv7.isp_s, normal: {sigma: 0.01}}\n").empty());
}

BOOST_AUTO_TEST_CASE(unknown_paths) {
  expect(kHead + "    - {path: launch.elevaton_deg, normal: {sigma: 1}}\n", "d.yaml:3:14: dispersions.parameters[0].path",
         "no numeric parameter 'elevaton_deg' in launch");
  expect(kHead + "    - {path: \"stages[7].ignition_time_s\", normal: {sigma: 1}}\n", "d.yaml:3:14",
         "stages[7] does not exist; the vehicle has 4 stages");
  expect(kHead + "    - {path: rocket.mass_kg, normal: {sigma: 1}}\n", "d.yaml:3:14", "unknown section 'rocket'");
}

BOOST_AUTO_TEST_CASE(bad_distributions) {
  expect(kHead + "    - {path: launch.elevation_deg, normal: {sigma: -1}}\n",
         "dispersions.parameters[0].normal.sigma", "sigma < 0");
  expect(kHead + "    - {path: launch.elevation_deg, normal: {sigma: 1, truncate_sigma: 0}}\n",
         "d.yaml:3:71: dispersions.parameters[0].normal.truncate_sigma", "leaves nothing");
  expect(kHead + "    - {path: launch.elevation_deg, uniform: {low: 1, high: 0}}\n",
         "dispersions.parameters[0].uniform.high", "high < low");
  expect(kHead + "    - {path: launch.elevation_deg, triangular: {low: 0, mode: 2, high: 1}}\n",
         "dispersions.parameters[0].triangular.mode", "low <= mode <= high");
  expect(kHead + "    - {path: launch.elevation_deg, discrete: {values: [1, 2], probabilities: [0.5, 0.6]}}\n",
         "dispersions.parameters[0].discrete.probabilities", "expected a sum of 1");
  expect(kHead + "    - {path: launch.elevation_deg, normal: {sigma: 1}, uniform: {low: 0, high: 1}}\n",
         "dispersions.parameters[0].uniform", "expected one distribution");
  expect(kHead + "    - {path: launch.elevation_deg}\n", "dispersions.parameters[0]", "one distribution");
  expect(kHead + "    - {path: launch.x_m, normal: {sigma: 0.1}, apply: relative}\n",
         "dispersions.parameters[0].apply", "relative to a nominal value of 0");
  expect(kHead + "    - {path: launch.elevation_deg, normal: {sigma: 1}}\n    - {path: launch.elevation_deg, normal: {sigma: 2}}\n",
         "d.yaml:4:14: dispersions.parameters[1].path", "dispersed twice");
}

BOOST_AUTO_TEST_CASE(bad_sections) {
  expect("dispersions:\n  wind: {level_sigma_mps: 1}\n", "dispersions.wind", "no wind profile to disperse");
  expect("dispersions:\n  failures:\n    - {stage: booster2, no_ignition_probability: 0.1}\n",
         "dispersions.failures[0].stage", "no stage 'booster2'");
  expect("dispersions:\n  failures:\n    - {stage: booster, no_ignition_probability: 1.5}\n",
         "dispersions.failures[0].no_ignition_probability", "expected a probability in [0, 1]");
  expect("dispersions:\n  paramters: []\n", "dispersions.paramters", "did you mean 'parameters'");
  expect("name: x\n", "dispersions", "missing required key 'dispersions'");
}
