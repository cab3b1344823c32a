// balsim — ERK's step-size controller settings (ErkSettings::adaptivity, safety, error_bias,
// max_growth, max_efail_growth; docs/integrators.md, "ERK at the dispersion level"): each is
// passed to ARKODE, out-of-range values are input errors, and ERKStep's own defaults are the
// ones the documentation states (PI controller, safety 0.99, bias 1.2, growth 25): setting
// them explicitly reproduces the default flight bit for bit, while a different value of each
// changes it. (The error-failure growth bound acts only after repeated failures in one step,
// which this flight does not have: 0.1, 0.3 and 0.6 give the same flight, so only its range
// is tested.)
#define BOOST_TEST_MODULE erk_controller
#include <boost/test/unit_test.hpp>

#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/error.hpp"
#include "balsim/integrators/accuracy.hpp"
#include "balsim/integrators/erk_integrator.hpp"
#include "balsim/io/vehicle_loader.hpp"
#include "balsim/sim/simulation.hpp"

using namespace balsim;

namespace {

const SixDof& mk66() {
  static const SixDof sys(load_vehicle(std::string(BALSIM_SOURCE_DIR) + "/vehicles/mk66.yaml"));
  return sys;
}

/// mk66 by ERK at the dispersion tolerances with the controller changed by `f`, summary only.
FlightResult fly(const std::function<void(ErkSettings&)>& f) {
  RunOptions o;
  o.integrator = IntegratorKind::Erk;
  o.record_rows = false;
  apply_accuracy(*accuracy_preset("dispersion"), o.cvode, o.erk);
  f(o.erk);
  return simulate(mk66(), o);
}

bool same_flight(const FlightResult& a, const FlightResult& b) {
  return a.integration.stats.steps == b.integration.stats.steps &&
         a.integration.stats.rhs_evals == b.integration.stats.rhs_evals &&
         a.integration.y_final.size() == b.integration.y_final.size() &&
         std::memcmp(a.integration.y_final.data(), b.integration.y_final.data(),
                     a.integration.y_final.size() * sizeof(double)) == 0;
}

}  // namespace

BOOST_AUTO_TEST_CASE(erkstep_defaults_are_the_documented_ones) {
  const FlightResult d = fly([](ErkSettings&) {});
  BOOST_REQUIRE(d.summary.status == "ok");
  BOOST_TEST(same_flight(d, fly([](ErkSettings& s) { s.adaptivity = 1; })));  // PI
  BOOST_TEST(same_flight(d, fly([](ErkSettings& s) { s.safety = 0.99; })));
  BOOST_TEST(same_flight(d, fly([](ErkSettings& s) { s.error_bias = 1.2; })));
  BOOST_TEST(same_flight(d, fly([](ErkSettings& s) { s.max_growth = 25.0; })));
  // … and each setting reaches ARKODE: another value changes the flight.
  BOOST_TEST(!same_flight(d, fly([](ErkSettings& s) { s.adaptivity = 0; })));  // PID
  BOOST_TEST(!same_flight(d, fly([](ErkSettings& s) { s.safety = 0.8; })));
  BOOST_TEST(!same_flight(d, fly([](ErkSettings& s) { s.error_bias = 2.0; })));
  BOOST_TEST(!same_flight(d, fly([](ErkSettings& s) { s.max_growth = 5.0; })));
}

BOOST_AUTO_TEST_CASE(out_of_range_controller_settings_are_input_errors) {
  const auto rejects = [](const std::function<void(ErkSettings&)>& f, const std::string& key) {
    ErkSettings s;
    f(s);
    try {
      validate_erk_settings(s);
    } catch (const InputError& e) {
      return std::string(e.what()).find(key) != std::string::npos;
    }
    return false;
  };
  BOOST_TEST(rejects([](ErkSettings& s) { s.adaptivity = 6; }, "erk.adaptivity"));
  BOOST_TEST(rejects([](ErkSettings& s) { s.adaptivity = -2; }, "erk.adaptivity"));
  BOOST_TEST(rejects([](ErkSettings& s) { s.safety = 1.0; }, "erk.safety"));
  BOOST_TEST(rejects([](ErkSettings& s) { s.safety = -0.5; }, "erk.safety"));
  BOOST_TEST(rejects([](ErkSettings& s) { s.error_bias = 0.5; }, "erk.error_bias"));
  BOOST_TEST(rejects([](ErkSettings& s) { s.max_growth = 1.0; }, "erk.max_growth"));
  BOOST_TEST(rejects([](ErkSettings& s) { s.max_efail_growth = 1.5; }, "erk.max_efail_growth"));
  BOOST_TEST(!rejects([](ErkSettings&) {}, "erk."));  // the defaults are valid
}
